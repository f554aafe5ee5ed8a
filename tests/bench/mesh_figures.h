// File: tests/bench/mesh_figures.h
//
// Figures the benchmark prints beside the QualityReport:
//   quad_figures: share of the area in quads, non-convex quads (a corner with cross product
//     <= 0, i.e. a reflex or flat corner), quads with a corner above 170 deg, largest corner;
//   mirror_symmetry: how symmetric a mesh is about x = c (or y = c, or both): for each vertex p,
//     the metric distance from its mirror image p' to the nearest vertex, sqrt(d^T M(p') d);
//     the max and the % of vertices whose mirror is within `tol` metric units; and the % of
//     elements whose mirror image (its vertices mapped through those matches) is an element.
//
//   auto q = amesh::bench::quad_figures(mesh);              // q.pct_area_quads, q.non_convex
//   auto s = amesh::bench::mirror_symmetry(mesh, field, amesh::bench::Mirror::kX);
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <vector>

#include "amesh/mesh/mesh.h"
#include "amesh/metric/metric_field.h"

namespace amesh::bench {

struct QuadFigures {
  std::int64_t quads = 0, non_convex = 0;
  std::int64_t corner_gt_170 = 0;  // quads with a corner above 170 deg (near-triangles)
  double pct_area_quads = 0;       // 100 * quad area / (triangle + quad area)
  double max_corner_deg = 0;       // largest interior corner angle of any quad
};

inline QuadFigures quad_figures(const Mesh& m) {
  QuadFigures r;
  const auto n = static_cast<Index>(m.xy.size());
  auto ok = [&](Index i) { return i >= 0 && i < n; };
  double tri_area = 0, quad_area = 0;
  for (const auto& t : m.tri) {
    if (!ok(t[0]) || !ok(t[1]) || !ok(t[2])) continue;
    tri_area += 0.5 * std::abs(cross(m.xy[t[1]] - m.xy[t[0]], m.xy[t[2]] - m.xy[t[0]]));
  }
  for (const auto& q : m.quad) {
    if (!ok(q[0]) || !ok(q[1]) || !ok(q[2]) || !ok(q[3])) continue;
    ++r.quads;
    double a = 0;
    bool convex = true;
    double worst = 0;
    for (int j = 0; j < 4; ++j) {
      const Vec2 p = m.xy[q[j]], prev = m.xy[q[(j + 3) % 4]], next = m.xy[q[(j + 1) % 4]];
      a += 0.5 * cross(p, next);
      const Vec2 u = next - p, v = prev - p;
      if (cross(next - p, prev - p) <= 0) convex = false;  // turning the wrong way or flat
      const double c = cross(u, v), d = u.x * v.x + u.y * v.y;
      double deg = std::atan2(std::abs(c), d) * 180.0 / M_PI;
      if (c < 0) deg = 360.0 - deg;  // reflex corner of a counter-clockwise quad
      worst = std::max(worst, deg);
    }
    r.max_corner_deg = std::max(r.max_corner_deg, worst);
    if (worst > 170.0) ++r.corner_gt_170;
    quad_area += std::abs(a);
    if (!convex) ++r.non_convex;
  }
  const double total = tri_area + quad_area;
  r.pct_area_quads = total > 0 ? 100.0 * quad_area / total : 0.0;
  return r;
}

enum class Mirror { kX, kY, kXY };  // x -> 2c - x; y -> 2c - y; both

struct SymmetryFigures {
  bool computed = false;    // false when the mesh is too large for the all-pairs search
  double max_dist = 0;      // metric distance of the worst vertex mirror to its nearest vertex
  double pct_within = 0;    // % of vertices whose mirror has a vertex within tol
  double pct_elements = 0;  // % of elements whose mirror image is an element of the mesh
};

// All pairs, O(n^2): meant for the cross case (~1-2k vertices); gives computed = false above
// max_vertices.
inline SymmetryFigures mirror_symmetry(const Mesh& m, const MetricField& field, Mirror mirror,
                                       double centre = 0.5, double tol = 0.05,
                                       std::size_t max_vertices = 40000) {
  SymmetryFigures r;
  const std::size_t n = m.xy.size();
  if (n == 0 || n > max_vertices) return r;
  r.computed = true;
  auto image = [&](Vec2 p) {
    if (mirror != Mirror::kY) p.x = 2 * centre - p.x;
    if (mirror != Mirror::kX) p.y = 2 * centre - p.y;
    return p;
  };
  std::vector<Index> match(n, kNone);
  std::size_t within = 0;
  LocateHint hint;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 q = image(m.xy[i]);
    const Metric2 mq = field.at(q, hint);
    double best = std::numeric_limits<double>::infinity();
    Index arg = kNone;
    for (std::size_t j = 0; j < n; ++j) {
      const Vec2 d = m.xy[j] - q;
      const double l2 = mq.length2(d);
      if (l2 < best) {
        best = l2;
        arg = static_cast<Index>(j);
      }
    }
    const double dist = std::sqrt(best);
    r.max_dist = std::max(r.max_dist, dist);
    if (dist <= tol) {
      ++within;
      match[i] = arg;
    }
  }
  r.pct_within = 100.0 * static_cast<double>(within) / static_cast<double>(n);
  // Elements as sorted vertex sets (triangles padded with -1).
  auto key = [](std::array<Index, 4> k) {
    std::sort(k.begin(), k.end());
    return k;
  };
  std::set<std::array<Index, 4>> elements;
  for (const auto& t : m.tri) elements.insert(key({t[0], t[1], t[2], kNone}));
  for (const auto& q : m.quad) elements.insert(key({q[0], q[1], q[2], q[3]}));
  auto mapped = [&](Index v) {
    return v >= 0 && static_cast<std::size_t>(v) < n ? match[static_cast<std::size_t>(v)] : kNone;
  };
  std::size_t mirrored = 0;
  for (const auto& t : m.tri) {
    const Index a = mapped(t[0]), b = mapped(t[1]), c = mapped(t[2]);
    if (a != kNone && b != kNone && c != kNone && elements.count(key({a, b, c, kNone})) != 0)
      ++mirrored;
  }
  for (const auto& q : m.quad) {
    const Index a = mapped(q[0]), b = mapped(q[1]), c = mapped(q[2]), d = mapped(q[3]);
    if (a != kNone && b != kNone && c != kNone && d != kNone &&
        elements.count(key({a, b, c, d})) != 0)
      ++mirrored;
  }
  const std::size_t ne = m.tri.size() + m.quad.size();
  r.pct_elements = ne > 0 ? 100.0 * static_cast<double>(mirrored) / static_cast<double>(ne) : 0;
  return r;
}

}  // namespace amesh::bench
