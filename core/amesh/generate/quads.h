// File: amesh/generate/quads.h  (internal)
//
// Quad-dominant merge: two triangles sharing an interior edge (usually the hypotenuse of a
// right-angle pair) become one quad when the quad is strictly convex and its metric corner
// angles (mean log-metric of its four vertices) are all within `max_deviation_deg` of 90
// degrees. Pairs are taken greedily, best first (deterministic order), each triangle in at
// most one quad. The default 45 degrees is a quad quality 1 - (2/pi) max|pi/2 - corner| of at
// least 0.5 (Gmsh's recombination takes down to 0.01): with 35 degrees the quads of chi covered
// 67-74% of the area, depending on small changes in how the isotropic zones were met; 78% with
// 45.
#pragma once

#include "amesh/generate/context.h"
#include "amesh/generate/triangulation.h"
#include "amesh/mesh/mesh.h"

namespace amesh::gen {

// Replaces pairs of triangles of `mesh` (built from `tri` by the driver, same triangle order as
// tri's live slots) by quads.
void merge_quads(const Tri& tri, Mesh& mesh, double max_deviation_deg = 45.0);

}  // namespace amesh::gen
