// File: amesh/generate/reconstruct.h  (internal)
//
// A geometry for loops that have none (AdaptOptions::reconstruct): the loop's polyline is cut at
// its ridges (corner and required flags, edge-ref changes, vertices where it turns by more than
// the ridge angle) and each run between two ridges becomes an interpolating C2 cubic spline
// through its vertices (centripetal knots; a straight segment when the run is straight), a loop
// without ridges one closed spline. New boundary points then go on that curve instead of the
// chords, so a mesh adapted again and again keeps the curve to the spline's order (the chords'
// sag would cut a little more of a convex wall at every coarsening).
#pragma once

#include "amesh/generate/domain.h"

namespace amesh::gen {

// `domain` with curves on every loop that had none. When the reconstructed domain does not
// validate (a spline through a ragged polyline crossing another loop), `domain` unchanged.
Domain reconstruct_geometry(const Domain& domain, double ridge_angle_deg);

}  // namespace amesh::gen
