#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "amesh/geometry/predicates.h"
#include "amesh/mesh/mesh.h"
#include "fixtures/fixtures.h"

namespace amesh {
namespace {

using geometry::point_in_triangle;
using geometry::PointInTriangle;

Vec2 from_bary(const Mesh& m, const Location& loc) {
  const auto& t = m.tri[loc.triangle];
  return m.xy[t[0]] * loc.bary[0] + m.xy[t[1]] * loc.bary[1] + m.xy[t[2]] * loc.bary[2];
}

void expect_consistent(const Mesh& m, Vec2 p, const Location& loc) {
  ASSERT_TRUE(loc.inside()) << p.x << " " << p.y;
  const auto& t = m.tri[loc.triangle];
  EXPECT_NE(point_in_triangle(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]], p), PointInTriangle::kOutside);
  EXPECT_NEAR(loc.bary[0] + loc.bary[1] + loc.bary[2], 1.0, 4.5e-16);  // 2 ulps
  for (double b : loc.bary) EXPECT_GE(b, 0.0);
  const Vec2 q = from_bary(m, loc);
  EXPECT_NEAR(q.x, p.x, 1e-14);
  EXPECT_NEAR(q.y, p.y, 1e-14);
}

TEST(Locate, InsidePointHasTheEvaluatorsBarycentrics) {
  // n = 4: p in cell (1, 2) with s = 0.125 < t = 0.375: the upper-left triangle
  // 2 * (2 * 4 + 1) + 1 = 19 = (v00, v11, v01) with weights (1 - t, s, t - s) as in
  // eval/cases.py BackgroundMetric.
  const Mesh m = fixtures::unit_square_grid(4);
  const Vec2 p{0.28125, 0.59375};
  for (Index hint : {kNone, Index{0}, Index{19}, Index{31}}) {
    const Location loc = locate(m, p, hint);
    ASSERT_EQ(loc.triangle, 19);
    EXPECT_EQ(m.tri[19], (std::array<Index, 3>{11, 17, 16}));
    EXPECT_NEAR(loc.bary[0], 0.625, 1e-15);
    EXPECT_NEAR(loc.bary[1], 0.125, 1e-15);
    EXPECT_NEAR(loc.bary[2], 0.25, 1e-15);
    EXPECT_EQ(loc.nearest_triangle, 19);
  }
}

TEST(Locate, PointsOnEdgesAndVertices) {
  const Mesh m = fixtures::unit_square_grid(4);
  // On a vertical grid line inside cell rows: one barycentric exactly 0.
  Location loc = locate(m, {0.5, 0.375}, 0);
  ASSERT_TRUE(loc.inside());
  EXPECT_TRUE(loc.bary[0] == 0.0 || loc.bary[1] == 0.0 || loc.bary[2] == 0.0);
  expect_consistent(m, {0.5, 0.375}, loc);
  // On a cell diagonal.
  loc = locate(m, {0.6, 0.6}, 5);
  expect_consistent(m, {0.6, 0.6}, loc);
  EXPECT_TRUE(loc.bary[0] == 0.0 || loc.bary[1] == 0.0 || loc.bary[2] == 0.0);
  // On a vertex: that vertex's weight is exactly 1.
  for (Index hint : {kNone, Index{7}, Index{30}}) {
    loc = locate(m, {0.5, 0.5}, hint);
    ASSERT_TRUE(loc.inside());
    const auto& t = m.tri[loc.triangle];
    for (int k = 0; k < 3; ++k) EXPECT_EQ(loc.bary[k], t[k] == 12 ? 1.0 : 0.0);
  }
  // Boundary points and corners are inside.
  for (const Vec2 p : {Vec2{0, 0}, Vec2{1, 1}, Vec2{1, 0.3}, Vec2{0.7, 0}}) {
    expect_consistent(m, p, locate(m, p, 3));
  }
}

TEST(Locate, OutsidePointsGiveTheNearestBoundaryPoint) {
  const Mesh m = fixtures::unit_square_grid(4);
  Location loc = locate(m, {1.5, 0.375}, 0);
  EXPECT_FALSE(loc.inside());
  EXPECT_EQ(loc.nearest_point, (Vec2{1.0, 0.375}));
  // The edge x = 1, y in [0.25, 0.5] belongs to the lower-right triangle of cell (3, 1).
  EXPECT_EQ(loc.nearest_triangle, 2 * (1 * 4 + 3));
  loc = locate(m, {-1, -2}, 20);
  EXPECT_FALSE(loc.inside());
  EXPECT_EQ(loc.nearest_point, (Vec2{0, 0}));
  EXPECT_EQ(loc.nearest_triangle, 0);
  loc = locate(m, {0.3, std::nextafter(1.0, 2.0)}, kNone);
  EXPECT_FALSE(loc.inside());
  EXPECT_NEAR(loc.nearest_point.x, 0.3, 1e-15);
  EXPECT_EQ(loc.nearest_point.y, 1.0);
}

TEST(Locate, NonConvexMeshesFallBackExactly) {
  // L-shape: from the right arm to the top arm the walk leaves through the notch.
  const Mesh l = fixtures::l_shape(4);
  const Location right = locate(l, {1.9, 0.5});
  ASSERT_TRUE(right.inside());
  expect_consistent(l, {0.5, 1.9}, locate(l, {0.5, 1.9}, right.triangle));
  // In the notch: outside; nearest point on the inner horizontal edge.
  Location loc = locate(l, {1.6, 1.2}, right.triangle);
  EXPECT_FALSE(loc.inside());
  EXPECT_NEAR(loc.nearest_point.x, 1.6, 1e-15);
  EXPECT_NEAR(loc.nearest_point.y, 1.0, 1e-15);
  // Square with a hole: a point in the hole is outside.
  const Mesh h = fixtures::square_with_hole(3);
  loc = locate(h, {1.5, 1.4}, 0);
  EXPECT_FALSE(loc.inside());
  EXPECT_NEAR(loc.nearest_point.x, 1.5, 1e-15);
  EXPECT_NEAR(loc.nearest_point.y, 1.0, 1e-15);
  ASSERT_NE(loc.nearest_triangle, kNone);
  // Across the hole from the other side.
  expect_consistent(h, {1.5, 2.5}, locate(h, {1.5, 2.5}, locate(h, {1.5, 0.5}).triangle));
}

TEST(Locate, PathologicalHintsAndInputs) {
  const Mesh m = fixtures::unit_square_grid(8);
  const Vec2 p{0.93, 0.07};
  const Location ref = locate(m, p, kNone);
  ASSERT_TRUE(ref.inside());
  for (Index hint : {Index{-1}, Index{-7}, Index{128}, Index{1 << 30}}) {
    EXPECT_EQ(locate(m, p, hint).triangle, ref.triangle);
  }
  EXPECT_FALSE(locate(m, {NAN, 0.5}).inside());
  EXPECT_FALSE(locate(m, {0.5, INFINITY}).inside());
  EXPECT_FALSE(locate(Mesh{}, {0.5, 0.5}).inside());
  // No adjacency: the scan still answers.
  const Mesh bare = fixtures::unit_square_grid(8, false);
  EXPECT_EQ(locate(bare, p, 3).triangle, ref.triangle);
  const Location out = locate(bare, {2, 2});
  EXPECT_FALSE(out.inside());
  EXPECT_EQ(out.nearest_point, (Vec2{1, 1}));
}

TEST(Locate, RandomPointsOnAJitteredGridAgreeWithBruteForce) {
  const Mesh m = fixtures::jittered_grid(30, 0.2, 3);
  ASSERT_TRUE(check_valid(m).ok());
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<Index> pick(0, m.num_triangles() - 1);
  Index hint = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec2 p{u(rng), u(rng)};
    const Location loc = locate(m, p, i % 3 == 0 ? pick(rng) : hint);
    expect_consistent(m, p, loc);
    hint = loc.triangle;
  }
}

TEST(Locate, WalkIsFastOnTheEightyThousandTriangleBackgroundGrid) {
  const Mesh m = fixtures::unit_square_grid(200);  // 80000 triangles
  ASSERT_EQ(m.num_triangles(), 80000);
  // A query pattern like a metric field's: nearby points, hint = the previous answer.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(-0.004, 0.004);
  Vec2 p{0.5, 0.5};
  Index hint = kNone;
  const int n = 200000;
  double sum = 0;
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    p = {std::clamp(p.x + step(rng), 0.0, 1.0), std::clamp(p.y + step(rng), 0.0, 1.0)};
    const Location loc = locate(m, p, hint);
    hint = loc.triangle;
    sum += loc.bary[0];
  }
  const double near_ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / n;
  // Far hints: walks of ~200 triangles.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int nf = 5000;
  t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < nf; ++i) sum += locate(m, {u(rng), u(rng)}, 0).bary[1];
  const double far_ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / nf;
  // Outside points take the exact scan (O(n)).
  const int no = 50;
  t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < no; ++i) sum += locate(m, {1.0 + u(rng), u(rng)}, 0).nearest_point.y;
  const double out_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / no;
  std::printf(
      "locate on 80k triangles: %.0f ns (hint = previous), %.0f ns (hint 0, far), "
      "%.0f us (outside, scan)  [%g]\n",
      near_ns, far_ns, out_us, sum);
  EXPECT_LT(near_ns, 5000.0);  // generous: shared CI machines, debug builds
}

}  // namespace
}  // namespace amesh
