// File: amesh/generate/domain.cc
//
// Domain construction (unit square, rectangle, from a mesh boundary), validation and bounds.
// validate() is O(n log n): sorting for repeated points, a grid (geometry/crossings.h) for
// crossings, exact predicates throughout; the nesting test is O(loops x points).
#include "amesh/generate/domain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "amesh/geometry/crossings.h"
#include "amesh/geometry/predicates.h"
#include "amesh/mesh/edge_table_internal.h"

namespace amesh {
namespace {

using geometry::orient2d;

std::string str(std::int64_t v) { return std::to_string(v); }

std::string where(std::size_t loop, std::size_t edge) {
  return "loop " + str(static_cast<std::int64_t>(loop)) + " edge " +
         str(static_cast<std::int64_t>(edge));
}

double loop_area(const BoundaryLoop& l) {
  double a = 0.0;
  const std::size_t n = l.points.size();
  if (n == 0) return 0.0;
  const Vec2 o = l.points[0];
  for (std::size_t k = 1; k + 1 < n; ++k) a += cross(l.points[k] - o, l.points[k + 1] - o);
  return 0.5 * a;
}

// Exact even-odd test of p against a simple closed polygon p[0..n): +1 inside, 0 on, -1 out.
int point_in_loop(const std::vector<Vec2>& poly, Vec2 p) {
  bool inside = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = poly[j];
    const Vec2 b = poly[i];
    if (geometry::segment_intersection(a, b, p, p) != geometry::SegmentIntersection::kNone) {
      return 0;
    }
    // Crossing of the horizontal ray to +x; half-open rule on y.
    if ((a.y > p.y) != (b.y > p.y)) {
      const int o = orient2d(a, b, p);
      // The edge goes up (b.y > p.y >= a.y): p left of it means the crossing is to the right.
      if ((b.y > a.y) ? o > 0 : o < 0) inside = !inside;
    }
  }
  return inside ? 1 : -1;
}

std::string curve_where(std::size_t loop, std::size_t curve) {
  return "loop " + str(static_cast<std::int64_t>(loop)) + " curve " +
         str(static_cast<std::int64_t>(curve));
}

// The curves of one loop: each valid, chained end to start within `tol`, a closed curve alone.
Status check_curves(std::size_t li, const std::vector<geometry::Curve>& curves, double tol) {
  const std::size_t n = curves.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (Status st = curves[k].validate(); !st.ok()) {
      return invalid_argument(curve_where(li, k) + ": " + st.message());
    }
    if (n > 1 && curves[k].closed()) {
      return invalid_argument(curve_where(li, k) +
                              " is closed (a full circle or closed spline is a loop alone)");
    }
  }
  if (n == 1 && !curves[0].closed()) {
    return invalid_argument(curve_where(li, 0) + " is not closed and is the loop's only curve");
  }
  for (std::size_t k = 0; n > 1 && k < n; ++k) {
    const Vec2 e = curves[k].end(), s = curves[(k + 1) % n].start();
    if (!(norm(e - s) <= tol)) {
      return invalid_argument(curve_where(li, k) + " ends at " + internal::fmt_point(e) + " but " +
                              curve_where(li, (k + 1) % n) + " starts at " +
                              internal::fmt_point(s) + " (the chain is not closed)");
    }
  }
  return {};
}

// Samples along a curve for the loop's polyline: its start, then interior points (arcs: every
// 1/64 of a turn; splines: two per piece, at least 8), not its end.
void sample_curve(const geometry::Curve& c, std::vector<Vec2>& out) {
  int m = 1;
  if (c.kind() == geometry::Curve::Kind::kArc) {
    m = std::max(c.closed() ? 8 : 2,
                 static_cast<int>(std::ceil(std::abs(c.sweep()) * 64 / (2 * std::numbers::pi))));
  } else if (c.kind() == geometry::Curve::Kind::kSpline) {
    m = std::max(8, static_cast<int>(2 * c.spline_data()->num_pieces()));
  }
  for (int i = 0; i < m; ++i) out.push_back(c.point(static_cast<double>(i) / m));
}

}  // namespace

Expected<Domain> Domain::from_curves(std::vector<std::vector<geometry::Curve>> loops) {
  Domain d;
  for (std::size_t li = 0; li < loops.size(); ++li) {
    std::vector<geometry::Curve>& curves = loops[li];
    if (curves.empty()) {
      return invalid_argument("loop " + str(static_cast<std::int64_t>(li)) + " has no curves");
    }
    for (std::size_t k = 0; k < curves.size(); ++k) {
      if (Status st = curves[k].validate(); !st.ok()) {
        return invalid_argument(curve_where(li, k) + ": " + st.message());
      }
    }
    BoundaryLoop l;
    for (const geometry::Curve& c : curves) {
      const std::size_t before = l.points.size();
      sample_curve(c, l.points);
      l.edge_refs.resize(l.points.size(), c.ref());
      l.corner.resize(l.points.size(), false);
      l.corner[before] = curves.size() > 1;
    }
    l.curves = std::move(curves);
    d.loops.push_back(std::move(l));
  }
  return d;
}

bool Domain::has_curves() const {
  for (const BoundaryLoop& l : loops) {
    if (!l.curves.empty()) return true;
  }
  return false;
}

Domain Domain::unit_square() { return rectangle({0.0, 0.0}, {1.0, 1.0}); }

Domain Domain::rectangle(Vec2 lo, Vec2 hi) {
  BoundaryLoop l;
  l.points = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
  l.edge_refs = {1, 2, 3, 4};
  l.corner = {true, true, true, true};
  Domain d;
  d.loops.push_back(std::move(l));
  return d;
}

Expected<Domain> Domain::from_mesh_boundary(const Mesh& mesh) {
  const Index nv = mesh.num_vertices();
  // The boundary edges, as (from, to, ref).
  struct E {
    Index a, b;
    std::int32_t ref;
  };
  std::vector<E> edges;
  const bool has_elements = !mesh.tri.empty() || !mesh.quad.empty();
  std::vector<char> skip_tri(mesh.tri.size(), 0), skip_quad(mesh.quad.size(), 0);
  for (std::size_t t = 0; t < mesh.tri.size(); ++t) {
    for (Index v : mesh.tri[t]) {
      if (v < 0 || v >= nv) {
        return invalid_argument("from_mesh_boundary: triangle " + str(static_cast<Index>(t)) +
                                ": vertex index " + str(v) + " out of range [0, " + str(nv) + ")");
      }
    }
  }
  for (std::size_t q = 0; q < mesh.quad.size(); ++q) {
    for (Index v : mesh.quad[q]) {
      if (v < 0 || v >= nv) {
        return invalid_argument("from_mesh_boundary: quad " + str(static_cast<Index>(q)) +
                                ": vertex index " + str(v) + " out of range [0, " + str(nv) + ")");
      }
    }
  }
  std::vector<internal::HalfEdge> he;
  if (has_elements) {
    internal::HalfEdgeOptions o;
    o.quads = true;
    he = internal::sorted_half_edges(mesh, o);
  }
  if (!mesh.edge.empty()) {
    const bool refs = mesh.edge_ref.size() == mesh.edge.size();
    for (std::size_t i = 0; i < mesh.edge.size(); ++i) {
      const Index a = mesh.edge[i][0];
      const Index b = mesh.edge[i][1];
      if (a < 0 || a >= nv || b < 0 || b >= nv) {
        return invalid_argument("from_mesh_boundary: edge " + str(static_cast<Index>(i)) +
                                ": vertex index out of range [0, " + str(nv) + ")");
      }
      if (a == b) {
        return invalid_argument("from_mesh_boundary: edge " + str(static_cast<Index>(i)) +
                                " is degenerate (" + str(a) + ", " + str(a) + ")");
      }
      if (has_elements) {
        // Interior (constrained) edges, shared by two elements, are not boundary.
        const Index lo = std::min(a, b), hi = std::max(a, b);
        const auto it =
            std::lower_bound(he.begin(), he.end(), std::pair(lo, hi),
                             [](const internal::HalfEdge& h, const std::pair<Index, Index>& e) {
                               return std::pair(h.lo, h.hi) < e;
                             });
        std::size_t count = 0;
        for (auto j = it; j != he.end() && j->lo == lo && j->hi == hi; ++j) ++count;
        if (count >= 2) continue;
      }
      edges.push_back({a, b, refs ? mesh.edge_ref[i] : 0});
    }
  } else {
    internal::for_each_edge_run(he, [&](std::span<const internal::HalfEdge> run) {
      if (run.size() == 1) edges.push_back({run[0].from(), run[0].to(), 0});
    });
  }
  if (edges.empty()) return invalid_argument("from_mesh_boundary: the mesh has no boundary edges");

  // Undirected incidence (CSR): every boundary vertex must have exactly two boundary edges.
  std::vector<Index> off(static_cast<std::size_t>(nv) + 1, 0);
  for (const E& e : edges) {
    ++off[e.a + 1];
    ++off[e.b + 1];
  }
  for (Index v = 0; v < nv; ++v) {
    const Index deg = off[v + 1];
    if (deg != 0 && deg != 2) {
      return invalid_argument("from_mesh_boundary: vertex " + str(v) + " has " + str(deg) +
                              " boundary edges" +
                              (deg == 1 ? " (the boundary is an open chain there)"
                                        : " (branching boundary; loops must not share vertices)"));
    }
  }
  for (std::size_t i = 1; i < off.size(); ++i) off[i] += off[i - 1];
  std::vector<Index> inc(off.back());
  std::vector<Index> fill(off.begin(), off.end() - 1);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    inc[fill[edges[i].a]++] = static_cast<Index>(i);
    inc[fill[edges[i].b]++] = static_cast<Index>(i);
  }
  std::vector<char> is_corner(nv, 0), is_required(nv, 0);
  for (Index c : mesh.corners) {
    if (c >= 0 && c < nv) is_corner[c] = 1;
  }
  const bool any_corner = !mesh.corners.empty();
  bool any_required = false;
  const auto require = [&](Index c) {
    if (c < 0 || c >= nv) return;
    is_required[c] = 1;
    any_required = true;
  };
  for (Index c : mesh.required_vertices) require(c);
  // A ridge's ends are breaks: the boundary is neither smoothed nor resampled across them.
  for (Index r : mesh.ridges) {
    if (r < 0 || r >= mesh.num_edges()) continue;
    require(mesh.edge[r][0]);
    require(mesh.edge[r][1]);
  }
  const bool any_ref = !mesh.edge.empty() && mesh.edge_ref.size() == mesh.edge.size();

  Domain d;
  std::vector<char> used(edges.size(), 0);
  for (std::size_t first = 0; first < edges.size(); ++first) {
    if (used[first]) continue;
    // Walk the loop once along the direction of its first edge.
    std::vector<Index> verts;
    std::vector<std::int32_t> refs;
    std::size_t e = first;
    Index v = edges[first].a;
    while (!used[e]) {
      used[e] = 1;
      verts.push_back(v);
      refs.push_back(edges[e].ref);
      const Index w = edges[e].a == v ? edges[e].b : edges[e].a;
      const Index o0 = inc[off[w]], o1 = inc[off[w] + 1];
      e = static_cast<std::size_t>(o0 == static_cast<Index>(e) ? o1 : o0);
      v = w;
    }
    if (verts.size() < 3) {
      return invalid_argument("from_mesh_boundary: the boundary loop through vertex " +
                              str(verts[0]) + " has only " +
                              str(static_cast<std::int64_t>(verts.size())) + " edges");
    }
    // Start the loop at a corner when there is one (curves then run corner to corner).
    std::size_t s = 0;
    if (any_corner || any_required) {
      for (std::size_t k = 0; k < verts.size(); ++k) {
        if (is_corner[verts[k]] || is_required[verts[k]]) {
          s = k;
          break;
        }
      }
    }
    std::rotate(verts.begin(), verts.begin() + static_cast<std::ptrdiff_t>(s), verts.end());
    std::rotate(refs.begin(), refs.begin() + static_cast<std::ptrdiff_t>(s), refs.end());
    BoundaryLoop l;
    for (Index k : verts) l.points.push_back(mesh.xy[k]);
    if (any_ref) l.edge_refs = std::move(refs);
    if (any_corner) {
      for (Index k : verts) l.corner.push_back(is_corner[k] != 0);
    }
    if (any_required) {
      for (Index k : verts) l.required.push_back(is_required[k] != 0);
    }
    d.loops.push_back(std::move(l));
  }
  // The loop of largest area first (the outer one for a valid domain).
  std::stable_sort(d.loops.begin(), d.loops.end(),
                   [](const BoundaryLoop& a, const BoundaryLoop& b) {
                     return std::abs(loop_area(a)) > std::abs(loop_area(b));
                   });
  return d;
}

Status Domain::validate() const {
  if (loops.empty()) return invalid_argument("domain has no boundary loop");
  std::vector<Vec2> pts;
  std::vector<std::array<std::int32_t, 2>> segs;
  std::vector<std::pair<std::size_t, std::size_t>> seg_where;  // (loop, edge)
  std::vector<std::pair<std::size_t, std::size_t>> pt_where;   // (loop, point)
  if (has_curves()) {
    Vec2 lo, hi;
    bounds(lo, hi);
    const double tol = 1e-9 * std::max(norm(hi - lo), 1e-300);
    for (std::size_t li = 0; li < loops.size(); ++li) {
      AMESH_RETURN_IF_ERROR(check_curves(li, loops[li].curves, tol));
    }
  }
  for (std::size_t li = 0; li < loops.size(); ++li) {
    const BoundaryLoop& l = loops[li];
    const std::size_t n = l.points.size();
    const std::string lname = "loop " + str(static_cast<std::int64_t>(li));
    if (n < 3) {
      return invalid_argument(lname + " has " + str(static_cast<std::int64_t>(n)) +
                              " points (at least 3 needed)");
    }
    if (!l.edge_refs.empty() && l.edge_refs.size() != n) {
      return invalid_argument(lname + " has " + str(static_cast<std::int64_t>(l.edge_refs.size())) +
                              " edge refs for " + str(static_cast<std::int64_t>(n)) +
                              " edges (one per edge, or none)");
    }
    if (!l.corner.empty() && l.corner.size() != n) {
      return invalid_argument(lname + " has " + str(static_cast<std::int64_t>(l.corner.size())) +
                              " corner flags for " + str(static_cast<std::int64_t>(n)) +
                              " points (one per point, or none)");
    }
    if (!l.required.empty() && l.required.size() != n) {
      return invalid_argument(lname + " has " + str(static_cast<std::int64_t>(l.required.size())) +
                              " required flags for " + str(static_cast<std::int64_t>(n)) +
                              " points (one per point, or none)");
    }
    if (pts.size() + n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
      return invalid_argument("domain has too many points");
    }
    const auto base = static_cast<std::int32_t>(pts.size());
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 p = l.points[k];
      if (!is_finite(p)) {
        return invalid_argument(lname + " point " + str(static_cast<std::int64_t>(k)) +
                                " is not finite (" + internal::fmt_point(p) + ")");
      }
      pts.push_back(p);
      pt_where.emplace_back(li, k);
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (l.points[k] == l.points[(k + 1) % n]) {
        return invalid_argument(where(li, k) + " has zero length (point " +
                                str(static_cast<std::int64_t>(k)) + " repeated at " +
                                internal::fmt_point(l.points[k]) + ")");
      }
      segs.push_back(
          {base + static_cast<std::int32_t>(k), base + static_cast<std::int32_t>((k + 1) % n)});
      seg_where.emplace_back(li, k);
    }
  }
  // Repeated points (anywhere, in any loop).
  {
    std::vector<std::size_t> order(pts.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const int c = geometry::lex_compare(pts[a], pts[b]);
      return c < 0 || (c == 0 && a < b);
    });
    for (std::size_t i = 1; i < order.size(); ++i) {
      if (pts[order[i]] == pts[order[i - 1]]) {
        const auto [la, ka] = pt_where[order[i - 1]];
        const auto [lb, kb] = pt_where[order[i]];
        return invalid_argument("loop " + str(static_cast<std::int64_t>(lb)) + " point " +
                                str(static_cast<std::int64_t>(kb)) + " repeats loop " +
                                str(static_cast<std::int64_t>(la)) + " point " +
                                str(static_cast<std::int64_t>(ka)) + " at " +
                                internal::fmt_point(pts[order[i]]));
      }
    }
  }
  if (const auto c = geometry::find_crossing(pts, segs)) {
    const auto [la, ea] = seg_where[c->first];
    const auto [lb, eb] = seg_where[c->second];
    const char* how = c->kind == geometry::SegmentIntersection::kProper    ? " crosses "
                      : c->kind == geometry::SegmentIntersection::kOverlap ? " overlaps "
                                                                           : " touches ";
    return invalid_argument(where(la, ea) + how + where(lb, eb) +
                            (la == lb ? " (self-intersecting loop)" : " (loops cross)"));
  }
  // Nesting: the loop of largest area is the outer one; every other loop lies inside it and
  // outside every other hole (no islands inside holes).
  std::size_t outer = 0;
  for (std::size_t li = 1; li < loops.size(); ++li) {
    if (std::abs(loop_area(loops[li])) > std::abs(loop_area(loops[outer]))) outer = li;
  }
  for (std::size_t li = 0; li < loops.size(); ++li) {
    if (li == outer) continue;
    const Vec2 p = loops[li].points[0];
    if (point_in_loop(loops[outer].points, p) < 0) {
      return invalid_argument("loop " + str(static_cast<std::int64_t>(li)) +
                              " (a hole) lies outside the outer loop " +
                              str(static_cast<std::int64_t>(outer)));
    }
    for (std::size_t lj = 0; lj < loops.size(); ++lj) {
      if (lj == outer || lj == li) continue;
      if (point_in_loop(loops[lj].points, p) > 0) {
        return invalid_argument("loop " + str(static_cast<std::int64_t>(li)) +
                                " lies inside hole " + str(static_cast<std::int64_t>(lj)) +
                                " (islands inside holes are not supported)");
      }
    }
  }
  return Status();
}

void Domain::bounds(Vec2& lo, Vec2& hi) const {
  lo = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  hi = -lo;
  bool any = false;
  for (const BoundaryLoop& l : loops) {
    for (const Vec2& p : l.points) {
      if (!is_finite(p)) continue;
      any = true;
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
  }
  if (!any) lo = hi = Vec2{};
}

}  // namespace amesh
