// File: amesh/geometry/predicates.h
//
// Robust geometric predicates. The sign is exact for every double input (CGAL's filtered
// exact kernel behind this interface: interval arithmetic first, exact arithmetic only when
// the filter cannot decide), so collinear and co-circular inputs give 0, never a wrong sign.
// A non-finite coordinate (NaN, infinity) makes orient2d and incircle answer 0.
//
//   orient2d(a, b, c) > 0  <=>  a, b, c counter-clockwise
//   incircle(a, b, c, d) > 0  <=>  d strictly inside the circle through CCW a, b, c
#pragma once

#include <cmath>
#include <limits>

#include "amesh/geometry/vec2.h"

namespace amesh::geometry {

namespace detail {
// orient2d() past its inline filter: the exact path.
int orient2d_slow(Vec2 a, Vec2 b, Vec2 c);
}  // namespace detail

// +1 counter-clockwise, -1 clockwise, 0 collinear (exact). Shewchuk's stage-A filter inline
// (when its figures are finite the inputs are, and it never certifies coincident points: their
// products cancel exactly); what it cannot decide goes to the exact path out of line.
inline int orient2d(Vec2 a, Vec2 b, Vec2 c) {
  const double detleft = (a.x - c.x) * (b.y - c.y);
  const double detright = (a.y - c.y) * (b.x - c.x);
  const double det = detleft - detright;
  const double detsum = std::abs(detleft) + std::abs(detright);
  if (detsum > 1e-280 && detsum <= std::numeric_limits<double>::max()) {
    if ((detleft > 0) != (detright > 0) && detleft != 0 && detright != 0) return det > 0 ? 1 : -1;
    constexpr double kEps = 0x1p-53;
    constexpr double kErrBoundA = (3.0 + 16.0 * kEps) * kEps;
    if (std::abs(det) > kErrBoundA * detsum) return det > 0 ? 1 : -1;
  }
  return detail::orient2d_slow(a, b, c);
}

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
// Degenerate segments (p0 == p1) are points: kTouching when that point lies on the other.
SegmentIntersection segment_intersection(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1);

// -1, 0, +1 as a < b, a == b, a > b in lexicographic (x, then y) order (exact).
int lex_compare(Vec2 a, Vec2 b);

enum class PointInTriangle { kOutside, kOnBoundary, kInside };
// Exact position of p relative to the closed triangle (a, b, c) of either orientation. A
// degenerate (collinear) triangle has no inside: p is kOnBoundary when it lies on its edges.
PointInTriangle point_in_triangle(Vec2 a, Vec2 b, Vec2 c, Vec2 p);

// The point of [a, b] nearest to p (plain doubles). *t (when given) receives its parameter in
// [0, 1] along a -> b; a point-like segment (a == b) answers a with t = 0.
Vec2 closest_point_on_segment(Vec2 a, Vec2 b, Vec2 p, double* t = nullptr);

}  // namespace amesh::geometry
