// File: amesh/generate/advance.h  (internal)
//
// Steps 3-8 of DESIGN.md §2: the front of active edges, point placement (advancing-point or
// advancing-front, aligned with the metric eigenvectors or not), filtering, insertion by
// splitting, local reconnection, repeated until no point is generated; then a fill-in pass that
// splits the edges still too long (where fronts met) so that no edge is left far above unit.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

#include "amesh/generate/context.h"
#include "amesh/generate/triangulation.h"

namespace amesh::gen {

struct AdvanceStats {
  std::int64_t generations = 0;
  std::int64_t proposed = 0, inserted = 0, rejected_close = 0, rejected_outside = 0;
  std::int64_t fill_inserted = 0;
  std::int64_t flips = 0;
};

// Candidate placement from start point s with inward normal n at metric target length.
// Exposed for tests: returns the candidate, the direction used and whether the step was
// shortened by the quadrature check.
struct Placement1 {
  Vec2 p;
  Vec2 dir;
  bool shortened = false;
};
Placement1 place_point(Context& ctx, Vec2 s, const Metric2& ms, LocateHint& hint, Vec2 n,
                       double target, bool aligned);

// Advances from the boundary edges, or (seeds given) from the active edges around those vertices.
Status advance_front(Tri& tri, Context& ctx, AdvanceStats& stats,
                     const std::vector<Index>* seeds = nullptr);
// Splits edges longer than ~1.45 in the metric at their metric midpoint (vertex metrics, and on
// the first pass, when measure_hidden, a quadrature of the field for edges near unit so that a
// fine zone between vertices is found); appends the new vertices to *inserted when given.
// `measured` (optional) remembers the edges already measured by quadrature across calls, so an
// edge that survives from one call to the next is not measured again.
Status fill_long_edges(Tri& tri, Context& ctx, AdvanceStats& stats,
                       std::vector<Index>* inserted = nullptr, bool measure_hidden = true,
                       std::unordered_set<std::uint64_t>* measured = nullptr);

// Last resort for edges still longer than the fill's threshold (their splits were refused: a
// vertex lies close to every split point): flips each into the quad's other diagonal when that
// is shorter, both measured along the edge in the field. Run after the last reconnection
// sweep, which would undo it. Returns the flips.
int flip_long_edges(Tri& tri, Context& ctx, int max_sweeps);

// Metric length of the edge (a, b) from the vertex metrics (geometric law, paper eq. 6).
inline double vertex_edge_length(const Tri& tri, Index a, Index b) {
  return edge_length_geometric(tri.xy[b] - tri.xy[a], tri.met[a], tri.met[b]);
}

// vertex_edge_length(tri, a, b) > threshold, mostly without the logarithm: that length is the
// logarithmic mean of the two end lengths, which lies between their geometric and arithmetic
// means.
inline bool vertex_edge_longer(const Tri& tri, Index a, Index b, double threshold) {
  const Vec2 e = tri.xy[b] - tri.xy[a];
  const double la = tri.met[a].length(e), lb = tri.met[b].length(e);
  if (la + lb <= 2 * threshold) return false;
  if (la * lb > threshold * threshold) return true;
  return edge_length_geometric(e, tri.met[a], tri.met[b]) > threshold;
}

}  // namespace amesh::gen
