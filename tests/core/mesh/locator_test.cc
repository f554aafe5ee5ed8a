#include "amesh/mesh/locator.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "amesh/geometry/predicates.h"
#include "fixtures/fixtures.h"

namespace amesh {
namespace {

// The locator must answer what locate() answers: the same containing triangle (the lowest
// index when p is on shared edges is not promised by either; compare containment), or the same
// nearest boundary distance.
void expect_same(const Mesh& m, const Locator& g, Vec2 p, Index hint) {
  const Location a = locate(m, p, hint);
  const Location b = g.locate(m, p, hint);
  ASSERT_EQ(a.inside(), b.inside()) << p.x << " " << p.y;
  if (a.inside()) {
    const auto& t = m.tri[b.triangle];
    EXPECT_NE(geometry::point_in_triangle(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]], p),
              geometry::PointInTriangle::kOutside);
    EXPECT_NEAR(b.bary[0] + b.bary[1] + b.bary[2], 1.0, 4.5e-16);
  } else {
    EXPECT_NEAR(norm(a.nearest_point - p), norm(b.nearest_point - p), 1e-14) << p.x << " " << p.y;
    ASSERT_NE(b.nearest_triangle, kNone);
    // The nearest point is on an edge of the nearest triangle.
    const auto& t = m.tri[b.nearest_triangle];
    double dmin = INFINITY;
    for (int j = 0; j < 3; ++j) {
      const Vec2 q = geometry::closest_point_on_segment(m.xy[t[kTriEdge[j][0]]],
                                                        m.xy[t[kTriEdge[j][1]]], b.nearest_point);
      dmin = std::min(dmin, norm(q - b.nearest_point));
    }
    EXPECT_LT(dmin, 1e-14);
  }
}

TEST(Locator, AgreesWithLocateInsideOutsideAndInHoles) {
  std::mt19937 rng(5);
  for (const auto& [name, m] : fixtures::corpus()) {
    SCOPED_TRACE(name);
    if (m.tri.empty()) continue;
    const Locator g = Locator::build(m);
    ASSERT_FALSE(g.empty());
    Vec2 lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
    for (const Vec2& p : m.xy) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
    const Vec2 span = hi - lo;
    std::uniform_real_distribution<double> u(-0.5, 1.5);
    std::uniform_int_distribution<Index> pick(0, m.num_triangles() - 1);
    for (int i = 0; i < 400; ++i) {
      const Vec2 p{lo.x + span.x * u(rng), lo.y + span.y * u(rng)};
      expect_same(m, g, p, pick(rng));
    }
    // Far away points, and the vertices themselves.
    expect_same(m, g, {1e6, -3e5}, kNone);
    for (const Vec2& p : m.xy) expect_same(m, g, p, 0);
  }
}

// Points strictly inside a triangle are answered from the hint or the grid cell, the others by
// the walk: either way the answer is locate()'s bit for bit (triangle and barycentrics), which
// keeps a background field's metric unchanged whichever path answered. Points on grid lines
// (shared edges), at vertices and just off them exercise the ties.
TEST(Locator, SameAnswerAsLocateBitForBitFromAnyHint) {
  const int n = 40;
  const Mesh m = fixtures::unit_square_grid(n);
  const Locator g = Locator::build(m);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<Index> pick(-1, m.num_triangles() - 1);
  std::uniform_int_distribution<int> line(0, n);
  int strict = 0;
  for (int i = 0; i < 6000; ++i) {
    Vec2 p{u(rng), u(rng)};
    switch (i % 4) {
      case 1:
        p.x = line(rng) / static_cast<double>(n);
        break;  // on a vertical grid line
      case 2:
        p = {line(rng) / static_cast<double>(n), line(rng) / static_cast<double>(n)};
        break;
      case 3:
        p.y = p.x;
        break;  // on the diagonals of one family of cells, if any
      default:
        break;
    }
    const Index hint = pick(rng);
    const Location a = locate(m, p, hint);
    const Location b = g.locate(m, p, hint);
    ASSERT_EQ(a.triangle, b.triangle) << p.x << " " << p.y << " hint " << hint;
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a.bary[k], b.bary[k]) << p.x << " " << p.y;
    if (a.inside()) {
      const auto& t = m.tri[a.triangle];
      strict += geometry::point_in_triangle(m.xy[t[0]], m.xy[t[1]], m.xy[t[2]], p) ==
                geometry::PointInTriangle::kInside;
    }
  }
  EXPECT_GT(strict, 1000);  // the fast path was exercised
  // Brute force for strictly interior points: the one triangle that holds them.
  for (int i = 0; i < 300; ++i) {
    const Vec2 p{u(rng), u(rng)};
    Index found = kNone;
    for (Index t = 0; t < m.num_triangles(); ++t) {
      const auto& v = m.tri[t];
      if (geometry::point_in_triangle(m.xy[v[0]], m.xy[v[1]], m.xy[v[2]], p) !=
          geometry::PointInTriangle::kOutside) {
        found = t;
        break;
      }
    }
    ASSERT_NE(found, kNone);
    const Location b = g.locate(m, p, pick(rng));
    const auto& v = m.tri[found];
    if (geometry::point_in_triangle(m.xy[v[0]], m.xy[v[1]], m.xy[v[2]], p) ==
        geometry::PointInTriangle::kInside) {
      EXPECT_EQ(b.triangle, found);
    }
  }
  // Outside the mesh: not inside, nearest point on the boundary.
  const Location o = g.locate(m, {1.25, 0.5}, 0);
  EXPECT_FALSE(o.inside());
  EXPECT_EQ(o.nearest_point.x, 1.0);
  EXPECT_EQ(o.nearest_point.y, 0.5);
}

TEST(Locator, WrongMeshFallsBackAndEmptyIsSafe) {
  const Mesh a = fixtures::unit_square_grid(4);
  const Mesh b = fixtures::unit_square_grid(5);
  const Locator g = Locator::build(a);
  EXPECT_TRUE(g.locate(b, {0.5, 0.5}).inside());  // triangle counts differ: plain locate
  EXPECT_FALSE(g.locate(a, {NAN, 0.5}).inside());
  const Locator e = Locator::build(Mesh{});
  EXPECT_TRUE(e.empty());
  EXPECT_FALSE(e.locate(Mesh{}, {0, 0}).inside());
}

TEST(Locator, OutsideQueriesAreFastOnEightyThousandTriangles) {
  const Mesh m = fixtures::unit_square_grid(200);
  auto t0 = std::chrono::steady_clock::now();
  const Locator g = Locator::build(m);
  const double build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 20000;
  double sum = 0;
  Index hint = kNone;
  t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    // Just outside the square, near its right side (a candidate point stepping out).
    const Vec2 p{1.0 + 0.01 * u(rng), u(rng)};
    const Location l = g.locate(m, p, hint);
    ASSERT_FALSE(l.inside());
    ASSERT_EQ(l.nearest_point.x, 1.0);
    ASSERT_NEAR(l.nearest_point.y, p.y, 1e-15);
    hint = l.nearest_triangle;
    sum += l.nearest_point.y;
  }
  const double out_ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / n;
  std::printf("Locator on 80k triangles: build %.1f ms, outside query %.0f ns [%g]\n", build_ms,
              out_ns, sum);
  EXPECT_LT(out_ns, 50000.0);  // locate()'s scan takes about 1 ms here
}

}  // namespace
}  // namespace amesh
