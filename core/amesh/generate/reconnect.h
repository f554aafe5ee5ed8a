// File: amesh/generate/reconnect.h  (internal)
//
// Local reconnection (step 7 of DESIGN.md §2): an interior edge is flipped when the flip
// improves the combined criterion in the metric of the quad (the mean of its four
// vertex metrics): first the Delaunay test in that metric, and for (nearly) co-circular quads
// the min-max metric angle. Never flips a constrained edge or into an inverted triangle. Every
// loop has a budget, so reconnection always terminates.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "amesh/generate/triangulation.h"

namespace amesh::gen {

// True when flipping edge j of t improves the criterion (and the flip is valid).
bool should_flip(const Tri& tri, Index t, int j);

// Lawson propagation from the edges in `stack` (triangle, local edge): flips while the
// criterion improves, pushing the two outer edges of each flipped quad. Returns flips done.
int reconnect_from(Tri& tri, std::vector<std::pair<Index, int>>& stack, int budget);

// Sweeps every interior edge of the live triangles until no flip improves (or max_sweeps).
// `cancelled` (optional) is polled every few thousand triangles; when it answers true the
// sweep stops there (the triangulation stays valid).
int reconnect_all(Tri& tri, int max_sweeps, const std::function<bool()>& cancelled = {});

// Largest metric angle (radians) of triangle (a, b, c) under metric m.
double max_metric_angle(const Metric2& m, Vec2 a, Vec2 b, Vec2 c);

}  // namespace amesh::gen
