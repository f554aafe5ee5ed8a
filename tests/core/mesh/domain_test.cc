#include "amesh/generate/domain.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fixtures/fixtures.h"

namespace amesh {
namespace {

using ::testing::HasSubstr;

double area(const BoundaryLoop& l) {
  double a = 0;
  for (std::size_t k = 0; k < l.points.size(); ++k) {
    a += cross(l.points[k], l.points[(k + 1) % l.points.size()]);
  }
  return 0.5 * a;
}

BoundaryLoop loop(std::vector<Vec2> pts) {
  BoundaryLoop l;
  l.points = std::move(pts);
  return l;
}

Domain with_hole(std::vector<Vec2> hole) {
  Domain d = Domain::rectangle({0, 0}, {3, 3});
  d.loops.push_back(loop(std::move(hole)));
  return d;
}

TEST(Domain, UnitSquareAndRectangle) {
  const Domain d = Domain::unit_square();
  ASSERT_EQ(d.loops.size(), 1u);
  const BoundaryLoop& l = d.loops[0];
  EXPECT_EQ(l.points, (std::vector<Vec2>{{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
  EXPECT_EQ(l.edge_refs, (std::vector<std::int32_t>{1, 2, 3, 4}));
  EXPECT_EQ(l.corner, (std::vector<bool>{true, true, true, true}));
  EXPECT_TRUE(d.validate().ok());
  Vec2 lo, hi;
  d.bounds(lo, hi);
  EXPECT_EQ(lo, (Vec2{0, 0}));
  EXPECT_EQ(hi, (Vec2{1, 1}));
  const Domain r = Domain::rectangle({-2, 1}, {3, 1.5});
  EXPECT_EQ(r.loops[0].points[1], (Vec2{3, 1}));
  EXPECT_EQ(r.loops[0].points[3], (Vec2{-2, 1.5}));
  EXPECT_DOUBLE_EQ(area(r.loops[0]), 2.5);  // counter-clockwise
  EXPECT_TRUE(r.validate().ok());
  r.bounds(lo, hi);
  EXPECT_EQ(lo, (Vec2{-2, 1}));
  EXPECT_EQ(hi, (Vec2{3, 1.5}));
  Domain empty;
  empty.bounds(lo, hi);
  EXPECT_EQ(lo, (Vec2{0, 0}));
  EXPECT_EQ(hi, (Vec2{0, 0}));
  EXPECT_FALSE(empty.validate().ok());
}

TEST(Domain, ValidHolesInEitherOrientation) {
  EXPECT_TRUE(with_hole({{1, 1}, {1, 2}, {2, 2}, {2, 1}}).validate().ok());  // clockwise
  EXPECT_TRUE(with_hole({{1, 1}, {2, 1}, {2, 2}, {1, 2}}).validate().ok());  // counter-clockwise
  // The hole may be listed first: the outer loop is the one of largest area.
  Domain d = with_hole({{1, 1}, {2, 1}, {2, 2}, {1, 2}});
  std::swap(d.loops[0], d.loops[1]);
  EXPECT_TRUE(d.validate().ok());
  // Collinear consecutive edges (a 180-degree vertex) are fine.
  EXPECT_TRUE(Domain{{loop({{0, 0}, {1, 0}, {2, 0}, {2, 1}})}}.validate().ok());
}

TEST(Domain, ValidateNamesWhatIsWrong) {
  const auto msg = [](const Domain& d) {
    const Status s = d.validate();
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    return s.message();
  };
  // Self-crossing bow-tie.
  EXPECT_THAT(msg(Domain{{loop({{0, 0}, {1, 1}, {1, 0}, {0, 1}})}}),
              HasSubstr("loop 0 edge 0 crosses loop 0 edge 2 (self-intersecting loop)"));
  // A hole crossing the outer loop.
  EXPECT_THAT(msg(with_hole({{2, 1}, {4, 1}, {4, 2}, {2, 2}})), HasSubstr("(loops cross)"));
  // A hole touching the outer loop (a vertex on its edge).
  EXPECT_THAT(msg(with_hole({{1, 0}, {2, 1}, {1, 1}})), HasSubstr("touches"));
  // Zero-length edge (also between the last and the first point).
  EXPECT_THAT(msg(Domain{{loop({{0, 0}, {1, 0}, {1, 0}, {0, 1}})}}),
              HasSubstr("loop 0 edge 1 has zero length"));
  EXPECT_THAT(msg(Domain{{loop({{0, 0}, {1, 0}, {0, 1}, {0, 0}})}}),
              HasSubstr("loop 0 edge 3 has zero length"));
  // NaN and infinite points.
  EXPECT_THAT(msg(Domain{{loop({{0, 0}, {NAN, 0}, {0, 1}})}}),
              HasSubstr("loop 0 point 1 is not finite"));
  EXPECT_THAT(msg(with_hole({{1, 1}, {2, 1}, {2, INFINITY}})), HasSubstr("loop 1 point 2"));
  // Too few points; wrong-sized arrays.
  EXPECT_THAT(msg(Domain{{loop({{0, 0}, {1, 0}})}}), HasSubstr("loop 0 has 2 points"));
  Domain d = Domain::unit_square();
  d.loops[0].edge_refs.pop_back();
  EXPECT_THAT(msg(d), HasSubstr("loop 0 has 3 edge refs for 4 edges"));
  d = Domain::unit_square();
  d.loops[0].corner.push_back(false);
  EXPECT_THAT(msg(d), HasSubstr("loop 0 has 5 corner flags for 4 points"));
  // A repeated (non-consecutive) point: the loop pinches.
  EXPECT_THAT(msg(Domain{{loop({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 1}})}}),
              HasSubstr("loop 0 point 5 repeats loop 0 point 2 at (1, 1)"));
  // Folding back onto itself (a spike).
  EXPECT_THAT(msg(Domain{{loop({{0, 0}, {2, 0}, {1, 0}, {1, 1}})}}), HasSubstr("overlaps"));
  // A hole outside the outer loop, and an island inside a hole.
  EXPECT_THAT(msg(with_hole({{5, 1}, {6, 1}, {6, 2}})),
              HasSubstr("loop 1 (a hole) lies outside the outer loop 0"));
  d = with_hole({{0.5, 0.5}, {2.5, 0.5}, {2.5, 2.5}, {0.5, 2.5}});
  d.loops.push_back(loop({{1, 1}, {2, 1}, {2, 2}, {1, 2}}));
  EXPECT_THAT(msg(d), HasSubstr("loop 2 lies inside hole 1"));
}

TEST(Domain, LargeLoopsValidateInNearLinearTime) {
  // A 100000-edge circle with a 20000-edge hole.
  const auto circle = [](std::size_t n, double r, bool cw) {
    BoundaryLoop l;
    for (std::size_t k = 0; k < n; ++k) {
      const double a = 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
      l.points.push_back({r * std::cos(a), (cw ? -1 : 1) * r * std::sin(a)});
    }
    return l;
  };
  Domain d{{circle(100000, 1.0, false), circle(20000, 0.5, true)}};
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(d.validate().ok());
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("Domain::validate, 120000 edges: %.1f ms\n", ms);
  EXPECT_LT(ms, 20000.0);  // very generous: sanitizer and loaded CI builds
  // Push one hole point out through the outer loop.
  d.loops[1].points[777] = {1.5, 0.0};
  EXPECT_THAT(d.validate().message(), HasSubstr("(loops cross)"));
}

TEST(Domain, FromMeshBoundaryOfTheFixtures) {
  // Unit square grid: one loop from (0,0), counter-clockwise, refs and corners kept.
  Expected<Domain> d = Domain::from_mesh_boundary(fixtures::unit_square_grid(3));
  ASSERT_TRUE(d) << d.status().to_string();
  ASSERT_EQ(d->loops.size(), 1u);
  const BoundaryLoop& l = d->loops[0];
  ASSERT_EQ(l.points.size(), 12u);
  EXPECT_EQ(l.points[0], (Vec2{0, 0}));
  EXPECT_EQ(l.points[3], (Vec2{1, 0}));
  EXPECT_EQ(l.edge_refs, (std::vector<std::int32_t>{1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4}));
  EXPECT_EQ(l.corner, (std::vector<bool>{true, false, false, true, false, false, true, false, false,
                                         true, false, false}));
  EXPECT_NEAR(area(l), 1.0, 1e-15);
  EXPECT_TRUE(d->validate().ok());
  // Square with a hole: two loops, the outer first (counter-clockwise), the hole clockwise.
  d = Domain::from_mesh_boundary(fixtures::square_with_hole(2));
  ASSERT_TRUE(d);
  ASSERT_EQ(d->loops.size(), 2u);
  EXPECT_NEAR(area(d->loops[0]), 9.0, 1e-13);
  EXPECT_NEAR(area(d->loops[1]), -1.0, 1e-13);
  EXPECT_EQ(d->loops[1].points.size(), 8u);
  EXPECT_EQ(d->loops[1].edge_refs, (std::vector<std::int32_t>{8, 8, 7, 7, 6, 6, 5, 5}));
  EXPECT_TRUE(d->validate().ok());
  // L-shape and the mixed quad mesh.
  d = Domain::from_mesh_boundary(fixtures::l_shape(2));
  ASSERT_TRUE(d);
  EXPECT_NEAR(area(d->loops[0]), 3.0, 1e-14);
  EXPECT_EQ(std::count(d->loops[0].corner.begin(), d->loops[0].corner.end(), true), 6);
  EXPECT_TRUE(d->validate().ok());
  d = Domain::from_mesh_boundary(fixtures::quad_mesh(3));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->loops[0].points.size(), 12u);
}

TEST(Domain, FromMeshBoundaryWithoutEdgeUsesFreeEdges) {
  Mesh m = fixtures::square_with_hole(1);
  m.edge.clear();
  m.edge_ref.clear();
  m.corners.clear();
  Expected<Domain> d = Domain::from_mesh_boundary(m);
  ASSERT_TRUE(d);
  ASSERT_EQ(d->loops.size(), 2u);
  EXPECT_TRUE(d->loops[0].edge_refs.empty());
  EXPECT_TRUE(d->loops[0].corner.empty());
  EXPECT_NEAR(area(d->loops[0]), 9.0, 1e-13);  // free edges: element on the left
  EXPECT_NEAR(area(d->loops[1]), -1.0, 1e-13);
  EXPECT_TRUE(d->validate().ok());
  // Also for all-quad meshes.
  Mesh q = fixtures::quad_mesh(2, true);
  q.edge.clear();
  d = Domain::from_mesh_boundary(q);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->loops[0].points.size(), 8u);
}

TEST(Domain, FromMeshBoundaryErrors) {
  // Open chain: one boundary edge missing.
  Mesh m = fixtures::unit_square_grid(2);
  m.edge.erase(m.edge.begin() + 2);
  m.edge_ref.erase(m.edge_ref.begin() + 2);
  Expected<Domain> d = Domain::from_mesh_boundary(m);
  ASSERT_FALSE(d);
  EXPECT_THAT(d.status().message(), HasSubstr("open chain"));
  // Branching: two squares sharing a corner (a pinch vertex with four boundary edges).
  Mesh p;
  p.xy = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 1}, {2, 2}, {1, 2}};
  p.tri = {{0, 1, 2}, {0, 2, 3}, {2, 4, 5}, {2, 5, 6}};
  d = Domain::from_mesh_boundary(p);
  ASSERT_FALSE(d);
  EXPECT_THAT(d.status().message(), HasSubstr("vertex 2 has 4 boundary edges (branching"));
  // Bad indices.
  m = fixtures::unit_square_grid(2);
  m.edge[0][1] = 99;
  EXPECT_FALSE(Domain::from_mesh_boundary(m));
  m = fixtures::unit_square_grid(2);
  m.tri[0][0] = -5;
  EXPECT_FALSE(Domain::from_mesh_boundary(m));
  EXPECT_FALSE(Domain::from_mesh_boundary(Mesh{}));
  // An interior constrained edge in `edge` is not boundary: skipped.
  m = fixtures::unit_square_grid(2);
  m.edge.push_back({0, 4});
  m.edge_ref.push_back(9);
  d = Domain::from_mesh_boundary(m);
  ASSERT_TRUE(d) << d.status().to_string();
  EXPECT_EQ(d->loops.size(), 1u);
  EXPECT_EQ(d->loops[0].points.size(), 8u);
}

}  // namespace
}  // namespace amesh
