// File: amesh/geometry/predicates.h
//
// Robust geometric predicates. The sign is exact for every double input (CGAL's filtered
// exact kernel behind this interface: interval arithmetic first, exact arithmetic only when
// the filter cannot decide), so collinear and co-circular inputs give 0, never a wrong sign.
//
//   orient2d(a, b, c) > 0  <=>  a, b, c counter-clockwise
//   incircle(a, b, c, d) > 0  <=>  d strictly inside the circle through CCW a, b, c
#pragma once

#include "amesh/geometry/vec2.h"

namespace amesh::geometry {

// +1 counter-clockwise, -1 clockwise, 0 collinear (exact).
int orient2d(Vec2 a, Vec2 b, Vec2 c);

// For a, b, c counter-clockwise: +1 if d is inside their circumcircle, -1 outside, 0 on it (exact).
// For a clockwise triangle the sign is reversed (the usual determinant convention).
int incircle(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

// Twice the signed area of (a, b, c) in plain doubles (fast, not exact; for magnitudes).
inline double orient2d_fast(Vec2 a, Vec2 b, Vec2 c) { return cross(b - a, c - a); }

enum class SegmentIntersection {
  kNone,      // the closed segments do not meet
  kProper,    // they cross at one point interior to both
  kTouching,  // they meet at an end point of one of them (or an end lies on the other)
  kOverlap,   // collinear and sharing more than one point
};

// Exact classification of how the closed segments [p0, p1] and [q0, q1] meet.
SegmentIntersection segment_intersection(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1);

}  // namespace amesh::geometry
