// Curves (amesh/geometry/curve.h) and the interpolating spline (cubic_spline.h): evaluation,
// derivatives, arc length, closest-point projection and reversal for each kind.
#include "amesh/geometry/curve.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace amesh::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

// Central difference of point(t), for the derivative checks.
Vec2 numeric_derivative(const Curve& c, double t, double h = 1e-6) {
  return (c.point(t + h) - c.point(t - h)) * (0.5 / h);
}

TEST(Curve, SegmentEvaluatesMeasuresProjects) {
  const Curve c = Curve::segment({1, 1}, {4, 5}, 3);
  EXPECT_TRUE(c.validate().ok());
  EXPECT_EQ(c.ref(), 3);
  EXPECT_EQ(c.start(), Vec2(1, 1));
  EXPECT_EQ(c.end(), Vec2(4, 5));
  EXPECT_NEAR(c.point(0.5).x, 2.5, 1e-15);
  EXPECT_NEAR(c.length(), 5.0, 1e-15);
  EXPECT_NEAR(c.length(0.2, 0.6), 2.0, 1e-14);
  EXPECT_EQ(c.curvature(0.3), 0.0);
  const Curve::Projection p = c.project({1 + 4, 1 - 3});  // perpendicular foot at (1, 1)
  EXPECT_NEAR(p.t, 0.0, 1e-15);
  EXPECT_NEAR(p.distance, 5.0, 1e-14);
  const Curve::Projection q = c.project(Vec2{2.5, 3} + Vec2{4, -3} * 0.1);
  EXPECT_NEAR(q.t, 0.5, 1e-14);
  EXPECT_NEAR(q.distance, 0.5, 1e-14);
  EXPECT_FALSE(Curve::segment({1, 1}, {1, 1}).validate().ok());
  const Curve r = c.reversed();
  EXPECT_EQ(r.start(), c.end());
  EXPECT_NEAR(norm(r.point(0.3) - c.point(0.7)), 0.0, 1e-15);
}

TEST(Curve, ArcPointsLieOnTheCircle) {
  const Curve c = Curve::arc({0.5, 0.5}, 0.3, 0.25 * kPi, 1.5 * kPi, 7);
  ASSERT_TRUE(c.validate().ok());
  for (int i = 0; i <= 1000; ++i) {
    const double t = i / 1000.0;
    EXPECT_NEAR(norm(c.point(t) - Vec2{0.5, 0.5}), 0.3, 1e-15);
    const Vec2 d = c.derivative(t), nd = numeric_derivative(c, std::clamp(t, 1e-5, 1 - 1e-5));
    if (t > 1e-5 && t < 1 - 1e-5) {
      EXPECT_NEAR(norm(d - nd), 0.0, 1e-7 * norm(d));
    }
  }
  EXPECT_NEAR(c.length(), 0.3 * 1.5 * kPi, 1e-15);
  EXPECT_NEAR(c.curvature(0.4), 1 / 0.3, 1e-12);
  // The projection of a point outside, inside, and beyond the arc's ends.
  const Curve::Projection p = c.project({0.5, 1.5});  // angle pi/2: t = 1/6
  EXPECT_NEAR(p.t, 1.0 / 6.0, 1e-14);
  EXPECT_NEAR(p.distance, 0.7, 1e-14);
  const Curve::Projection q = c.project({0.5 + 0.1, 0.5});  // angle 0: outside the sweep
  EXPECT_TRUE(q.t == 0.0 || q.t == 1.0);
  EXPECT_NEAR(norm(q.point - Vec2{0.5, 0.5}), 0.3, 1e-15);
  // Reversed: the same points backwards, a clockwise sweep.
  const Curve r = c.reversed();
  EXPECT_LT(r.sweep(), 0);
  EXPECT_NEAR(norm(r.point(0.25) - c.point(0.75)), 0.0, 1e-15);
  EXPECT_NEAR(r.project({0.5, 1.5}).t, 5.0 / 6.0, 1e-14);
}

TEST(Curve, ArcThroughThreePointsAndCircle) {
  auto c = Curve::arc_through({1, 0}, {0, 1}, {-1, 0}, 2);
  ASSERT_TRUE(c.has_value()) << c.status().to_string();
  EXPECT_NEAR(norm(c->centre()), 0.0, 1e-15);
  EXPECT_NEAR(c->radius(), 1.0, 1e-15);
  EXPECT_NEAR(c->sweep(), kPi, 1e-15);
  EXPECT_EQ(c->start(), Vec2(1, 0));
  EXPECT_EQ(c->end(), Vec2(-1, 0));
  EXPECT_NEAR(norm(c->point(0.5) - Vec2{0, 1}), 0.0, 1e-15);
  // Through the lower half: clockwise.
  auto d = Curve::arc_through({1, 0}, {0, -1}, {-1, 0});
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(d->sweep(), -kPi, 1e-15);
  EXPECT_NEAR(norm(d->point(0.5) - Vec2{0, -1}), 0.0, 1e-15);
  // A major arc (m past b): sweep 3 pi / 2.
  auto e = Curve::arc_through({1, 0}, {-1, 0}, {0, -1});
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(e->sweep(), 1.5 * kPi, 1e-14);
  EXPECT_FALSE(Curve::arc_through({0, 0}, {1, 1}, {2, 2}).has_value());  // collinear
  const Curve f = Curve::circle({0.5, 0.5}, 0.3, 5);
  EXPECT_TRUE(f.closed());
  EXPECT_EQ(f.start(), f.end());
  EXPECT_NEAR(f.length(), 0.6 * kPi, 1e-15);
  EXPECT_FALSE(Curve::arc({0, 0}, 0.0, 0, 1).validate().ok());
  EXPECT_FALSE(Curve::arc({0, 0}, 1.0, 0, 7).validate().ok());
}

TEST(CubicSpline, OpenSplineInterpolatesAndIsC2) {
  const std::vector<Vec2> pts = {{0, 0}, {1, 0.5}, {2, 0.2}, {3, 1.0}, {4, 0.0}};
  for (SplineParam param : {SplineParam::kChordLength, SplineParam::kCentripetal}) {
    auto s = CubicSpline::interpolate(pts, false, param);
    ASSERT_TRUE(s.has_value()) << s.status().to_string();
    ASSERT_EQ(s->num_pieces(), 4u);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      EXPECT_NEAR(norm(s->point(s->knot(i)) - pts[i]), 0.0, 1e-14) << i;
    }
    EXPECT_EQ(s->point(0), pts.front());
    EXPECT_EQ(s->point(s->total()), pts.back());
    // C2 at the interior knots: first and second derivatives match from both sides.
    for (std::size_t i = 1; i < 4; ++i) {
      const double u = s->knot(i), e = 1e-9;
      EXPECT_NEAR(norm(s->derivative(u - e) - s->derivative(u + e)), 0.0, 1e-6);
      EXPECT_NEAR(norm(s->second_derivative(u - e) - s->second_derivative(u + e)), 0.0, 1e-6);
    }
  }
}

TEST(CubicSpline, NotAKnotMatchesAReference) {
  // Points of y = x^3 - 2x, chord-length knots; the reference values are scipy's
  // CubicSpline(u, P, bc_type='not-a-knot') at u = 0.25 and 0.85 of the total.
  std::vector<Vec2> pts;
  for (double x : {-1.5, -1.0, -0.2, 0.4, 1.1, 1.6}) pts.push_back({x, x * x * x - 2 * x});
  auto c = Curve::spline(pts, false, SplineParam::kChordLength);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(norm(c->point(0.25) - Vec2{-0.90528584, 0.97597724}), 0.0, 1e-8);
  EXPECT_NEAR(norm(c->point(0.85) - Vec2{1.90319091, -0.36923881}), 0.0, 1e-8);
  // Points on a line, unevenly spaced: the spline stays on the line.
  auto line =
      Curve::spline({{0, 0}, {0.1, 0.2}, {1, 2}, {1.2, 2.4}}, false, SplineParam::kCentripetal);
  ASSERT_TRUE(line.has_value());
  for (int i = 0; i <= 50; ++i) {
    const Vec2 p = line->point(i / 50.0);
    EXPECT_NEAR(p.y, 2 * p.x, 1e-14);
  }
  // Three points: the parabola through them.
  auto par = CubicSpline::interpolate({{0, 0}, {1, 1}, {2, 0}}, false, SplineParam::kChordLength);
  ASSERT_TRUE(par.has_value());
  const Vec2 m0 = par->second_derivative(0.1), m1 = par->second_derivative(par->total() - 0.1);
  EXPECT_NEAR(norm(m0 - m1), 0.0, 1e-12);
}

TEST(CubicSpline, ClosedSplineThroughACircleIsPeriodicAndClose) {
  std::vector<Vec2> pts;
  const int n = 40;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    pts.push_back({0.3 * std::cos(a), 0.3 * std::sin(a)});
  }
  auto c = Curve::spline(pts, true, SplineParam::kCentripetal, 9);
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->closed());
  EXPECT_EQ(c->start(), c->end());
  // Periodic C2: derivatives at the two ends agree.
  EXPECT_NEAR(norm(c->derivative(0) - c->derivative(1)), 0.0, 1e-10);
  EXPECT_NEAR(norm(c->second_derivative(0) - c->second_derivative(1)), 0.0, 1e-8);
  double worst = 0;
  for (int i = 0; i <= 4000; ++i)
    worst = std::max(worst, std::abs(norm(c->point(i / 4000.0)) - 0.3));
  EXPECT_LT(worst, 1e-6);  // h^4 kappa^3 / 384-like: far below the chord's sag (1.8e-3)
  EXPECT_NEAR(c->length(), 0.6 * kPi, 5e-6);
  EXPECT_NEAR(c->curvature(0.37), 1 / 0.3, 1e-3);
  // Projection: a point outside the circle projects radially.
  const Curve::Projection p = c->project({0.0, 1.0});
  EXPECT_NEAR(p.point.x, 0.0, 1e-6);
  EXPECT_NEAR(p.point.y, 0.3, 1e-6);
  EXPECT_NEAR(p.distance, 0.7, 1e-6);
  // Its foot is a stationary point of the distance: (x - p) . x' = 0.
  EXPECT_NEAR(dot(p.point - Vec2{0, 1}, normalized(c->derivative(p.t))), 0.0, 1e-12);
  // Reversed: same points backwards.
  const Curve r = c->reversed();
  EXPECT_NEAR(norm(r.point(0.2) - c->point(0.8)), 0.0, 1e-15);
  EXPECT_NEAR(norm(r.derivative(0.2) + c->derivative(0.8)), 0.0, 1e-12);
  EXPECT_NEAR(r.length(0.1, 0.3), c->length(0.7, 0.9), 1e-14);
  EXPECT_NEAR(r.project({0.0, 1.0}).t, 1.0 - p.t, 1e-9);
}

TEST(CubicSpline, RefusesDegenerateInput) {
  EXPECT_FALSE(CubicSpline::interpolate({{0, 0}}, false, SplineParam::kCentripetal).has_value());
  EXPECT_FALSE(
      CubicSpline::interpolate({{0, 0}, {1, 0}}, true, SplineParam::kCentripetal).has_value());
  EXPECT_FALSE(
      CubicSpline::interpolate({{0, 0}, {1, 0}, {1, 0}, {2, 0}}, false, SplineParam::kChordLength)
          .has_value());
  EXPECT_FALSE(
      CubicSpline::interpolate({{0, 0}, {NAN, 0}, {2, 0}}, false, SplineParam::kChordLength)
          .has_value());
}

TEST(Curve, SplineLengthMatchesAFinePolyline) {
  auto c = Curve::spline({{0, 0}, {1, 2}, {3, 1}, {4, 3}}, false, SplineParam::kCentripetal);
  ASSERT_TRUE(c.has_value());
  double poly = 0;
  const int m = 200000;
  for (int i = 0; i < m; ++i) poly += norm(c->point((i + 1.0) / m) - c->point(1.0 * i / m));
  EXPECT_NEAR(c->length(), poly, 1e-8);
  EXPECT_NEAR(c->length(0, 0.4) + c->length(0.4, 1), c->length(), 1e-12);
  // Derivative against a central difference in the middle of a piece.
  const Vec2 d = c->derivative(0.37), nd = numeric_derivative(*c, 0.37);
  EXPECT_NEAR(norm(d - nd), 0.0, 1e-6 * norm(d));
  const std::vector<double> br = c->breaks();
  ASSERT_EQ(br.size(), 4u);
  EXPECT_EQ(br.front(), 0.0);
  EXPECT_EQ(br.back(), 1.0);
}

}  // namespace
}  // namespace amesh::geometry
