// File: tests/core/generate/gen_test_util.h
//
// Helpers shared by the generator's test suites: a Context with its callbacks kept alive,
// metric fields defined by a lambda, polygon area / point-in-polygon / point-to-segment
// distance / distance to the nearest wall, a BoundaryPoints built by hand from loops (for the
// initial triangulation), and a fixture mesh as a Tri (grid_tri).
//
//   auto field = std::make_shared<amesh::test::FnField>(
//       [](amesh::Vec2) { return amesh::Metric2::isotropic(0.1); });
//   amesh::test::Ctx c(field);               // default AdaptOptions
//   auto bp = amesh::gen::discretize_boundary(amesh::Domain::unit_square(), c.ctx);
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "amesh/generate/boundary.h"
#include "amesh/generate/context.h"
#include "amesh/generate/domain.h"
#include "amesh/generate/triangulation.h"
#include "amesh/geometry/predicates.h"
#include "amesh/metric/metric_field.h"

namespace amesh::test {

// A metric field given by a function of the point.
class FnField final : public MetricField {
 public:
  explicit FnField(std::function<Metric2(Vec2)> f, std::string name = "test")
      : f_(std::move(f)), name_(std::move(name)) {}
  Metric2 at(Vec2 p, LocateHint&) const override { return f_(p); }
  using MetricField::at;
  std::string describe() const override { return name_; }

 private:
  std::function<Metric2(Vec2)> f_;
  std::string name_;
};

inline std::shared_ptr<const MetricField> constant_field(const Metric2& m) {
  return std::make_shared<FnField>([m](Vec2) { return m; }, "constant");
}

// A generator Context whose field, options and callbacks live as long as it does.
struct Ctx {
  explicit Ctx(std::shared_ptr<const MetricField> f, AdaptOptions o = {})
      : field(std::move(f)), options(o), ctx(*field, options, progress, cancel) {}
  std::shared_ptr<const MetricField> field;
  AdaptOptions options;
  ProgressFn progress;
  CancelFn cancel;
  gen::Context ctx;
};

inline double signed_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

// Area enclosed by the domain: outer loops minus holes (by nesting parity).
inline bool in_polygon(Vec2 q, const std::vector<Vec2>& p) {
  bool in = false;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    if ((p[i].y > q.y) != (p[j].y > q.y)) {
      const double x = p[j].x + (q.y - p[j].y) * (p[i].x - p[j].x) / (p[i].y - p[j].y);
      if (q.x < x) in = !in;
    }
  }
  return in;
}

inline bool in_domain(Vec2 q, const Domain& d) {
  bool in = false;
  for (const BoundaryLoop& l : d.loops)
    if (in_polygon(q, l.points)) in = !in;
  return in;
}

inline double domain_area(const Domain& d) {
  double a = 0;
  for (std::size_t i = 0; i < d.loops.size(); ++i) {
    int depth = 0;
    for (std::size_t o = 0; o < d.loops.size(); ++o)
      if (o != i && in_polygon(d.loops[i].points[0], d.loops[o].points)) ++depth;
    const double ai = std::abs(signed_area(d.loops[i].points));
    a += depth % 2 == 0 ? ai : -ai;
  }
  return a;
}

inline double domain_perimeter(const Domain& d) {
  double s = 0;
  for (const BoundaryLoop& l : d.loops)
    for (std::size_t k = 0; k < l.points.size(); ++k)
      s += norm(l.points[(k + 1) % l.points.size()] - l.points[k]);
  return s;
}

inline double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  return norm(p - geometry::closest_point_on_segment(a, b, p));
}

// Distance from p to the nearest segment of the closed polylines `loops`, and in *n that
// segment's unit normal towards p (its left normal when p lies on it): the wall distance of the
// boundary-layer metrics.
inline double nearest_wall(const std::vector<std::vector<Vec2>>& loops, Vec2 p, Vec2* n) {
  double best = INFINITY;
  for (const auto& l : loops) {
    for (std::size_t k = 0; k < l.size(); ++k) {
      const Vec2 a = l[k], e = l[(k + 1) % l.size()] - a;
      const double t = std::clamp(dot(p - a, e) / dot(e, e), 0.0, 1.0);
      const Vec2 off = p - (a + e * t);
      const double d = norm(off);
      if (d < best) {
        best = d;
        *n = d > 1e-12 ? off * (1 / d) : normalized(Vec2{-e.y, e.x});
      }
    }
  }
  return best;
}

// The (loop, edge) of the domain segment that holds both p and q within tol, or {-1, -1}.
inline std::pair<int, int> find_segment(const Domain& d, Vec2 p, Vec2 q, double tol) {
  for (std::size_t li = 0; li < d.loops.size(); ++li) {
    const auto& pts = d.loops[li].points;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const Vec2 a = pts[k], b = pts[(k + 1) % pts.size()];
      if (point_segment_distance(p, a, b) <= tol && point_segment_distance(q, a, b) <= tol)
        return {static_cast<int>(li), static_cast<int>(k)};
    }
  }
  return {-1, -1};
}

inline std::int32_t segment_ref(const Domain& d, std::pair<int, int> s) {
  const auto& refs = d.loops[s.first].edge_refs;
  return refs.empty() ? 0 : refs[s.second];
}

inline BoundaryLoop make_loop(std::vector<Vec2> pts, std::int32_t ref) {
  BoundaryLoop l;
  l.edge_refs.assign(pts.size(), ref);
  l.points = std::move(pts);
  return l;
}

// Circle of n points, counter-clockwise (clockwise when cw).
inline std::vector<Vec2> circle(Vec2 c, double r, int n, bool cw = false) {
  std::vector<Vec2> p;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n * (cw ? -1 : 1);
    p.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  return p;
}

// BoundaryPoints straight from polygon loops (no resampling): every point a corner, identity
// metric, edge k of loop l carries ref 1000 * (l + 1) + k. Loops must already have the
// domain on their left.
inline gen::BoundaryPoints boundary_from_loops(const std::vector<std::vector<Vec2>>& loops) {
  gen::BoundaryPoints bp;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const Index first = static_cast<Index>(bp.xy.size());
    const Index n = static_cast<Index>(loops[l].size());
    for (Index k = 0; k < n; ++k) {
      bp.xy.push_back(loops[l][k]);
      bp.corner.push_back(1);
      bp.met.push_back(Metric2());
      bp.hint.push_back({});
      bp.edges.push_back({first + k, first + (k + 1) % n});
      bp.edge_ref.push_back(static_cast<std::int32_t>(1000 * (l + 1) + k));
    }
  }
  return bp;
}

// A mesh with adjacency (a fixture grid) as a Tri: its boundary edges constrained (ref 1) and
// their vertices flagged, vertex metrics from f.
inline gen::Tri grid_tri(const Mesh& mesh, const std::function<Metric2(Vec2)>& f) {
  gen::Tri t;
  for (const Vec2& p : mesh.xy) t.add_vertex(p, f(p), {}, 0);
  for (const auto& v : mesh.tri) t.add_triangle(v[0], v[1], v[2]);
  for (Index i = 0; i < mesh.num_triangles(); ++i) {
    for (int j = 0; j < 3; ++j) {
      t.nbr[i][j] = mesh.tri_nbr[i][j];
      if (t.nbr[i][j] == kNone) {
        t.ref[i][j] = 1;
        t.vflag[mesh.tri[i][(j + 1) % 3]] |= gen::kVBoundary;
      }
    }
  }
  return t;
}

// Signed area of the live triangles of a Tri.
inline double tri_area(const gen::Tri& t) {
  double a = 0;
  for (Index i = 0; i < t.num_tri_slots(); ++i) {
    if (!t.alive[i]) continue;
    const auto& v = t.v[i];
    a += 0.5 * cross(t.xy[v[1]] - t.xy[v[0]], t.xy[v[2]] - t.xy[v[0]]);
  }
  return a;
}

}  // namespace amesh::test
