// File: amesh/generate/smooth.h  (internal)
//
// Metric-aware smoothing (step 8 of DESIGN.md §2): each interior vertex moves towards the
// position that makes its edges unit in the metric, only when no element inverts and the worst
// metric quality of its ball does not decrease.
#pragma once

#include <limits>

#include "amesh/generate/context.h"
#include "amesh/generate/triangulation.h"

namespace amesh::gen {

// Only vertices whose ring (the vertex and its neighbours) has anisotropy below
// `below_anisotropy` move (infinity: every interior vertex).
Status smooth(Tri& tri, Context& ctx, int passes = 2,
              double below_anisotropy = std::numeric_limits<double>::infinity());

}  // namespace amesh::gen
