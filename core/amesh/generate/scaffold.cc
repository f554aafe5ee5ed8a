#include "amesh/generate/scaffold.h"

#include <cstddef>
#include <cstdint>
#include <vector>

#include "amesh/generate/inserter.h"

namespace amesh::gen {

Status insert_scaffold(Tri& tri, Context& ctx, AdvanceStats& stats, const Mesh& coarse) {
  // Refusals here are not the front's: its counters are left as they were.
  const std::int64_t rejected_close = stats.rejected_close;
  const std::int64_t rejected_outside = stats.rejected_outside;
  Inserter ins(tri, ctx, stats);
  ins.set_go_around(true);
  Index first = 0;
  while (first < tri.num_tri_slots() && !tri.alive[first]) ++first;
  if (first >= tri.num_tri_slots()) return {};
  const std::size_t n = coarse.xy.size();
  std::vector<char> boundary(n, 0);
  for (const auto& e : coarse.edge) boundary[e[0]] = boundary[e[1]] = 1;
  // Each point is walked to from the triangle of an inserted neighbour in the coarse mesh (found
  // through the triangles around it, v2t): the coarse edge between them lies in the domain,
  // where a walk from the point inserted just before may be blocked by a hole or a re-entrant
  // corner in between.
  if (coarse.v2t_offsets.size() != n + 1)
    return invalid_argument("scaffold mesh without adjacency");
  const auto& off = coarse.v2t_offsets;
  const auto neighbours = [&](std::size_t i, auto&& visit) {
    for (Index k = off[i]; k < off[i + 1]; ++k)
      for (Index y : coarse.tri[static_cast<std::size_t>(coarse.v2t[static_cast<std::size_t>(k)])])
        if (static_cast<std::size_t>(y) != i && visit(static_cast<std::size_t>(y))) return;
  };
  std::vector<Index> fine(n, kNone);  // the scaffold vertex made from coarse vertex i
  std::vector<char> seen(n, 0);
  std::vector<std::size_t> queue;
  Index last = first;  // triangle of the last scaffold vertex inserted
  LocateHint last_hint;
  // A point in the coarse mesh's breadth-first order, from up to 4 inserted neighbours'
  // triangles, then from the last one inserted.
  const auto place = [&](std::size_t i) {
    int tries = 0;
    const auto attempt = [&](Index start, LocateHint h) {
      ++tries;
      const std::int64_t outside = stats.rejected_outside;
      const Index x = ins.try_insert(coarse.xy[i], start, h, kScaffoldClear, kScaffoldClear);
      if (x != kNone) {
        tri.vflag[x] = static_cast<std::uint8_t>(tri.vflag[x] | kVScaffold);
        ++tri.scaffold_alive;
        ++stats.scaffold_inserted;
        fine[i] = x;
        last = tri.vt[x];
        last_hint = tri.hint[x];
        return true;
      }
      return stats.rejected_outside == outside;  // refused as too close: done with it
    };
    bool done = false;
    neighbours(i, [&](std::size_t j) {
      const Index y = fine[j];
      if (y != kNone && tri.vt[y] != kNone) done = attempt(tri.vt[y], tri.hint[y]);
      return done || tries >= 4;
    });
    if (!done) attempt(last, last_hint);
  };
  for (std::size_t root = 0; root < n; ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    queue.assign(1, root);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::size_t i = queue[q];
      if (ctx.cancelled(256)) return cancelled("cancelled while inserting the scaffold");
      if (!boundary[i]) place(i);
      neighbours(i, [&](std::size_t y) {
        if (!seen[y]) {
          seen[y] = 1;
          queue.push_back(y);
        }
        return false;
      });
    }
  }
  stats.rejected_close = rejected_close;
  stats.rejected_outside = rejected_outside;
  return {};
}

Index remove_scaffold(Tri& tri, Context& ctx, AdvanceStats& stats) {
  Inserter ins(tri, ctx, stats);
  Index kept = 0;
  for (Index x = 0; x < tri.num_vertices() && tri.scaffold_alive > 0; ++x) {
    if (!(tri.vflag[x] & kVScaffold)) continue;
    if (!ins.remove_scaffold_vertex(x)) ++kept;
  }
  return kept;
}

}  // namespace amesh::gen
