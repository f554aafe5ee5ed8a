// File: amesh/generate/fill.h  (internal)
//
// The fill (DESIGN.md §2): splits the edges still too long after the front (where fronts met)
// at their metric midpoints, and seeds the triangles whose centroid shows a fine zone or a hole
// in the point set, so that no edge is left far above unit.
#pragma once

#include <cstdint>
#include <vector>

#include "amesh/generate/advance_stats.h"
#include "amesh/generate/context.h"
#include "amesh/generate/triangulation.h"

namespace amesh::gen {

// The fill splits edges longer than this in the metric (by their vertex metrics, or measured
// along the edge where those may hide a fine zone); flip_long_edges() uses it too. Halves of a
// split edge are >= 0.85. 1.8 left triangles with every edge near 1.7 where fronts met, and
// their P1 error at 1.7^2 ~ 2.9 times that of a unit edge (chi: L-inf 0.0054 at 1.8, 0.0047 at
// 1.7, 0.0042 at 1.6 with 4.7% more vertices and more obtuse angles).
inline constexpr double kFillSplit = 1.7;

class KeySet;
// Splits edges longer than kFillSplit in the metric at their metric midpoint (vertex metrics,
// and on the first pass, when measure_hidden, a 4-point quadrature of the field for edges near
// unit so that a fine zone between vertices is found); appends the new vertices to *inserted
// when given.
// `measured` (optional) remembers the edges already measured by quadrature across calls, so an
// edge that survives from one call to the next is not measured again.
// With `since` > 0, only the triangles around the vertices numbered `since` and above (those
// inserted after an earlier call scanned the mesh) and their neighbours are examined.
// `checked` (optional) remembers, per triangle slot, the triangle whose centroid metric was
// checked, so that a triangle that survives from one call to the next is not checked again.
Status fill_long_edges(Tri& tri, Context& ctx, AdvanceStats& stats,
                       std::vector<Index>* inserted = nullptr, bool measure_hidden = true,
                       KeySet* measured = nullptr, Index since = 0,
                       std::vector<std::uint64_t>* checked = nullptr);

}  // namespace amesh::gen
