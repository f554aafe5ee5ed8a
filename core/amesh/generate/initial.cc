#include "amesh/generate/initial.h"

#include <algorithm>
#include <cstdint>
#include <deque>

#include "amesh/geometry/predicates.h"

namespace amesh::gen {
namespace {

// Finds the edge from a to b, or the first triangle around a that the segment a->b leaves
// through (the edge opposite a crossed by the segment). Returns the edge's triangle and local
// index j of the edge (b in case of the direct edge: the local index of the edge {a, b}).
struct Start {
  bool has_edge = false;
  Index tri = kNone;
  int j = -1;
  bool collinear_vertex = false;  // the segment runs through another vertex
};

Start find_start(const Tri& tri, Index a, Index b, std::vector<Index>& fan) {
  Start s;
  fan.clear();
  tri.ring(a, fan);
  const Vec2 pa = tri.xy[a], pb = tri.xy[b];
  for (Index t : fan) {
    const int i = tri.vertex_index(t, a);
    const Index c = tri.v[t][next3(i)], d = tri.v[t][prev3(i)];
    if (c == b || d == b) {
      s.has_edge = true;
      s.tri = t;
      s.j = tri.edge_index(t, a, b);
      return s;
    }
  }
  for (Index t : fan) {
    const int i = tri.vertex_index(t, a);
    const Index c = tri.v[t][next3(i)], d = tri.v[t][prev3(i)];
    const int o1 = geometry::orient2d(pa, tri.xy[c], pb);  // b left of a->c ?
    const int o2 = geometry::orient2d(pa, pb, tri.xy[d]);  // d left of a->b ?
    if (o1 >= 0 && o2 >= 0) {
      if (o1 == 0 || o2 == 0) {
        s.collinear_vertex = true;
        return s;
      }
      s.tri = t;
      s.j = i;  // edge opposite a = (c, d)
      return s;
    }
  }
  return s;
}

// Up to this many boundary points the loop order is kept (its fans stay small).
constexpr std::size_t kLoopOrderUpTo = 4096;

// Morton (Z-order) key of p in the box [lo, lo + span]^2, 16 bits per coordinate.
std::uint32_t morton(Vec2 p, Vec2 lo, double span) {
  const auto q = [&](double v) {
    const double f = span > 0 ? (v / span) : 0.0;
    return static_cast<std::uint32_t>(std::clamp(f, 0.0, 1.0) * 65535.0);
  };
  std::uint32_t x = q(p.x - lo.x), y = q(p.y - lo.y), key = 0;
  for (int b = 0; b < 16; ++b) key |= ((x >> b) & 1u) << (2 * b) | ((y >> b) & 1u) << (2 * b + 1);
  return key;
}

// The order in which to insert the points: 0..n-1 up to `loop_up_to` points; beyond, a
// biased randomised insertion order (a fixed-seed shuffle cut into rounds of doubling size,
// each round in Z-order, so walks stay short): deterministic.
std::vector<Index> insertion_order(const std::vector<Vec2>& xy, std::size_t loop_up_to) {
  const std::size_t n = xy.size();
  std::vector<Index> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<Index>(i);
  if (n <= loop_up_to) return order;
  std::uint64_t state = 0x853c49e6748fea9bULL;  // splitmix64, fixed seed
  const auto next = [&state] {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  for (std::size_t i = n - 1; i > 0; --i) std::swap(order[i], order[next() % (i + 1)]);
  Vec2 lo = xy[0], hi = xy[0];
  for (const Vec2& p : xy) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  const double span = std::max(hi.x - lo.x, hi.y - lo.y);
  std::vector<std::uint32_t> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = morton(xy[i], lo, span);
  for (std::size_t begin = 0, size = 64; begin < n; begin += size, size *= 2) {
    const auto b = order.begin() + static_cast<std::ptrdiff_t>(begin);
    const auto e = order.begin() + static_cast<std::ptrdiff_t>(std::min(n, begin + size));
    std::stable_sort(b, e, [&](Index x, Index y) {
      return key[static_cast<std::size_t>(x)] < key[static_cast<std::size_t>(y)];
    });
  }
  return order;
}

bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  return geometry::segment_intersection(a, b, c, d) == geometry::SegmentIntersection::kProper;
}

}  // namespace

void lawson_euclidean(Tri& tri, std::vector<std::pair<Index, int>>& stack) {
  int guard = 0;
  while (!stack.empty() && guard++ < 1 << 22) {
    auto [t, j] = stack.back();
    stack.pop_back();
    const Index u = tri.nbr[t][j];
    if (u == kNone || tri.constrained(t, j)) continue;
    const int k = tri.nbr_index(u, t);
    const Index a = tri.v[t][j], b = tri.v[t][next3(j)], c = tri.v[t][prev3(j)];
    const Index d = tri.v[u][k];
    if (geometry::incircle(tri.xy[a], tri.xy[b], tri.xy[c], tri.xy[d]) <= 0) continue;
    if (!tri.flippable(t, j)) continue;
    tri.flip(t, j);
    // t = (a, b, d), u = (d, c, a): the edges opposite a are the new outer ones.
    stack.push_back({t, 0});  // (b, d)
    stack.push_back({u, 2});  // (d, c)
  }
}

Expected<Tri> initial_triangulation(const BoundaryPoints& bp, Context& ctx) {
  Tri tri;
  const Index nb = static_cast<Index>(bp.xy.size());
  tri.xy.reserve(nb + 4);
  Vec2 lo = bp.xy[0], hi = bp.xy[0];
  for (const Vec2& p : bp.xy) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  const double span = std::max(hi.x - lo.x, hi.y - lo.y);
  const Vec2 blo = lo - Vec2{span, span}, bhi = hi + Vec2{span, span};
  for (Index i = 0; i < nb; ++i) {
    tri.add_vertex(bp.xy[i], bp.met[i], bp.hint[i],
                   bp.corner[i] ? (kVBoundary | kVCorner) : kVBoundary);
  }
  const Index b0 = tri.add_vertex(blo, Metric2(), {}, kVBox);
  const Index b1 = tri.add_vertex({bhi.x, blo.y}, Metric2(), {}, kVBox);
  const Index b2 = tri.add_vertex(bhi, Metric2(), {}, kVBox);
  const Index b3 = tri.add_vertex({blo.x, bhi.y}, Metric2(), {}, kVBox);
  const Index t0 = tri.add_triangle(b0, b1, b2);
  const Index t1 = tri.add_triangle(b0, b2, b3);
  tri.nbr[t0][1] = t1;  // edge (b2, b0)
  tri.nbr[t1][2] = t0;  // edge (b0, b2)

  // Insert the boundary points in loop order (spatially coherent walks), or, for many points,
  // in a biased randomised order (Amenta, Choi & Rote): in loop order each point lands next to
  // the last one, in the fan the boundary so far makes with the box, and its insertion flips
  // a number of edges that grows with the points before it (quadratic: 20k boundary points
  // took 2.0 s).
  std::vector<std::pair<Index, int>> stack;
  Index last = t0;
  const std::vector<Index> order = insertion_order(bp.xy, kLoopOrderUpTo);
  for (const Index i : order) {
    if (ctx.cancelled(256)) return cancelled("cancelled during the initial triangulation");
    WalkResult w = tri.walk(last, tri.xy[i]);
    if (w.kind == WalkResult::kOnVertex) {
      return invalid_argument("boundary point " + std::to_string(i) + " coincides with another");
    }
    if (w.kind != WalkResult::kInside && w.kind != WalkResult::kOnEdge) {
      return internal_error("initial triangulation: point location failed");
    }
    stack.clear();
    tri.split_at(w, i, stack);
    lawson_euclidean(tri, stack);
    last = tri.vt[i];
  }

  // Recover the boundary edges by flipping the edges that cross them.
  std::vector<Index> fan;
  std::deque<std::pair<Index, Index>> crossing;  // edges as vertex pairs
  for (std::size_t e = 0; e < bp.edges.size(); ++e) {
    const Index a = bp.edges[e][0], b = bp.edges[e][1];
    for (int attempt = 0;; ++attempt) {
      Start s = find_start(tri, a, b, fan);
      if (s.collinear_vertex) {
        return invalid_argument("boundary edge " + std::to_string(e) +
                                " passes through another boundary point");
      }
      if (s.has_edge) break;
      if (s.tri == kNone || attempt > 1 << 16) {
        return internal_error("boundary recovery failed at edge " + std::to_string(e));
      }
      // Collect the edges crossed by a->b.
      crossing.clear();
      Index t = s.tri;
      int j = s.j;
      for (int guard = 0; guard < 1 << 20; ++guard) {
        const Index c = tri.v[t][next3(j)], d = tri.v[t][prev3(j)];
        crossing.push_back({c, d});
        const Index u = tri.nbr[t][j];
        if (u == kNone) return internal_error("boundary recovery left the box");
        const int k = tri.nbr_index(u, t);
        const Index w = tri.v[u][k];
        if (w == b) break;
        const int o = geometry::orient2d(tri.xy[a], tri.xy[b], tri.xy[w]);
        if (o == 0) {
          return invalid_argument("boundary edge " + std::to_string(e) +
                                  " passes through another boundary point");
        }
        // Leave u through the edge that the segment crosses: with c right of a->b and d left,
        // that is (c, w), opposite d, when w is left, and (w, d), opposite c, when w is right.
        t = u;
        j = (o > 0) ? tri.vertex_index(u, d) : tri.vertex_index(u, c);
      }
      // Flip crossing edges whose quads are convex until none crosses.
      int budget = 64 * static_cast<int>(crossing.size()) + 64;
      while (!crossing.empty() && budget-- > 0) {
        auto [c, d] = crossing.front();
        crossing.pop_front();
        // Find the edge (c, d) from c's fan.
        fan.clear();
        tri.ring(c, fan);
        Index te = kNone;
        int je = -1;
        for (Index f : fan) {
          const int jj = tri.edge_index(f, c, d);
          if (jj >= 0) {
            te = f;
            je = jj;
            break;
          }
        }
        if (te == kNone) continue;  // already flipped away
        if (!segments_cross(tri.xy[a], tri.xy[b], tri.xy[c], tri.xy[d])) continue;
        if (!tri.flippable(te, je)) {
          crossing.push_back({c, d});
          continue;
        }
        tri.flip(te, je);
        // The new edge is (a', d') with t = (x, y, z): new diagonal is edge 1 of te (d, a).
        const Index n0 = tri.v[te][0], n2 = tri.v[te][2];
        if (!((n0 == a && n2 == b) || (n0 == b && n2 == a)) &&
            segments_cross(tri.xy[a], tri.xy[b], tri.xy[n0], tri.xy[n2])) {
          crossing.push_back({n0, n2});
        }
      }
    }
    // Mark the edge constrained on both sides.
    Start s = find_start(tri, a, b, fan);
    const Index t = s.tri;
    const int j = s.j;
    tri.ref[t][j] = bp.edge_ref[e];
    const Index u = tri.nbr[t][j];
    if (u != kNone) tri.ref[u][tri.nbr_index(u, t)] = bp.edge_ref[e];
  }

  // Remove the outside: parity of constrained edges crossed from the box.
  const Index nt = tri.num_tri_slots();
  std::vector<int> depth(nt, -1);
  std::vector<Index> queue, next;
  for (Index t = 0; t < nt; ++t) {
    for (Index x : tri.v[t]) {
      if (tri.vflag[x] & kVBox) {
        depth[t] = 0;
        queue.push_back(t);
        break;
      }
    }
  }
  for (int level = 0; !queue.empty(); ++level) {
    next.clear();
    // Flood the current level without crossing constraints; constrained neighbours go next.
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      const Index t = queue[qi];
      for (int j = 0; j < 3; ++j) {
        const Index u = tri.nbr[t][j];
        if (u == kNone || depth[u] >= 0) continue;
        if (tri.constrained(t, j)) {
          next.push_back(u);
        } else {
          depth[u] = level;
          queue.push_back(u);
        }
      }
    }
    queue.clear();
    for (Index u : next) {
      if (depth[u] < 0) {
        depth[u] = level + 1;
        queue.push_back(u);
      }
    }
  }
  for (Index t = 0; t < nt; ++t) {
    if (depth[t] < 0 || depth[t] % 2 == 0) tri.kill_triangle(t);
  }
  for (Index t = 0; t < nt; ++t) {
    if (!tri.alive[t]) continue;
    for (int j = 0; j < 3; ++j) {
      const Index u = tri.nbr[t][j];
      if (u != kNone && !tri.alive[u]) tri.nbr[t][j] = kNone;
    }
  }
  tri.compact();
  return tri;
}

}  // namespace amesh::gen
