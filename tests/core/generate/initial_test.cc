// Initial triangulation of the boundary points with boundary recovery and removal of the
// outside (gen::initial_triangulation, DESIGN.md §2 step 2), on adversarial polygons.
//
// Regression: these polygons exposed a boundary-recovery walk that left a crossed triangle
// through the wrong edge (fixed in d7fd227); every boundary edge here is crossed by several
// Delaunay edges of the boundary points.
#include "amesh/generate/initial.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gen_test_util.h"

namespace amesh {
namespace {

using Loops = std::vector<std::vector<Vec2>>;

// Every guarantee of initial_triangulation on the polygon(s) `loops` (outer loop
// counter-clockwise first, holes clockwise).
void check_initial(const Loops& loops, const std::string& name) {
  SCOPED_TRACE(name);
  const gen::BoundaryPoints bp = test::boundary_from_loops(loops);
  test::Ctx c(test::constant_field(Metric2()));
  auto r = gen::initial_triangulation(bp, c.ctx);
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  const gen::Tri& tri = *r;

  EXPECT_EQ(gen::check_tri(tri), "");
  // The box is gone: exactly the boundary points remain, unchanged and in order.
  ASSERT_EQ(tri.num_vertices(), static_cast<Index>(bp.xy.size()));
  for (Index i = 0; i < tri.num_vertices(); ++i) {
    EXPECT_EQ(tri.xy[i], bp.xy[i]) << "vertex " << i;
    EXPECT_FALSE(tri.vflag[i] & gen::kVBox);
    EXPECT_TRUE(tri.vflag[i] & gen::kVBoundary);
    EXPECT_NE(tri.vt[i], kNone) << "vertex " << i << " has no triangle";
  }
  // No dead slots after compaction; Euler: a polygon with n vertices and h holes and no
  // interior point has n + 2h - 2 triangles.
  Index live = 0;
  for (Index t = 0; t < tri.num_tri_slots(); ++t) live += tri.alive[t] ? 1 : 0;
  EXPECT_EQ(live, tri.num_tri_slots());
  const Index holes = static_cast<Index>(loops.size()) - 1;
  EXPECT_EQ(live, static_cast<Index>(bp.xy.size()) + 2 * holes - 2);

  // Every boundary edge is a constrained edge of exactly one triangle, with the domain on its
  // left (the triangle holds a -> b in counter-clockwise order), its ref, no neighbour.
  std::vector<Index> fan;
  for (std::size_t e = 0; e < bp.edges.size(); ++e) {
    const Index a = bp.edges[e][0], b = bp.edges[e][1];
    fan.clear();
    tri.ring(a, fan);
    int found = 0;
    for (Index t : fan) {
      const int j = tri.edge_index(t, a, b);
      if (j < 0) continue;
      ++found;
      EXPECT_EQ(tri.v[t][gen::next3(j)], a) << "edge " << e << " has the domain on its right";
      EXPECT_EQ(tri.v[t][gen::prev3(j)], b);
      EXPECT_EQ(tri.ref[t][j], bp.edge_ref[e]) << "edge " << e;
      EXPECT_EQ(tri.nbr[t][j], kNone) << "edge " << e;
    }
    EXPECT_EQ(found, 1) << "boundary edge " << e << " (" << a << ", " << b << ") not recovered";
  }
  // No other constrained edge, and every edge without a neighbour is a boundary edge.
  std::size_t constrained = 0;
  for (Index t = 0; t < tri.num_tri_slots(); ++t) {
    for (int j = 0; j < 3; ++j) {
      if (tri.constrained(t, j)) ++constrained;
      if (tri.nbr[t][j] == kNone) {
        EXPECT_TRUE(tri.constrained(t, j)) << "triangle " << t;
      }
    }
  }
  EXPECT_EQ(constrained, bp.edges.size());

  // Nothing outside: every centroid inside the domain and the area is the polygon's.
  Domain d;
  double area = 0;
  for (const auto& l : loops) {
    d.loops.push_back(test::make_loop(l, 0));
    area += test::signed_area(l);  // holes are clockwise: negative
  }
  for (Index t = 0; t < tri.num_tri_slots(); ++t) {
    const auto& v = tri.v[t];
    const Vec2 g = (tri.xy[v[0]] + tri.xy[v[1]] + tri.xy[v[2]]) * (1.0 / 3.0);
    EXPECT_TRUE(test::in_domain(g, d)) << "triangle " << t << " outside the domain";
  }
  EXPECT_NEAR(test::tri_area(tri), area, 1e-12 * std::abs(area));
}

// Subdivides every edge of a polygon into pieces no longer than h (collinear points).
std::vector<Vec2> subdivide(const std::vector<Vec2>& p, double h) {
  std::vector<Vec2> out;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec2 a = p[k], b = p[(k + 1) % p.size()];
    const int m = std::max(1, static_cast<int>(std::ceil(norm(b - a) / h)));
    for (int i = 0; i < m; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / m));
  }
  return out;
}

// Base [0,30] x [0,1], teeth [i, i+0.5] x [1, 10]: long thin slots the Delaunay
// triangulation of the vertices cuts straight across.
std::vector<Vec2> comb_with_thirty_teeth() {
  std::vector<Vec2> p{{0, 0}, {30, 0}, {30, 1}};
  for (int i = 29; i >= 0; --i) {
    p.push_back({i + 0.5, 1});
    p.push_back({i + 0.5, 10});
    p.push_back({static_cast<double>(i), 10});
    p.push_back({static_cast<double>(i), 1});
  }
  return p;
}

TEST(Initial, CombWithThirtyTeeth) {
  const std::vector<Vec2> p = comb_with_thirty_teeth();
  check_initial({p}, "comb vertices only");
  check_initial({subdivide(p, 0.7)}, "comb subdivided");  // many collinear boundary points
}

TEST(Initial, ZigZagWithThirtyTeeth) {
  std::vector<Vec2> p{{0, 0}, {30, 0}, {30, 1}};
  for (int i = 29; i >= 0; --i) {
    p.push_back({i + 0.5, 20});
    p.push_back({static_cast<double>(i), 1});
  }
  check_initial({p}, "zig-zag");
}

TEST(Initial, ThinChannel) {
  // [0,1] x [0,0.01]: 3 points along the bottom, 51 along the top. The bottom edges (length
  // 0.5) have every top point inside their diametral circle: none is Delaunay.
  std::vector<Vec2> p{{0, 0}, {0.5, 0}, {1, 0}};
  for (int k = 50; k >= 0; --k) p.push_back({k / 50.0, 0.01});
  check_initial({p}, "channel");
  // And the other way round, with staggered points on both sides.
  std::vector<Vec2> q;
  for (int k = 0; k <= 40; ++k) q.push_back({k / 40.0, 0});
  q.push_back({1, 0.01});
  for (int k = 38; k >= 1; --k) q.push_back({(k + 0.5) / 40.0, 0.01});
  q.push_back({0, 0.01});
  check_initial({q}, "staggered channel");
}

TEST(Initial, SquareWithCircularHole) {
  const std::vector<Vec2> outer{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const auto hole = test::circle({0.5, 0.5}, 0.2, 64, /*cw=*/true);
  check_initial({outer, hole}, "square with a 64-point hole");
  // Off-centre hole nearly touching the outer boundary, and two holes.
  check_initial({outer, test::circle({0.25, 0.5}, 0.249, 64, true)}, "hole near the side");
  check_initial({subdivide(outer, 0.3), test::circle({0.3, 0.3}, 0.15, 40, true),
                 test::circle({0.7, 0.7}, 0.15, 40, true)},
                "two holes");
}

TEST(Initial, Spiral) {
  // A band of width 0.3 wound twice around the origin: r = 0.1 + 0.1 theta (+ 0.3 outside),
  // theta in [0, 4 pi]; out along the outer curve, back along the inner one.
  std::vector<Vec2> p;
  const int n = 126;
  for (int k = 0; k <= n; ++k) {
    const double t = 4 * M_PI * k / n, r = 0.4 + 0.1 * t;
    p.push_back({r * std::cos(t), r * std::sin(t)});
  }
  for (int k = n; k >= 0; --k) {
    const double t = 4 * M_PI * k / n, r = 0.1 + 0.1 * t;
    p.push_back({r * std::cos(t), r * std::sin(t)});
  }
  ASSERT_GT(test::signed_area(p), 0);
  Domain d;
  d.loops.push_back(test::make_loop(p, 1));
  ASSERT_TRUE(d.validate().ok()) << d.validate().to_string();
  check_initial({p}, "spiral");
}

TEST(Initial, NearlyCollinearPoints) {
  // The bottom side is 101 points alternating 1e-13 above and below y = 0 (a zig-zag of tiny
  // amplitude); the top is a single far point: every triangle is a sliver.
  std::vector<Vec2> p;
  for (int k = 0; k <= 100; ++k) p.push_back({k / 100.0, (k % 2 ? 1e-13 : -1e-13)});
  p.push_back({0.5, 1e-3});
  Domain d;
  d.loops.push_back(test::make_loop(p, 1));
  ASSERT_TRUE(d.validate().ok()) << d.validate().to_string();
  check_initial({p}, "tiny zig-zag");
  // Exactly collinear runs with a nearly-flat hull: points on y = 0 and on y = 1e-9 x.
  std::vector<Vec2> q;
  for (int k = 0; k <= 60; ++k) q.push_back({k / 60.0, 0});
  for (int k = 60; k >= 1; --k) q.push_back({k / 60.0, 1e-9 * (1 + k / 60.0)});
  check_initial({q}, "flat wedge");
}

TEST(Initial, ManyBoundaryPointsInARandomisedOrder) {
  // Beyond 4096 points the boundary goes in in a randomised order (in loop order each point
  // flipped a fan that grew with the points before it: 20k points took 2.0 s, 40k 6 s): the
  // same checks, on a square with 6000 points per side and on the comb with 20k points
  // (slots the Delaunay triangulation cuts across).
  check_initial({subdivide({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 1.0 / 6000)}, "square 24k");
  check_initial({subdivide(comb_with_thirty_teeth(), 0.03)}, "comb 20k");
}

TEST(Initial, RejectsDuplicateAndThroughPoints) {
  test::Ctx c(test::constant_field(Metric2()));
  {
    // A point repeated (two boundary points at one place).
    auto bp = test::boundary_from_loops({{{0, 0}, {1, 0}, {1, 1}, {1, 0}, {0, 1}}});
    auto r = gen::initial_triangulation(bp, c.ctx);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().to_string();
  }
  {
    // Edge (0,0)-(2,0) passes through the boundary point (1,0) of the hole-free second loop.
    auto bp = test::boundary_from_loops(
        {{{0, 0}, {2, 0}, {2, 2}, {0, 2}}, {{1, 0}, {1.5, 0.5}, {0.5, 0.5}}});
    auto r = gen::initial_triangulation(bp, c.ctx);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().to_string();
  }
  {
    test::Ctx cc(test::constant_field(Metric2()));
    cc.cancel = [] { return true; };
    const std::vector<Vec2> p = test::circle({0, 0}, 1, 1000);
    auto r = gen::initial_triangulation(test::boundary_from_loops({p}), cc.ctx);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.status().code(), StatusCode::kCancelled);
  }
}

}  // namespace
}  // namespace amesh
