// File: amesh/generate/domain.h
//
// Domain: the region to mesh, as closed boundary loops (one outer loop, any number of holes).
// Loop i is the polyline points[0] -> points[1] -> ... -> points[n-1] -> points[0]; edge k goes
// from points[k] to points[k+1 mod n] and carries edge_refs[k]. corner[k] marks a vertex that
// must be kept (curves between corners are resampled in the metric); required[k] one kept
// besides them (corners are still found by angle when `corner` is empty). Orientation is free on
// input; validate() reports loops that are open, degenerate or that cross each other.
//
// Geometry (optional, per loop): `curves`, the loop's true shape as a chain of curves
// (geometry/curve.h: segments, arcs, splines, each with its edge ref), curve k ending where
// curve k+1 starts and the last where the first starts (or one closed curve). When a loop has
// curves its boundary is discretised along them (every new point on the curve, every curve end
// kept) and points / edge_refs / corner are only a polyline through the curves, for
// validation, nesting, orientation and estimates (from_curves() samples one).
//
//   amesh::Domain d = amesh::Domain::unit_square();
//   AMESH_RETURN_IF_ERROR(d.validate());
#pragma once

#include <cstdint>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/geometry/curve.h"
#include "amesh/geometry/vec2.h"
#include "amesh/mesh/mesh.h"

namespace amesh {

struct BoundaryLoop {
  std::vector<Vec2> points;
  std::vector<std::int32_t> edge_refs;  // one per edge (== points.size()), or empty: ref 0
  std::vector<bool> corner;             // one per point, or empty: detected by angle
  std::vector<bool> required;           // one per point, or empty: kept besides the corners
  std::vector<geometry::Curve> curves;  // the loop's true shape, or empty: the polyline is
};

struct Domain {
  std::vector<BoundaryLoop> loops;

  // [0,1]^2 with edge refs 1 (bottom), 2 (right), 3 (top), 4 (left) and 4 corners.
  static Domain unit_square();
  // Axis-aligned rectangle with the same ref convention.
  static Domain rectangle(Vec2 lo, Vec2 hi);
  // The boundary edges of a mesh (its `edge` array, or the triangles' free edges when empty),
  // chained into loops; mesh corners become corners, its required vertices and both ends of
  // its ridge edges required points (kept, and breaks of the reconstruction).
  static Expected<Domain> from_mesh_boundary(const Mesh& mesh);
  // Loops given as chains of curves; each loop's polyline samples its curves (every curve end,
  // and points along arcs and splines). INVALID_ARGUMENT naming the loop and curve (a curve
  // that validate() refuses, a chain that is not closed); the result still needs validate().
  static Expected<Domain> from_curves(std::vector<std::vector<geometry::Curve>> loops);
  // True when some loop has curves.
  bool has_curves() const;

  // OK, or INVALID_ARGUMENT naming the loop and edge: fewer than 3 points, a non-finite or
  // repeated point, a zero-length edge, self-intersection or crossing loops, holes outside the
  // outer loop, wrong-sized refs/corner arrays; for a loop with curves, a curve that is not
  // valid, a chain that is not closed (curve ends farther apart than 1e-9 of the domain's size)
  // or a closed curve among others.
  Status validate() const;
  // Bounding box of all loop points.
  void bounds(Vec2& lo, Vec2& hi) const;
};

}  // namespace amesh
