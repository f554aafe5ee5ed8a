// File: amesh/geometry/predicates.cc
//
// The exact predicates of predicates.h. CGAL's filtered kernel (Epick) is used here and only
// here: a static double filter, then interval arithmetic, then exact arithmetic (GMP) when
// the filters cannot decide. Non-finite input never reaches CGAL (its exact fallback cannot
// represent NaN or infinity); such calls answer 0.
#include "amesh/geometry/predicates.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace amesh::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;

inline Point pt(Vec2 a) { return Point(a.x, a.y); }

inline bool finite(Vec2 a) { return std::isfinite(a.x) && std::isfinite(a.y); }

// Lexicographic (x, then y) order of points; exact (only comparisons of doubles).
inline bool lex_less(Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

}  // namespace

int detail::orient2d_slow(Vec2 a, Vec2 b, Vec2 c) {
  // (Reached when the inline filter of orient2d() could not decide.)
  if (!finite(a) || !finite(b) || !finite(c)) return 0;
  // Coincident points (consecutive polyline edges, a walk ending on a vertex) are exactly
  // collinear; the filters cannot certify a zero, so this skips the exact fallback.
  if (a == b || b == c || c == a) return 0;
  // Shewchuk's stage-A filter (Robust Adaptive Floating-Point Geometric Predicates, 1997):
  // when |det| exceeds this bound on its rounding error, its sign is the exact one. Most calls
  // (walks far from degeneracy) end here, at a few multiplications; the rest go to CGAL's exact
  // predicate. Tiny magnitudes, where underflow would void the bound, also go to CGAL.
  const double detleft = (a.x - c.x) * (b.y - c.y);
  const double detright = (a.y - c.y) * (b.x - c.x);
  const double det = detleft - detright;
  const double detsum = std::abs(detleft) + std::abs(detright);
  // Products of opposite signs decide, also when one overflowed to infinity (its sign is still
  // right); not when a product is NaN (an overflowed difference times an exact 0).
  if ((detleft > 0) != (detright > 0) && detleft != 0 && detright != 0 && !std::isnan(det))
    return det > 0 ? 1 : -1;
  constexpr double kEps = 0x1p-53;
  constexpr double kErrBoundA = (3.0 + 16.0 * kEps) * kEps;
  if (detsum > 1e-280 && std::abs(det) > kErrBoundA * detsum) return det > 0 ? 1 : -1;
  return static_cast<int>(CGAL::orientation(pt(a), pt(b), pt(c)));
}

int incircle(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (!finite(a) || !finite(b) || !finite(c) || !finite(d)) return 0;
  // CGAL answers ON_POSITIVE_SIDE (+1) for d inside the circle of a counter-clockwise a, b, c
  // and flips with the orientation of (a, b, c): the same convention as the determinant.
  // (CGAL evaluates the sign of the same determinant, so collinear a, b, c are no exception.)
  return static_cast<int>(CGAL::side_of_oriented_circle(pt(a), pt(b), pt(c), pt(d)));
}

int lex_compare(Vec2 a, Vec2 b) {
  if (lex_less(a, b)) return -1;
  if (lex_less(b, a)) return 1;
  return 0;
}

SegmentIntersection segment_intersection(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1) {
  const int o1 = orient2d(p0, p1, q0);
  const int o2 = orient2d(p0, p1, q1);
  const int o3 = orient2d(q0, q1, p0);
  const int o4 = orient2d(q0, q1, p1);
  if (o1 == 0 && o2 == 0 && o3 == 0 && o4 == 0) {
    // All four points on one line (or a segment is a point): compare the lexicographic
    // intervals, which is exact for collinear points.
    if (!finite(p0) || !finite(p1) || !finite(q0) || !finite(q1)) return SegmentIntersection::kNone;
    if (lex_less(p1, p0)) std::swap(p0, p1);
    if (lex_less(q1, q0)) std::swap(q0, q1);
    const Vec2 lo = lex_less(p0, q0) ? q0 : p0;  // the larger start
    const Vec2 hi = lex_less(p1, q1) ? p1 : q1;  // the smaller end
    if (lex_less(hi, lo)) return SegmentIntersection::kNone;
    if (lo == hi) return SegmentIntersection::kTouching;
    return SegmentIntersection::kOverlap;
  }
  if (o1 * o2 > 0 || o3 * o4 > 0) return SegmentIntersection::kNone;
  if (o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) return SegmentIntersection::kProper;
  return SegmentIntersection::kTouching;
}

PointInTriangle point_in_triangle(Vec2 a, Vec2 b, Vec2 c, Vec2 p) {
  const int o = orient2d(a, b, c);
  if (o == 0) {
    // Degenerate triangle: p is "on" it when it lies on one of its (collinear) edges.
    if (segment_intersection(a, b, p, p) != SegmentIntersection::kNone ||
        segment_intersection(b, c, p, p) != SegmentIntersection::kNone ||
        segment_intersection(c, a, p, p) != SegmentIntersection::kNone) {
      return PointInTriangle::kOnBoundary;
    }
    return PointInTriangle::kOutside;
  }
  const int s0 = orient2d(b, c, p) * o;
  const int s1 = orient2d(c, a, p) * o;
  const int s2 = orient2d(a, b, p) * o;
  if (s0 < 0 || s1 < 0 || s2 < 0) return PointInTriangle::kOutside;
  if (s0 == 0 || s1 == 0 || s2 == 0) return PointInTriangle::kOnBoundary;
  return PointInTriangle::kInside;
}

Vec2 closest_point_on_segment(Vec2 a, Vec2 b, Vec2 p, double* t_out) {
  const Vec2 ab = b - a;
  const double l2 = norm2(ab);
  double t = 0.0;
  if (l2 > 0.0) t = std::clamp(dot(p - a, ab) / l2, 0.0, 1.0);
  if (t_out != nullptr) *t_out = t;
  if (t <= 0.0) return a;
  if (t >= 1.0) return b;
  return a + ab * t;
}

}  // namespace amesh::geometry
