// File: amesh/generate/repair.h  (internal)
//
// The repair: the last pass for the edges the quality report would call long, split where the
// field's 8-point measure says, with looser closeness limits than the fill's.
#pragma once

#include <array>
#include <vector>

#include "amesh/generate/advance_stats.h"
#include "amesh/generate/context.h"
#include "amesh/generate/triangulation.h"

namespace amesh::gen {

// repair_long_edges() splits the edges measured (8-point quadrature) above kRepairLong; an edge
// whose screen (the field at its thirds, the vertex metrics at its ends) is below kRepairScreen
// is not measured at 8 points (the fill marks, in the set of measured edges, those whose screen
// it took below kRepairScreen).
// At 0.75 kRepairLong, 7% of chi's edges at 850k vertices (screens 1.43-1.7, the fill splitting
// above 1.7) were measured at 8 points: 1.7 of the run's 25 field evaluations per vertex. At
// 0.85 the meshes of the paper's cases and of chi x4-x64 are the same bit for bit (x256: the
// same vertex count), and the stress sweeps flag the same cases.
inline constexpr double kRepairLong = 1.9;  // below the report's 2.0, with room for its rounding
inline constexpr double kRepairScreen = 0.85 * kRepairLong;

class KeySet;
// Last pass for the edges the report would call long (8-point quadrature of the field above
// ~1.9): splits each at its field midpoint (or a third from either end), with a looser closeness
// limit than the fill's, in up to max_rounds rounds. Measures the edges whose vertex metrics say
// longer than 1.2, and those above 0.8 not in `measured` (when given). Returns the vertices
// added. With `seeds` (edges as vertex pairs, the quality report's long ones), the first round
// looks only at their triangles and those triangles' neighbours, and every edge looked at is
// measured at 8 points (a fine zone can lie between the screens' points).
int repair_long_edges(Tri& tri, Context& ctx, AdvanceStats& stats, const KeySet* measured,
                      int max_rounds, const std::vector<std::array<Index, 2>>* seeds = nullptr);

}  // namespace amesh::gen
