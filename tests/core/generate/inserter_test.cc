// The Inserter (inserter.h): a point inserted where it is not too close to a vertex or a
// boundary edge in the metric, refused with the reason otherwise; a vertex moved.
#include "amesh/generate/inserter.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "gen_test_util.h"

namespace amesh {
namespace {

using gen::Tri;

// The unit square as two triangles with constrained sides, in the metric m at every vertex.
Tri square(const Metric2& m) {
  Tri t;
  for (Vec2 p : {Vec2{0, 0}, Vec2{1, 0}, Vec2{1, 1}, Vec2{0, 1}})
    t.add_vertex(p, m, {}, gen::kVBoundary | gen::kVCorner);
  const Index a = t.add_triangle(0, 1, 2), b = t.add_triangle(0, 2, 3);
  t.nbr[a][1] = b;
  t.nbr[b][2] = a;
  t.ref[a][0] = 2;
  t.ref[a][2] = 1;
  t.ref[b][0] = 3;
  t.ref[b][1] = 4;
  return t;
}

// Sizes 0.1: the limits below are 0.07 to a vertex, 0.045 to a side.
struct Fixture {
  Metric2 m = Metric2::isotropic(0.1);
  test::Ctx c{test::constant_field(m)};
  Tri tri = square(m);
  gen::AdvanceStats stats;
  gen::Inserter ins{tri, c.ctx, stats};
};

TEST(Inserter, InsertsAPointFarFromEverything) {
  Fixture f;
  const Index x = f.ins.try_insert({0.5, 0.3}, 0, {}, 0.7071);
  ASSERT_EQ(x, 4);
  EXPECT_EQ(f.tri.xy[x], (Vec2{0.5, 0.3}));
  EXPECT_EQ(f.tri.met[x].sym(), f.m.sym());  // the field's metric (no bend to cap it)
  EXPECT_EQ(f.tri.lm[x], f.m.log());
  EXPECT_NE(f.tri.vt[x], kNone);
  EXPECT_EQ(gen::check_tri(f.tri), "");
  EXPECT_EQ(f.stats.rejected_close + f.stats.rejected_outside, 0);
}

TEST(Inserter, RefusesAPointTooCloseToAVertexAndNamesIt) {
  Fixture f;
  const Index x = f.ins.try_insert({0.5, 0.3}, 0, {}, 0.7071);
  ASSERT_NE(x, kNone);
  EXPECT_EQ(f.ins.try_insert({0.53, 0.3}, 0, {}, 0.7071), kNone);  // 0.3 in the metric
  EXPECT_EQ(f.ins.last_near(), x);
  EXPECT_EQ(f.stats.rejected_close, 1);
  // The same point with a limit below its distance goes in.
  EXPECT_NE(f.ins.try_insert({0.53, 0.3}, 0, {}, 0.25), kNone);
  EXPECT_EQ(f.tri.num_vertices(), 6);
}

TEST(Inserter, RefusesAPointTooCloseToABoundaryEdge) {
  Fixture f;
  EXPECT_EQ(f.ins.try_insert({0.5, 0.02}, 0, {}, 0.7071), kNone);  // 0.2 from the side
  EXPECT_EQ(f.ins.last_near(), kNone);                             // a wall, not a vertex
  EXPECT_EQ(f.stats.rejected_close, 1);
  // With a looser edge limit it goes in.
  EXPECT_NE(f.ins.try_insert({0.5, 0.02}, 0, {}, 0.7071, 0.1), kNone);
}

TEST(Inserter, RefusesPointsOutsideOrOnAVertexOrNotFinite) {
  Fixture f;
  EXPECT_EQ(f.ins.try_insert({1.5, 0.5}, 0, {}, 0.7071), kNone);
  EXPECT_EQ(f.ins.try_insert({1.0, 1.0}, 0, {}, 0.0), kNone);  // on a corner
  EXPECT_EQ(f.stats.rejected_outside, 2);
  EXPECT_EQ(f.ins.try_insert({std::numeric_limits<double>::quiet_NaN(), 0.5}, 0, {}, 0.7071),
            kNone);
  EXPECT_EQ(f.tri.num_vertices(), 4);
  EXPECT_EQ(gen::check_tri(f.tri), "");
}

TEST(Inserter, MovesAnInteriorVertexButNeverABoundaryOne) {
  Fixture f;
  const Index x = f.ins.try_insert({0.5, 0.3}, 0, {}, 0.7071);
  ASSERT_NE(x, kNone);
  EXPECT_TRUE(f.ins.try_move(x, {0.45, 0.4}));
  EXPECT_EQ(f.tri.xy[x], (Vec2{0.45, 0.4}));
  EXPECT_EQ(gen::check_tri(f.tri), "");
  EXPECT_FALSE(f.ins.try_move(x, {0.45, 0.01}));  // too close to a side
  EXPECT_FALSE(f.ins.try_move(x, {1.5, 0.4}));    // a triangle around it would turn over
  EXPECT_EQ(f.tri.xy[x], (Vec2{0.45, 0.4}));
  EXPECT_FALSE(f.ins.try_move(0, {0.01, 0.01}));  // a corner
  EXPECT_EQ(f.tri.xy[0], (Vec2{0, 0}));
}

// A scaffold vertex is no obstacle to a candidate, and goes once a vertex comes within
// kScaffoldClear of it.
TEST(Inserter, ClearsTheScaffoldVerticesANewVertexComesNear) {
  Fixture f;
  const Index s = f.ins.try_insert({0.5, 0.5}, 0, {}, 0.7071);
  ASSERT_NE(s, kNone);
  f.tri.vflag[s] = static_cast<std::uint8_t>(f.tri.vflag[s] | gen::kVScaffold);
  f.tri.scaffold_alive = 1;
  const Index x = f.ins.try_insert({0.52, 0.5}, 0, {}, 0.7071);  // 0.2 from s in the metric
  ASSERT_NE(x, kNone);
  EXPECT_EQ(f.tri.scaffold_alive, 0);
  EXPECT_EQ(f.stats.scaffold_removed, 1);
  EXPECT_EQ(f.tri.vt[s], kNone);
  EXPECT_EQ(gen::check_tri(f.tri), "");
}

}  // namespace
}  // namespace amesh
