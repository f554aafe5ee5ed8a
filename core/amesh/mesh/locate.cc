// File: amesh/mesh/locate.cc
//
// locate() and Locator. locate(): a remembering stochastic visibility walk (Devillers, Pion &
// Teillaud 2002) with exact orientation tests. Each step crosses an edge that separates the current
// triangle from p, never the edge it came through, trying the edges in a pseudo-random rotation so
// that the walk cannot cycle for ever on non-Delaunay meshes. The walk is bounded; when it leaves
// the mesh through a boundary edge (a concave boundary or a point outside) or exhausts the
// bound, a scan of every triangle answers exactly. No allocation on any path.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "amesh/geometry/predicates.h"
#include "amesh/mesh/locator.h"
#include "amesh/mesh/mesh.h"
#include "amesh/mesh/strict_filter.h"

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

// The location in t of p with non-negative sub-area weights w: normalised by their sum (the
// centroid when they are all zero or not finite).
Location location_from_weights(Index t, Vec2 p, const double (&w)[3]) {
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
  return location_from_weights(t, p, w);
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

// The walk; true with *out filled when it found the triangle containing p, false when it left
// the mesh, exhausted its step bound or met a bad index.
bool walk(const Mesh& mesh, Vec2 p, Index hint, Location* out) {
  const Index nt = mesh.num_triangles();
  Index t = (hint >= 0 && hint < nt) ? hint : 0;
  int from = -1;  // local edge of t we entered through
  std::uint32_t rng = 0x9E3779B9u ^ static_cast<std::uint32_t>(t);
  const std::int64_t max_steps = static_cast<std::int64_t>(nt) + 64;
  for (std::int64_t step = 0; step < max_steps; ++step) {
    if (!tri_ok(mesh, t)) return false;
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
    if (cross_edge < 0) {
      *out = inside_location(mesh, t, p);
      return true;
    }
    const Index next = mesh.tri_nbr[t][cross_edge];
    if (next == kNone) return false;  // left the mesh: concave boundary or p outside
    const int next_from = mesh.tri_nbr_edge[t][cross_edge];
    if (next_from < 0 || next_from > 2) return false;
    from = next_from;
    t = next;
  }
  return false;
}

// p strictly inside triangle t (a valid index with valid vertices), by the bounding box (exact
// comparisons) and three exact orientations.
bool strictly_inside(const Mesh& m, Index t, Vec2 p) {
  if (!tri_ok(m, t)) return false;
  const auto& v = m.tri[t];
  const Vec2 a = m.xy[v[0]], b = m.xy[v[1]], c = m.xy[v[2]];
  // With p strictly inside the box of the three, none of them is p and all are finite.
  if (!(p.x > std::min(a.x, std::min(b.x, c.x)) && p.x < std::max(a.x, std::max(b.x, c.x)) &&
        p.y > std::min(a.y, std::min(b.y, c.y)) && p.y < std::max(a.y, std::max(b.y, c.y)))) {
    return false;
  }
  return is_finite(a) && is_finite(b) && is_finite(c) && orient2d(b, c, p) > 0 &&
         orient2d(c, a, p) > 0 && orient2d(a, b, p) > 0;
}

// Whether p is strictly inside t (strictly_inside()) and then, in *out, its location from the
// three sub-areas (computed once). Each sub-area's sign is decided by orient2d's first filter
// where it can (a certain sign is the exact one: all positive is strictly inside, hence inside
// the box and finite; one negative is outside); undecided ones go the exact way. Strictly
// inside, no orientation is 0, so inside_location()'s exact zeroing is not needed.
// When p is surely beyond one of t's edges (a certain negative sub-area), *beyond is set to
// that edge's local index (else left as it was).
bool strict_locate(const Mesh& m, Index t, Vec2 p, Location* out, int* beyond = nullptr) {
  if (!tri_ok(m, t)) return false;
  const auto& v = m.tri[t];
  StrictFilter f = strict_filter(m.xy[v[0]], m.xy[v[1]], m.xy[v[2]], p);
  if (f.beyond >= 0) {
    if (beyond != nullptr) *beyond = f.beyond;
    return false;
  }
  if (!f.sure) {
    if (!strictly_inside(m, t, p)) return false;
    for (double& x : f.w) x = std::max(0.0, x);
  }
  *out = location_from_weights(t, p, f.w);
  return true;
}

bool has_walk_adjacency(const Mesh& mesh) {
  return mesh.tri_nbr.size() == mesh.tri.size() && mesh.tri_nbr_edge.size() == mesh.tri.size();
}

}  // namespace

Location locate(const Mesh& mesh, Vec2 p, Index hint) {
  if (mesh.tri.empty() || !is_finite(p)) return Location{};
  Location loc;
  if (has_walk_adjacency(mesh) && walk(mesh, p, hint, &loc)) return loc;
  return scan(mesh, p);
}

// ---------------------------------------------------------------------------------------------
// Locator

namespace {

// Cells of the grid that the segment [a, b] meets (pieces of length <= cell, their boxes).
template <typename F>
void for_segment_cells(Vec2 a, Vec2 b, double cell, const F& cells_of_box) {
  const double len = norm(b - a);
  const int pieces = static_cast<int>(std::clamp(std::ceil(len / cell), 1.0, 1e6));
  for (int k = 0; k < pieces; ++k) {
    const Vec2 u = a + (b - a) * (static_cast<double>(k) / pieces);
    const Vec2 w = a + (b - a) * (static_cast<double>(k + 1) / pieces);
    cells_of_box(Vec2{std::min(u.x, w.x), std::min(u.y, w.y)},
                 Vec2{std::max(u.x, w.x), std::max(u.y, w.y)});
  }
}

}  // namespace

std::size_t Locator::cell_of(Vec2 p, int& ix, int& iy) const {
  // floor() clamped to [0, n - 1]: for the non-negative values kept, truncation is floor.
  const double fx = (p.x - lo_.x) / cell_;
  const double fy = (p.y - lo_.y) / cell_;
  ix = fx >= 0.0 ? (fx < nx_ - 1 ? static_cast<int>(fx) : nx_ - 1) : 0;
  iy = fy >= 0.0 ? (fy < ny_ - 1 ? static_cast<int>(fy) : ny_ - 1) : 0;
  return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) +
         static_cast<std::size_t>(ix);
}

Locator Locator::build(const Mesh& mesh) {
  Locator g;
  const Index nt = mesh.num_triangles();
  if (nt == 0) return g;
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  std::vector<char> good(nt, 0);
  for (Index t = 0; t < nt; ++t) {
    if (!tri_ok(mesh, t)) continue;
    const auto& v = mesh.tri[t];
    const Vec2 a = mesh.xy[v[0]], b = mesh.xy[v[1]], c = mesh.xy[v[2]];
    if (!is_finite(a) || !is_finite(b) || !is_finite(c)) continue;
    good[t] = 1;
    x0 = std::min({x0, a.x, b.x, c.x});
    y0 = std::min({y0, a.y, b.y, c.y});
    x1 = std::max({x1, a.x, b.x, c.x});
    y1 = std::max({y1, a.y, b.y, c.y});
  }
  if (!(x0 <= x1)) return g;  // nothing usable: locate() answers
  const double w = x1 - x0, h = y1 - y0;
  double cell = std::sqrt(w * h / static_cast<double>(nt));
  cell = std::max({cell, std::max(w, h) / static_cast<double>(nt) / 4.0, std::max(w, h) / 65536.0});
  if (!(cell > 0.0) || !std::isfinite(cell)) cell = 1.0;
  g.num_triangles_ = nt;
  g.lo_ = {x0, y0};
  g.hi_ = {x1, y1};
  g.cell_ = cell;
  g.nx_ = std::max(1, static_cast<int>(std::ceil(w / cell)));
  g.ny_ = std::max(1, static_cast<int>(std::ceil(h / cell)));
  const std::size_t ncell = static_cast<std::size_t>(g.nx_) * static_cast<std::size_t>(g.ny_);
  const bool adj = mesh.tri_nbr.size() == mesh.tri.size();

  // Two passes (count, fill) over the same registrations build each CSR.
  const auto boxes = [&](auto&& add_tri, auto&& add_edge) {
    for (Index t = 0; t < nt; ++t) {
      if (!good[t]) continue;
      const auto& v = mesh.tri[t];
      const Vec2 a = mesh.xy[v[0]], b = mesh.xy[v[1]], c = mesh.xy[v[2]];
      int ix0, iy0, ix1, iy1;
      g.cell_of({std::min({a.x, b.x, c.x}), std::min({a.y, b.y, c.y})}, ix0, iy0);
      g.cell_of({std::max({a.x, b.x, c.x}), std::max({a.y, b.y, c.y})}, ix1, iy1);
      for (int iy = iy0; iy <= iy1; ++iy) {
        for (int ix = ix0; ix <= ix1; ++ix) add_tri(static_cast<std::size_t>(iy) * g.nx_ + ix, t);
      }
      for (int j = 0; j < 3; ++j) {
        if (adj && mesh.tri_nbr[t][j] != kNone) continue;
        const Vec2 p = mesh.xy[v[kTriEdge[j][0]]], q = mesh.xy[v[kTriEdge[j][1]]];
        std::size_t last = static_cast<std::size_t>(-1);
        for_segment_cells(p, q, cell, [&](Vec2 blo, Vec2 bhi) {
          int ax, ay, bx, by;
          g.cell_of(blo, ax, ay);
          g.cell_of(bhi, bx, by);
          for (int iy = ay; iy <= by; ++iy) {
            for (int ix = ax; ix <= bx; ++ix) {
              const std::size_t cc = static_cast<std::size_t>(iy) * g.nx_ + ix;
              if (cc == last) continue;  // consecutive pieces in the same cell
              last = cc;
              add_edge(cc, 3 * t + j);
            }
          }
        });
      }
    }
  };
  g.tri_start_.assign(ncell + 1, 0);
  g.edge_start_.assign(ncell + 1, 0);
  boxes([&](std::size_t c, Index) { ++g.tri_start_[c + 1]; },
        [&](std::size_t c, Index) { ++g.edge_start_[c + 1]; });
  for (std::size_t c = 0; c < ncell; ++c) {
    g.tri_start_[c + 1] += g.tri_start_[c];
    g.edge_start_[c + 1] += g.edge_start_[c];
  }
  g.tri_list_.resize(static_cast<std::size_t>(g.tri_start_.back()));
  g.edge_list_.resize(static_cast<std::size_t>(g.edge_start_.back()));
  std::vector<Index> tf(g.tri_start_.begin(), g.tri_start_.end() - 1);
  std::vector<Index> ef(g.edge_start_.begin(), g.edge_start_.end() - 1);
  boxes([&](std::size_t c, Index t) { g.tri_list_[tf[c]++] = t; },
        [&](std::size_t c, Index e) { g.edge_list_[ef[c]++] = e; });
  return g;
}

Location Locator::locate(const Mesh& mesh, Vec2 p, Index hint) const {
  if (num_triangles_ == 0 || mesh.num_triangles() != num_triangles_) {
    return amesh::locate(mesh, p, hint);
  }
  if (!is_finite(p)) return Location{};
  Location loc;
  const bool in_box = p.x >= lo_.x && p.x <= hi_.x && p.y >= lo_.y && p.y <= hi_.y;
  // A triangle that holds p strictly inside is the only one that holds it (in a conforming
  // mesh), so it is also the walk's answer: the hint and the triangles of p's cell are tried
  // first, a few tests instead of a walk of many steps. Points on an edge or a vertex, or
  // outside, are left to the walk and the search below (which decide those ties).
  // (On the box's sides, p is strictly inside no triangle: boundary points go to the walk.)
  const bool inside_box = p.x > lo_.x && p.x < hi_.x && p.y > lo_.y && p.y < hi_.y;
  // A query near the previous one (the hint) is most often in the triangle across the edge of
  // the hint that p is beyond: that one is tried next.
  Index across = kNone;
  if (inside_box) {
    int beyond = -1;
    if (strict_locate(mesh, hint, p, &loc, &beyond)) return loc;
    if (beyond >= 0 && has_walk_adjacency(mesh)) {
      across = mesh.tri_nbr[hint][beyond];
      if (across != kNone && strict_locate(mesh, across, p, &loc)) return loc;
    }
  }
  int ci, cj;
  const std::size_t c = cell_of(p, ci, cj);
  if (inside_box) {
    for (Index k = tri_start_[c]; k < tri_start_[c + 1]; ++k) {
      const Index t = tri_list_[k];
      if (t != hint && t != across && strict_locate(mesh, t, p, &loc)) return loc;
    }
  }
  // Without a usable hint the walk starts in p's cell (from triangle 0 it would cross the mesh).
  Index start = hint;
  if ((start < 0 || start >= num_triangles_) && tri_start_[c] < tri_start_[c + 1]) {
    start = tri_list_[tri_start_[c]];
  }
  if (has_walk_adjacency(mesh) && walk(mesh, p, start, &loc)) return loc;
  if (in_box) {
    for (Index k = tri_start_[c]; k < tri_start_[c + 1]; ++k) {
      const Index t = tri_list_[k];
      if (!tri_ok(mesh, t)) continue;
      const auto& v = mesh.tri[t];
      const Vec2 a = mesh.xy[v[0]], b = mesh.xy[v[1]], d = mesh.xy[v[2]];
      if (p.x < std::min({a.x, b.x, d.x}) || p.x > std::max({a.x, b.x, d.x}) ||
          p.y < std::min({a.y, b.y, d.y}) || p.y > std::max({a.y, b.y, d.y})) {
        continue;
      }
      if (orient2d(b, d, p) >= 0 && orient2d(d, a, p) >= 0 && orient2d(a, b, p) >= 0 &&
          orient2d(a, b, d) > 0) {
        return inside_location(mesh, t, p);
      }
    }
  }
  // Outside: rings of cells around p's (clamped) cell until no closer edge can exist. A cell
  // r rings away is at least (r - 1) cells from p (also for p outside the grid: projecting p
  // onto the grid's box brings it no farther from any point of the box).
  double best = INFINITY;
  const int rmax = std::max(nx_, ny_);
  for (int r = 0; r <= rmax; ++r) {
    if (best < INFINITY && r >= 1) {
      const double bound = (r - 1) * cell_;
      if (bound * bound > best) break;
    }
    const int i0 = ci - r, i1 = ci + r, j0 = cj - r, j1 = cj + r;
    const auto visit = [&](int i, int j) {
      if (i < 0 || i >= nx_ || j < 0 || j >= ny_) return;
      const std::size_t cc = static_cast<std::size_t>(j) * nx_ + i;
      for (Index k = edge_start_[cc]; k < edge_start_[cc + 1]; ++k) {
        const Index e = edge_list_[k];
        const Index t = e / 3;
        if (!tri_ok(mesh, t)) continue;
        const auto& v = mesh.tri[t];
        const Vec2 a = mesh.xy[v[kTriEdge[e % 3][0]]];
        const Vec2 b = mesh.xy[v[kTriEdge[e % 3][1]]];
        const Vec2 q = geometry::closest_point_on_segment(a, b, p);
        const double d = norm2(q - p);
        if (d < best) {
          best = d;
          loc.nearest_triangle = t;
          loc.nearest_point = q;
        }
      }
    };
    for (int i = std::max(i0, 0); i <= std::min(i1, nx_ - 1); ++i) {
      visit(i, j0);
      if (j1 != j0) visit(i, j1);
    }
    for (int j = std::max(j0 + 1, 0); j <= std::min(j1 - 1, ny_ - 1); ++j) {
      visit(i0, j);
      if (i1 != i0) visit(i1, j);
    }
  }
  if (loc.nearest_triangle == kNone) return scan(mesh, p);
  loc.triangle = kNone;
  return loc;
}

}  // namespace amesh
