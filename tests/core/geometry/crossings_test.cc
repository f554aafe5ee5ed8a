#include "amesh/geometry/crossings.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace amesh::geometry {
namespace {

using Segs = std::vector<std::array<std::int32_t, 2>>;

Segs loop_segments(std::size_t n, std::size_t base = 0) {
  Segs s;
  for (std::size_t k = 0; k < n; ++k) {
    s.push_back(
        {static_cast<std::int32_t>(base + k), static_cast<std::int32_t>(base + (k + 1) % n)});
  }
  return s;
}

TEST(Crossings, SquareIsSimpleBowTieIsNot) {
  const std::vector<Vec2> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_FALSE(find_crossing(square, loop_segments(4)).has_value());
  const std::vector<Vec2> bow = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  const auto c = find_crossing(bow, loop_segments(4));
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->first, 0u);
  EXPECT_EQ(c->second, 2u);
  EXPECT_EQ(c->kind, SegmentIntersection::kProper);
}

TEST(Crossings, SharedEndpointMayOnlyTouch) {
  // Consecutive collinear edges going on: fine. Folding back: overlap.
  const std::vector<Vec2> pts = {{0, 0}, {1, 0}, {2, 0}, {0.5, 0}};
  EXPECT_FALSE(find_crossing(pts, Segs{{0, 1}, {1, 2}}).has_value());
  const auto c = find_crossing(pts, Segs{{0, 1}, {1, 3}});
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->kind, SegmentIntersection::kOverlap);
  // A point repeated under another index touches: reported.
  const std::vector<Vec2> dup = {{0, 0}, {1, 0}, {1, 0}, {1, 1}};
  ASSERT_TRUE(find_crossing(dup, Segs{{0, 1}, {2, 3}}).has_value());
  // A vertex on another edge (T-contact).
  const std::vector<Vec2> t = {{0, 0}, {2, 0}, {1, 0}, {1, 1}};
  const auto ct = find_crossing(t, Segs{{0, 1}, {2, 3}});
  ASSERT_TRUE(ct.has_value());
  EXPECT_EQ(ct->kind, SegmentIntersection::kTouching);
  // Bad indices and non-finite points are ignored.
  const std::vector<Vec2> nanp = {{0, 0}, {1, 1}, {1, 0}, {0, NAN}};
  EXPECT_FALSE(find_crossing(nanp, Segs{{0, 1}, {2, 3}, {0, 9}, {-1, 2}}).has_value());
}

// A star-shaped polygon with n vertices (radius varying with angle), simple by construction.
std::vector<Vec2> star(std::size_t n) {
  std::vector<Vec2> p;
  for (std::size_t k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
    const double r = 1.0 + 0.3 * std::sin(7 * a) + 0.05 * std::sin(1000 * a);
    p.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return p;
}

TEST(Crossings, LargeLoopIsFastAndFindsOneInjectedCrossing) {
  const std::size_t n = 100000;
  std::vector<Vec2> p = star(n);
  // A hole inside: a small circle, and a long segment set that spans the grid.
  const Segs s = loop_segments(n);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(find_crossing(p, s).has_value());
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("find_crossing: %zu segments, no crossing, %.1f ms\n", n, ms);
  EXPECT_LT(ms, 20000.0);  // very generous: sanitizer and loaded CI builds
  // Swap two vertices far apart: the loop now crosses itself.
  std::swap(p[1000], p[60000]);
  const auto c = find_crossing(p, s);
  ASSERT_TRUE(c.has_value());
  const auto touches = [&](std::size_t i) {
    return s[i][0] == 1000 || s[i][1] == 1000 || s[i][0] == 60000 || s[i][1] == 60000;
  };
  EXPECT_TRUE(touches(c->first) || touches(c->second));
}

TEST(Crossings, ManyLongEdgesAndClusteredTinyEdges) {
  // A comb: long thin teeth (long edges) next to each other, plus a cluster of tiny edges;
  // exercises the piece registration and the recursive re-gridding.
  std::vector<Vec2> p;
  const int teeth = 2000;
  for (int k = 0; k < teeth; ++k) {
    p.push_back({k * 1.0, 0});
    p.push_back({k * 1.0 + 0.5, 1000});
  }
  p.push_back({teeth * 1.0, -1});
  for (int k = 0; k < 5000; ++k) p.push_back({teeth - k * 1e-6, -2});  // tiny edges
  p.push_back({-1, -2});
  const Segs s = loop_segments(p.size());
  EXPECT_FALSE(find_crossing(p, s).has_value());
  p[10].x += 1.2;  // the base of tooth 5 moves past the next tooth: edges 9 and 11 cross
  EXPECT_TRUE(find_crossing(p, s).has_value());
}

TEST(Crossings, AllSegmentsThroughOnePointDoNotLoop) {
  // Degenerate grid: every segment through the origin region (brute force after recursion).
  std::vector<Vec2> p;
  Segs s;
  for (int k = 0; k < 200; ++k) {
    const double a = std::numbers::pi * k / 200.0;
    p.push_back({std::cos(a), std::sin(a)});
    p.push_back({-std::cos(a), -std::sin(a)});
    s.push_back({2 * k, 2 * k + 1});
  }
  const auto c = find_crossing(p, s);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->kind, SegmentIntersection::kProper);
}

}  // namespace
}  // namespace amesh::geometry
