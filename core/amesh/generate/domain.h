// File: amesh/generate/domain.h
//
// Domain: the region to mesh, as closed boundary loops (one outer loop, any number of holes).
// Loop i is the polyline points[0] -> points[1] -> ... -> points[n-1] -> points[0]; edge k goes
// from points[k] to points[k+1 mod n] and carries edge_refs[k]. corner[k] marks a vertex that
// must be kept (curves between corners are resampled in the metric). Orientation is free on
// input; validate() reports loops that are open, degenerate or that cross each other.
//
//   amesh::Domain d = amesh::Domain::unit_square();
//   AMESH_RETURN_IF_ERROR(d.validate());
#pragma once

#include <cstdint>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/geometry/vec2.h"
#include "amesh/mesh/mesh.h"

namespace amesh {

struct BoundaryLoop {
  std::vector<Vec2> points;
  std::vector<std::int32_t> edge_refs;  // one per edge (== points.size()), or empty: ref 0
  std::vector<bool> corner;             // one per point, or empty: detected by angle
};

struct Domain {
  std::vector<BoundaryLoop> loops;

  // [0,1]^2 with edge refs 1 (bottom), 2 (right), 3 (top), 4 (left) and 4 corners.
  static Domain unit_square();
  // Axis-aligned rectangle with the same ref convention.
  static Domain rectangle(Vec2 lo, Vec2 hi);
  // The boundary edges of a mesh (its `edge` array, or the triangles' free edges when empty),
  // chained into loops; mesh corners become corners.
  static Expected<Domain> from_mesh_boundary(const Mesh& mesh);

  // OK, or INVALID_ARGUMENT naming the loop and edge: fewer than 3 points, a non-finite or
  // repeated point, a zero-length edge, self-intersection or crossing loops, holes outside the
  // outer loop, wrong-sized refs/corner arrays.
  Status validate() const;
  // Bounding box of all loop points.
  void bounds(Vec2& lo, Vec2& hi) const;
};

}  // namespace amesh
