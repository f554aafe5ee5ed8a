// File: amesh/generate/flips.h  (internal)
//
// The last flips: long edges into the shorter diagonal of their quad, in the field
// (flip_long_edges), and triangles flat to a floating-point reader across their longest edge
// (flip_flat_triangles).
#pragma once

#include "amesh/generate/context.h"
#include "amesh/generate/triangulation.h"

namespace amesh::gen {

// Last resort for edges still longer than the fill's threshold (their splits were refused: a
// vertex lies close to every split point): flips each into the quad's other diagonal when that
// is shorter, both measured along the edge in the field. Run after the last reconnection
// sweep, which would undo it. Returns the flips.
// With `memo`, each directed edge's 8-point length is measured once across calls (the
// vertices must not move in between): the same flips, fewer metric evaluations.
class EdgeLengthMemo;
int flip_long_edges(Tri& tri, Context& ctx, int max_sweeps, EdgeLengthMemo* memo = nullptr);

// Triangles flat to rounding (as a reader computes the area from the coordinates, in the stored
// vertex order: zero, negative, or below 1e-10 of the longest edge squared, though positive to
// the exact predicates) are flipped across their longest edge when that makes both triangles
// less flat. Run last. Returns the flips.
int flip_flat_triangles(Tri& tri, int max_sweeps);

}  // namespace amesh::gen
