// File: amesh/generate/scaffold.h  (internal)
//
// The scaffold: interior points spaced several unit lengths apart (the vertices of a mesh of
// the metric scaled down), inserted before the front starts, so that the triangles ahead of a
// front row reach a scaffold point a few lengths away instead of the far side of the domain.
// Each insertion's reconnection then stays local: without it, a new point of a row takes over
// the fan of edges its neighbour had to the far side, whose size grows with the distance to it
// (~N^(1/4) flips per vertex). The front clears a scaffold vertex as its points come within
// kScaffoldClear of it; remove_scaffold() clears the rest. Points closer than kScaffoldClear to
// a vertex or a boundary edge are not inserted.
#pragma once

#include "amesh/generate/advance_stats.h"
#include "amesh/generate/context.h"
#include "amesh/generate/triangulation.h"
#include "amesh/mesh/mesh.h"

namespace amesh::gen {

inline constexpr double kScaffoldClear = 3.0;
// `coarse`: a mesh of the domain, with its adjacency built (build_adjacency), whose interior
// vertices are the scaffold's points.
Status insert_scaffold(Tri& tri, Context& ctx, AdvanceStats& stats, const Mesh& coarse);
// Removes every scaffold vertex still in `tri` (they keep their slots, flagged kVBox, until
// tri.compact()). Returns how many could not be removed (they stay as ordinary vertices).
Index remove_scaffold(Tri& tri, Context& ctx, AdvanceStats& stats);

}  // namespace amesh::gen
