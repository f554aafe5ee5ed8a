#include "amesh/generate/flips.h"

#include <algorithm>
#include <cstddef>
#include <vector>

#include "amesh/generate/edge_measure.h"
#include "amesh/generate/fill.h"

namespace amesh::gen {

int flip_long_edges(Tri& tri, Context& ctx, int max_sweeps, EdgeLengthMemo* memo) {
  const auto measured = [&](Index a, Index b) {
    if (memo) return memo->get(tri, ctx.field(), a, b);
    LocateHint h = tri.hint[a];
    return edge_length(ctx.field(), tri.xy[a], tri.xy[b], h, 8);
  };
  int total = 0;
  // Whether an edge is long by its vertex metrics depends on its ends only, and only flips make
  // new edges (in the two triangles they change): after the first sweep, the triangles worth
  // scanning are those that had a long edge, and those a flip changed (taken in the same index
  // order, within the sweep too), which keeps the later sweeps' flips those of full scans.
  std::vector<Index> scan, next;  // sorted triangle indices (after the first sweep)
  std::vector<char> listed;
  const auto note = [&](Index t) {  // t (not yet listed) has a long edge or was changed
    if (!listed[static_cast<std::size_t>(t)]) {
      listed[static_cast<std::size_t>(t)] = 1;
      next.push_back(t);
    }
  };
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    int flips = 0;
    const bool full = sweep == 0;
    listed.assign(static_cast<std::size_t>(tri.num_tri_slots()), 0);
    next.clear();
    std::size_t pos = 0;
    for (Index t = 0;; ++t) {
      if (!full) {  // the next listed triangle (the list may grow ahead of pos)
        if (pos >= scan.size()) break;
        t = scan[pos++];
      } else if (t >= tri.num_tri_slots()) {
        break;
      }
      if (ctx.cancelled(4096)) return total + flips;
      if (!tri.alive[t]) continue;
      for (int j = 0; j < 3; ++j) {
        const Index u = tri.nbr[t][j];
        if (u == kNone || tri.constrained(t, j)) continue;
        const Index b = tri.v[t][next3(j)], c = tri.v[t][prev3(j)];
        if (!vertex_edge_longer(tri, b, c, kFillSplit)) continue;
        note(t);
        const double l = measured(b, c);
        if (l <= kFillSplit) continue;
        const Index a = tri.v[t][j], d = tri.v[u][tri.nbr_index(u, t)];
        if (!tri.flippable(t, j) || measured(a, d) >= l) continue;
        tri.flip(t, j);
        ++flips;
        note(u);
        // u, changed, is scanned later in this sweep when its index is higher (as in a full
        // scan): insert it into the rest of the list.
        if (!full && u > t) {
          const auto rest = scan.begin() + static_cast<std::ptrdiff_t>(pos);
          const auto at = std::lower_bound(rest, scan.end(), u);
          if (at == scan.end() || *at != u) scan.insert(at, u);
        }
        break;  // t changed
      }
    }
    total += flips;
    if (flips == 0) break;
    std::sort(next.begin(), next.end());
    scan.swap(next);
  }
  return total;
}

int flip_flat_triangles(Tri& tri, int max_sweeps) {
  // Twice the area over the longest edge squared, computed as a reader of the written mesh
  // computes the area: (b - a) x (c - a) in doubles, in the stored vertex order.
  const auto flatness = [&](Index a, Index b, Index c) {
    const Vec2 pa = tri.xy[a], pb = tri.xy[b], pc = tri.xy[c];
    const double cr = (pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x);
    const double l2 = std::max({norm2(pb - pa), norm2(pc - pb), norm2(pa - pc)});
    return l2 > 0 ? cr / l2 : 0.0;
  };
  constexpr double kFlat = 1e-10;
  int total = 0;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    int flips = 0;
    for (Index t = 0; t < tri.num_tri_slots(); ++t) {
      if (!tri.alive[t]) continue;
      const auto v = tri.v[t];
      const double f = flatness(v[0], v[1], v[2]);
      if (f > kFlat) continue;
      // The edge opposite the flat angle is the longest.
      int j = 0;
      double best = -1;
      for (int k = 0; k < 3; ++k) {
        const double l2 = norm2(tri.xy[v[prev3(k)]] - tri.xy[v[next3(k)]]);
        if (l2 > best) {
          best = l2;
          j = k;
        }
      }
      if (!tri.flippable(t, j)) continue;
      const Index u = tri.nbr[t][j];
      const Index a = v[j], b = v[next3(j)], c = v[prev3(j)];
      const Index d = tri.v[u][tri.nbr_index(u, t)];
      // After the flip t = (a, b, d) and u = (d, c, a).
      if (std::min(flatness(a, b, d), flatness(d, c, a)) <= f) continue;
      tri.flip(t, j);
      ++flips;
    }
    total += flips;
    if (flips == 0) break;
  }
  return total;
}

}  // namespace amesh::gen
