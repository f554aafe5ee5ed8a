// File: amesh/generate/inserter.h  (internal)
//
// Inserter: inserts a point into the triangulation (walk, closeness checks, split, local
// reconnection), moves a vertex, and clears the scaffold vertices that a new vertex comes near.
// Each stage that inserts points makes one.
//
//   Inserter ins(tri, ctx, stats);
//   const Index x = ins.try_insert(p, tri.vt[source], tri.hint[source], 0.7071);
//   if (x == kNone && ins.last_near() != kNone) { /* refused: too close to last_near() */ }
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "amesh/generate/advance_stats.h"
#include "amesh/generate/context.h"
#include "amesh/generate/triangulation.h"

namespace amesh::gen {

inline constexpr double kMerge = 0.5;  // candidates from one vertex closer than this are merged
inline constexpr double kEdgeClose =
    0.45;  // ... and closer than this to a constrained edge rejected

class Inserter {
 public:
  // The closeness checks' marks reserve the mesh's capacity: no copies as they grow.
  Inserter(Tri& tri, Context& ctx, AdvanceStats& stats);

  // Tries to insert p (walk from start triangle). Returns the new vertex or kNone.
  // Closer than `too_close` to a vertex, or than `edge_close` to a boundary edge (in the metric)
  // is refused.
  Index try_insert(Vec2 p, Index start, LocateHint hint_seed, double too_close,
                   double edge_close = kEdgeClose);

  // Removes scaffold vertex y and reconnects where it was. A vertex Tri::remove_vertex() cannot
  // remove (none seen) stays as an ordinary vertex. Returns whether it was removed.
  bool remove_scaffold_vertex(Index y);

  // Locate points by walks that go around holes and re-entrant corners (Tri::walk go_around):
  // for points known to be inside the domain, far from where the walk starts.
  void set_go_around(bool on) { go_around_ = on; }
  // Boundary edges' distances also in the metric at the foot (wall_near()).
  void set_wall_metric_at_foot(bool on) { wall_at_foot_ = on; }
  // Closeness measured in the candidate's own metric (capped by the turn rate at its point, as
  // the vertex will be), not in the current BendScope's cap: for the repair, which runs outside
  // the scopes of the stages that placed the vertices around.
  void set_own_metric_near(bool on) { own_metric_near_ = on; }

  // The vertex the last refused candidate was too close to (kNone: a boundary edge, or the
  // walk, refused it).
  Index last_near() const { return last_near_; }

  // Moves the interior vertex x to q when every triangle around it stays positive and q is
  // not too close to a boundary edge there; then reconnects around it.
  bool try_move(Index x, Vec2 q);

 private:
  // Removes the scaffold vertices closer than kScaffoldClear to the new vertex x (its
  // neighbours, and those the candidate check passed by), before the front reaches them: the
  // triangles ahead of a front row must stay large for its edges to be found.
  void clear_scaffold_near(Index x);
  // Any vertex closer than `limit` in the metric, or a constrained edge closer than kEdgeClose:
  // those of the triangles that meet p's metric ball of 1.5 limit (a flood across the edges that
  // ball crosses, from t0 and its neighbours; at most kMaxVisit triangles). A fixed number of
  // steps from t0 missed vertices when p fell into a long triangle not yet refined: columns of
  // near-duplicate vertices 0.01 apart in the metric.
  bool too_near(Vec2 p, const Metric2& mp, Index t0, double limit, double edge_close = kEdgeClose);
  // Whether p (metric mp) is closer than `limit` to the boundary edge (a, b): in mp, or, with
  // wall_at_foot_, in the mean of mp's distance and that in the metric at the foot of p on the
  // edge (as a vertex's distance is the mean of its and p's). For the report's repair: a metric
  // discontinuous across a corner's bisector (the boundary layers of two walls, each with the
  // normal of the nearest) is coarse across the other wall on either side, so every split point
  // near the corner was too close to one wall in its own metric, and the corner's edges stayed
  // at 3-5 in the metric.
  bool wall_near(Vec2 p, const Metric2& mp, Index ia, Index ib, double limit) const;

  Tri& tri_;
  Context& ctx_;
  AdvanceStats& stats_;
  Index last_near_ = kNone;
  bool go_around_ = false;
  bool wall_at_foot_ = false;
  bool own_metric_near_ = false;
  std::vector<std::pair<Index, int>> stack_;
  std::vector<Index> ring_;
  std::vector<Index> visited_;
  std::vector<Index> scaffold_hit_;  // scaffold vertices met by the last too_near()
  std::vector<Index> changed_;
  // too_near(): triangle visited in flood number stamp_, vertex measured in call number vcall_
  std::vector<std::uint32_t> mark_;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> vstamp_;
  std::uint32_t vcall_ = 0;
};

}  // namespace amesh::gen
