// File: amesh/generate/initial.h  (internal)
//
// Step 2 of DESIGN.md §2: the Delaunay triangulation (exact predicates) of the boundary
// points only, inside an auxiliary box; recovery of every boundary edge by flips; removal of
// the triangles outside the domain (parity of the constrained edges crossed from the box) and
// of the box. Boundary edges become constrained edges carrying their refs.
#pragma once

#include "amesh/generate/boundary.h"
#include "amesh/generate/triangulation.h"

namespace amesh::gen {

Expected<Tri> initial_triangulation(const BoundaryPoints& bp, Context& ctx);

// Lawson flips restoring the (Euclidean) Delaunay property on the edges in `stack`
// (pairs triangle, local edge); used while inserting the boundary points.
void lawson_euclidean(Tri& tri, std::vector<std::pair<Index, int>>& stack);

}  // namespace amesh::gen
