// File: amesh/generate/quads.h  (internal)
//
// Quad-dominant merge: two triangles sharing an interior edge (usually the hypotenuse of a
// right-angle pair) become one quad when the quad is strictly convex and its metric corner
// angles (mean log-metric of its four vertices) are all within `max_deviation_deg` of 90
// degrees. Pairs are taken greedily, best first (deterministic order), each triangle in at
// most one quad.
#pragma once

#include "amesh/generate/context.h"
#include "amesh/generate/triangulation.h"
#include "amesh/mesh/mesh.h"

namespace amesh::gen {

// Replaces pairs of triangles of `mesh` (built from `tri` by the driver, same triangle order as
// tri's live slots) by quads.
void merge_quads(const Tri& tri, Mesh& mesh, double max_deviation_deg = 35.0);

}  // namespace amesh::gen
