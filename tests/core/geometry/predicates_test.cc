#include "amesh/geometry/predicates.h"

#include <cmath>
#include <limits>
#include <random>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <gtest/gtest.h>

namespace amesh::geometry {
namespace {

int sign(double v) { return (v > 0) - (v < 0); }

// Kettner et al., "Classroom examples of robustness problems in geometric computations": p on a
// 256 x 256 grid of ulp-perturbations of (0.5, 0.5), q and r on the diagonal. The exact
// orientation of (p, q, r) is sign(12 (py - px)) = sign(j - i), since py - px = (j - i) 2^-53 is
// exact.
TEST(Predicates, Orient2dExactWhereDoublesFail) {
  const double u = std::ldexp(1.0, -53);
  const Vec2 q{12, 12}, r{24, 24};
  int fast_wrong = 0, fast_inconsistent = 0;
  for (int i = 0; i < 256; ++i) {
    for (int j = 0; j < 256; ++j) {
      const Vec2 p{0.5 + i * u, 0.5 + j * u};
      const int expected = sign(static_cast<double>(j - i));
      ASSERT_EQ(orient2d(p, q, r), expected) << i << " " << j;
      // The exact sign is invariant under rotation of the arguments.
      ASSERT_EQ(orient2d(q, r, p), expected);
      ASSERT_EQ(orient2d(r, p, q), expected);
      ASSERT_EQ(orient2d(q, p, r), -expected);
      const int f0 = sign(orient2d_fast(p, q, r));
      const int f1 = sign(orient2d_fast(q, r, p));
      const int f2 = sign(orient2d_fast(r, p, q));
      fast_wrong += (f0 != expected);
      fast_inconsistent += (f0 != f1 || f1 != f2);
    }
  }
  // Plain doubles get thousands of these signs wrong and disagree with themselves under
  // rotation of the arguments (the point of having exact predicates).
  EXPECT_GT(fast_wrong, 1000);
  EXPECT_GT(fast_inconsistent, 1000);
}

TEST(Predicates, Orient2dCollinearLargeAndTinyCoordinates) {
  // y = 3x + 7 with x around 2^40: every coordinate is an exact integer below 2^53.
  const double x0 = std::ldexp(1.0, 40);
  const Vec2 a{x0, 3 * x0 + 7}, b{x0 + 1001, 3 * (x0 + 1001) + 7}, c{x0 + 5, 3 * (x0 + 5) + 7};
  EXPECT_EQ(orient2d(a, b, c), 0);
  EXPECT_EQ(orient2d(c, a, b), 0);
  // One ulp (2^-11 at 3 * 2^40) above or below the line.
  const Vec2 up{c.x, std::nextafter(c.y, INFINITY)};
  const Vec2 down{c.x, std::nextafter(c.y, -INFINITY)};
  EXPECT_EQ(orient2d(a, b, up), 1);
  EXPECT_EQ(orient2d(a, b, down), -1);
  // Near overflow: the double products overflow to infinity, the exact sign is still 0 / +-1.
  const Vec2 h0{1e300, 1e300}, h1{2e300, 2e300}, h2{3e300, 3e300};
  EXPECT_TRUE(std::isnan(orient2d_fast(h0, h1, h2)));  // inf - inf
  EXPECT_EQ(orient2d(h0, h1, h2), 0);
  EXPECT_EQ(orient2d(h0, h1, {3e300, 3.5e300}), 1);
  EXPECT_EQ(orient2d(h0, h1, {3.5e300, 3e300}), -1);
  // Near underflow: the products are subnormal or zero in doubles.
  const Vec2 t0{1e-300, 1e-300}, t1{2e-300, 2e-300};
  EXPECT_EQ(orient2d_fast(t0, t1, {3e-300, 3.5e-300}), 0.0);
  EXPECT_EQ(orient2d(t0, t1, {3e-300, 3.5e-300}), 1);
  EXPECT_EQ(orient2d(t0, t1, {3e-300, 3e-300}), 0);
}

TEST(Predicates, Orient2dBasicAndNonFinite) {
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {0, 1}), 1);
  EXPECT_EQ(orient2d({0, 0}, {0, 1}, {1, 0}), -1);
  EXPECT_EQ(orient2d({0, 0}, {1, 1}, {2, 2}), 0);
  EXPECT_EQ(orient2d({0, 0}, {0, 0}, {2, 2}), 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(orient2d({nan, 0}, {1, 0}, {0, 1}), 0);
  EXPECT_EQ(orient2d({0, 0}, {INFINITY, 0}, {0, 1}), 0);
  EXPECT_EQ(incircle({0, 0}, {1, 0}, {0, 1}, {nan, nan}), 0);
}

// orient2d decides most calls with its floating-point filter before any other check; the
// answers must stay those of the exact predicate (CGAL's, on the same doubles) for finite
// input and 0 for non-finite input, also for coincident, collinear, tiny (underflowing),
// huge (overflowing) and mixed-magnitude coordinates.
TEST(Predicates, Orient2dFilterFirstAgreesWithExactOnAdversarialInput) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const double specials[] = {0.0,    -0.0,  1.0,   -1.0,     0.5,       1e-300,   -1e-300,
                             1e-160, 1e160, 1e300, -1e300,   1.7e308,   -1.7e308, 4.9e-324,
                             0.1,    0.3,   1e-20, INFINITY, -INFINITY, NAN};
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> pick(0, 19), lattice(0, 4);
  std::uniform_real_distribution<double> u(-1, 1);
  int checked = 0;
  for (int i = 0; i < 400000; ++i) {
    Vec2 p[3];
    for (Vec2& q : p) {
      switch (i % 4) {
        case 0:
          q = {specials[pick(rng)], specials[pick(rng)]};
          break;
        case 1:
          q = {double(lattice(rng)), double(lattice(rng))};
          break;  // many collinear
        case 2:
          q = {u(rng), u(rng)};
          break;
        default:
          q = {specials[pick(rng)] * u(rng), u(rng) * 1e-150};
          break;
      }
    }
    if (i % 7 == 0) p[2] = p[0] + (p[1] - p[0]) * 0.5;  // (nearly) collinear
    if (i % 11 == 0) p[1] = p[0];                       // coincident
    const bool finite = std::isfinite(p[0].x) && std::isfinite(p[0].y) && std::isfinite(p[1].x) &&
                        std::isfinite(p[1].y) && std::isfinite(p[2].x) && std::isfinite(p[2].y);
    const int want = finite ? static_cast<int>(CGAL::orientation(K::Point_2(p[0].x, p[0].y),
                                                                 K::Point_2(p[1].x, p[1].y),
                                                                 K::Point_2(p[2].x, p[2].y)))
                            : 0;
    ASSERT_EQ(orient2d(p[0], p[1], p[2]), want) << p[0].x << " " << p[0].y << ", " << p[1].x << " "
                                                << p[1].y << ", " << p[2].x << " " << p[2].y;
    ++checked;
  }
  EXPECT_EQ(checked, 400000);
}

TEST(Predicates, IncircleCocircularPythagoreanPoints) {
  // Integer points on the circle of radius 5 (and 25) around a far-away centre.
  for (const Vec2 c : {Vec2{0, 0}, Vec2{1000, 2000}, Vec2{1e9, -3e9}}) {
    const Vec2 a = c + Vec2{5, 0}, b = c + Vec2{3, 4}, d = c + Vec2{-4, 3}, e = c + Vec2{-3, -4},
               f = c + Vec2{4, -3};
    EXPECT_EQ(orient2d(a, b, d), 1);
    EXPECT_EQ(incircle(a, b, d, e), 0) << c.x;
    EXPECT_EQ(incircle(a, b, d, f), 0) << c.x;
    EXPECT_EQ(incircle(b, d, e, f), 0) << c.x;
    EXPECT_EQ(incircle(a, b, d, c), 1);                // the centre is inside
    EXPECT_EQ(incircle(a, d, b, c), -1);               // clockwise: sign reversed
    EXPECT_EQ(incircle(a, b, d, c + Vec2{5, 5}), -1);  // outside
    EXPECT_EQ(incircle(a, b, d, c + Vec2{4.999, 0}), 1);
    // One ulp outside the circle along x.
    EXPECT_EQ(incircle(a, b, d, Vec2{std::nextafter(c.x - 5, -INFINITY), c.y}), -1);
    EXPECT_EQ(incircle(a, b, d, Vec2{std::nextafter(c.x - 5, INFINITY), c.y}), 1);
  }
  const Vec2 c{0, 0};
  const Vec2 a = c + Vec2{25, 0}, b = c + Vec2{7, 24}, d = c + Vec2{-24, 7}, e = c + Vec2{-15, -20};
  EXPECT_EQ(incircle(a, b, d, e), 0);
}

TEST(Predicates, SegmentIntersectionCases) {
  using SI = SegmentIntersection;
  // Proper crossing.
  EXPECT_EQ(segment_intersection({0, 0}, {2, 2}, {0, 2}, {2, 0}), SI::kProper);
  // Touching: an end point on the other segment's interior, or shared end points.
  EXPECT_EQ(segment_intersection({0, 0}, {2, 0}, {1, 0}, {1, 5}), SI::kTouching);
  EXPECT_EQ(segment_intersection({0, 0}, {2, 0}, {2, 0}, {3, 1}), SI::kTouching);
  EXPECT_EQ(segment_intersection({0, 0}, {2, 0}, {2, 0}, {3, 0}), SI::kTouching);  // collinear
  EXPECT_EQ(segment_intersection({0, 0}, {2, 0}, {0, 0}, {-1, 0}), SI::kTouching);
  // Overlap: collinear sharing a piece (including containment and identity).
  EXPECT_EQ(segment_intersection({0, 0}, {2, 0}, {1, 0}, {3, 0}), SI::kOverlap);
  EXPECT_EQ(segment_intersection({0, 0}, {4, 4}, {3, 3}, {1, 1}), SI::kOverlap);
  EXPECT_EQ(segment_intersection({0, 0}, {2, 0}, {2, 0}, {0, 0}), SI::kOverlap);
  EXPECT_EQ(segment_intersection({0, 0}, {0, 2}, {0, 1}, {0, 3}), SI::kOverlap);  // vertical
  // None: disjoint, parallel, collinear disjoint, lines crossing outside the segments.
  EXPECT_EQ(segment_intersection({0, 0}, {1, 0}, {0, 1}, {1, 1}), SI::kNone);
  EXPECT_EQ(segment_intersection({0, 0}, {1, 0}, {2, 0}, {3, 0}), SI::kNone);
  EXPECT_EQ(segment_intersection({0, 0}, {1, 1}, {3, 3}, {2, 2}), SI::kNone);
  EXPECT_EQ(segment_intersection({0, 0}, {1, 1}, {3, 0}, {2, 1}), SI::kNone);
  EXPECT_EQ(segment_intersection({0, 0}, {2, 0}, {1, 1e-300}, {1, 5}), SI::kNone);
  // Degenerate segments are points.
  EXPECT_EQ(segment_intersection({1, 0}, {1, 0}, {0, 0}, {2, 0}), SI::kTouching);
  EXPECT_EQ(segment_intersection({1, 1}, {1, 1}, {0, 0}, {2, 0}), SI::kNone);
  EXPECT_EQ(segment_intersection({1, 1}, {1, 1}, {1, 1}, {1, 1}), SI::kTouching);
  // Exactness: the near-degenerate crossing of the orient2d test.
  const double u = std::ldexp(1.0, -53);
  EXPECT_EQ(segment_intersection({0.5, 0.5 + u}, {0.5, 30}, {12, 12}, {0.5, 0.5}), SI::kNone);
  // x = 0.5 + u meets y = x at y = 0.5 + u: above 0.5, so [-30, 0.5] misses it.
  EXPECT_EQ(segment_intersection({0.5 + u, 0.5}, {0.5 + u, -30}, {0, 0}, {24, 24}), SI::kNone);
  EXPECT_EQ(segment_intersection({0.5 + u, 0.5}, {0.5 + u, 30}, {0, 0}, {24, 24}), SI::kProper);
  EXPECT_EQ(segment_intersection({0.5 + u, 0.5 + u}, {0.5 + u, 30}, {0, 0}, {24, 24}),
            SI::kTouching);
}

TEST(Predicates, PointInTriangleExact) {
  using P = PointInTriangle;
  const Vec2 a{0, 0}, b{1, 0}, c{0, 1};
  EXPECT_EQ(point_in_triangle(a, b, c, {0.25, 0.25}), P::kInside);
  EXPECT_EQ(point_in_triangle(a, c, b, {0.25, 0.25}), P::kInside);  // clockwise input
  EXPECT_EQ(point_in_triangle(a, b, c, {0.5, 0.5}), P::kOnBoundary);
  EXPECT_EQ(point_in_triangle(a, b, c, {0, 0}), P::kOnBoundary);
  EXPECT_EQ(point_in_triangle(a, b, c, {0.5, 0}), P::kOnBoundary);
  EXPECT_EQ(point_in_triangle(a, b, c, {0.5, std::nextafter(0.5, 1.0)}), P::kOutside);
  EXPECT_EQ(point_in_triangle(a, b, c, {-1e-300, 0.5}), P::kOutside);
  // Degenerate triangle: only its segments count.
  EXPECT_EQ(point_in_triangle(a, {2, 0}, {1, 0}, {1.5, 0}), P::kOnBoundary);
  EXPECT_EQ(point_in_triangle(a, {2, 0}, {1, 0}, {1.5, 0.1}), P::kOutside);
}

TEST(Predicates, ClosestPointOnSegment) {
  double t = -1;
  EXPECT_EQ(closest_point_on_segment({0, 0}, {4, 0}, {1, 3}, &t), (Vec2{1, 0}));
  EXPECT_DOUBLE_EQ(t, 0.25);
  EXPECT_EQ(closest_point_on_segment({0, 0}, {4, 0}, {-2, 3}, &t), (Vec2{0, 0}));
  EXPECT_EQ(t, 0.0);
  EXPECT_EQ(closest_point_on_segment({0, 0}, {4, 0}, {7, -3}, &t), (Vec2{4, 0}));
  EXPECT_EQ(t, 1.0);
  EXPECT_EQ(closest_point_on_segment({2, 2}, {2, 2}, {7, -3}, &t), (Vec2{2, 2}));
  const Vec2 q = closest_point_on_segment({0, 0}, {2, 2}, {2, 0});
  EXPECT_NEAR(q.x, 1.0, 1e-15);
  EXPECT_NEAR(q.y, 1.0, 1e-15);
}

}  // namespace
}  // namespace amesh::geometry
