// File: amesh/mesh/locate.cc
//
// locate(): a remembering stochastic visibility walk (Devillers, Pion & Teillaud 2002) with
// exact orientation tests. Each step crosses an edge that separates the current triangle from
// p, never the edge it came through, trying the edges in a pseudo-random rotation so that
// the walk cannot cycle for ever on non-Delaunay meshes. The walk is bounded; when it leaves
// the mesh through a boundary edge (a concave boundary or a point outside) or exhausts the
// bound, a scan of every triangle answers exactly. No allocation on any path.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "amesh/geometry/predicates.h"
#include "amesh/mesh/mesh.h"

namespace amesh {
namespace {

using geometry::orient2d;

inline bool vertex_ok(const Mesh& m, Index v) {
  return static_cast<std::uint32_t>(v) < static_cast<std::uint32_t>(m.xy.size());
}

inline bool tri_ok(const Mesh& m, Index t) {
  if (static_cast<std::uint32_t>(t) >= static_cast<std::uint32_t>(m.tri.size())) return false;
  const auto& v = m.tri[t];
  return vertex_ok(m, v[0]) && vertex_ok(m, v[1]) && vertex_ok(m, v[2]);
}

// Barycentric coordinates of p in triangle t (known to contain p): sub-areas relative to p,
// zeroed where the exact orientation is 0, normalised by their sum (so they sum to 1).
Location inside_location(const Mesh& m, Index t, Vec2 p) {
  const auto& v = m.tri[t];
  const Vec2 a = m.xy[v[0]];
  const Vec2 b = m.xy[v[1]];
  const Vec2 c = m.xy[v[2]];
  double w[3] = {cross(b - p, c - p), cross(c - p, a - p), cross(a - p, b - p)};
  const Vec2 e[3][2] = {{b, c}, {c, a}, {a, b}};
  for (int j = 0; j < 3; ++j) {
    w[j] = orient2d(e[j][0], e[j][1], p) == 0 ? 0.0 : std::max(0.0, w[j]);
  }
  const double s = w[0] + w[1] + w[2];
  Location loc;
  loc.triangle = t;
  if (s > 0.0 && std::isfinite(s)) {
    loc.bary = {w[0] / s, w[1] / s, w[2] / s};
  } else {
    loc.bary = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
  }
  loc.nearest_triangle = t;
  loc.nearest_point = p;
  return loc;
}

// Exact scan of every triangle; then, for points outside, the nearest boundary point.
Location scan(const Mesh& m, Vec2 p) {
  const Index nt = m.num_triangles();
  for (Index t = 0; t < nt; ++t) {
    if (!tri_ok(m, t)) continue;
    const auto& v = m.tri[t];
    const Vec2 a = m.xy[v[0]];
    const Vec2 b = m.xy[v[1]];
    const Vec2 c = m.xy[v[2]];
    // Bounding-box rejection: comparisons of doubles, exact.
    if (p.x < std::min({a.x, b.x, c.x}) || p.x > std::max({a.x, b.x, c.x}) ||
        p.y < std::min({a.y, b.y, c.y}) || p.y > std::max({a.y, b.y, c.y})) {
      continue;
    }
    if (orient2d(b, c, p) >= 0 && orient2d(c, a, p) >= 0 && orient2d(a, b, p) >= 0 &&
        orient2d(a, b, c) > 0) {
      return inside_location(m, t, p);
    }
  }
  // Outside: the nearest point over the boundary edges (tri_nbr == -1), or over every edge
  // when there is no adjacency (for a point outside, the nearest point of the mesh is on its
  // boundary anyway).
  const bool adj = m.tri_nbr.size() == m.tri.size();
  Location loc;
  double best = std::numeric_limits<double>::infinity();
  for (Index t = 0; t < nt; ++t) {
    if (!tri_ok(m, t)) continue;
    const auto& v = m.tri[t];
    for (int j = 0; j < 3; ++j) {
      if (adj && m.tri_nbr[t][j] != kNone) continue;
      const Vec2 a = m.xy[v[kTriEdge[j][0]]];
      const Vec2 b = m.xy[v[kTriEdge[j][1]]];
      const Vec2 q = geometry::closest_point_on_segment(a, b, p);
      const double d = norm2(q - p);
      if (d < best) {
        best = d;
        loc.nearest_triangle = t;
        loc.nearest_point = q;
      }
    }
  }
  return loc;
}

}  // namespace

Location locate(const Mesh& mesh, Vec2 p, Index hint) {
  const Index nt = mesh.num_triangles();
  if (nt == 0 || !is_finite(p)) return Location{};
  if (mesh.tri_nbr.size() != mesh.tri.size() || mesh.tri_nbr_edge.size() != mesh.tri.size()) {
    return scan(mesh, p);
  }
  Index t = (hint >= 0 && hint < nt) ? hint : 0;
  int from = -1;  // local edge of t we entered through
  std::uint32_t rng = 0x9E3779B9u ^ static_cast<std::uint32_t>(t);
  const std::int64_t max_steps = static_cast<std::int64_t>(nt) + 64;
  for (std::int64_t step = 0; step < max_steps; ++step) {
    if (!tri_ok(mesh, t)) return scan(mesh, p);
    const auto& v = mesh.tri[t];
    const Vec2 x[3] = {mesh.xy[v[0]], mesh.xy[v[1]], mesh.xy[v[2]]};
    rng = rng * 1664525u + 1013904223u;
    const int start = static_cast<int>((rng >> 16) % 3u);
    int cross_edge = -1;
    for (int r = 0; r < 3; ++r) {
      const int j = (start + r) % 3;
      if (j == from) continue;
      if (orient2d(x[kTriEdge[j][0]], x[kTriEdge[j][1]], p) < 0) {
        cross_edge = j;
        break;
      }
    }
    if (cross_edge < 0) return inside_location(mesh, t, p);
    const Index next = mesh.tri_nbr[t][cross_edge];
    if (next == kNone) break;  // left the mesh: concave boundary or p outside
    const int next_from = mesh.tri_nbr_edge[t][cross_edge];
    if (next_from < 0 || next_from > 2) break;
    from = next_from;
    t = next;
  }
  return scan(mesh, p);
}

}  // namespace amesh
