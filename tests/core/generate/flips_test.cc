// The last flips (gen::flip_long_edges, gen::flip_flat_triangles; flips.h).
#include "amesh/generate/flips.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

#include "amesh/generate/edge_measure.h"
#include "amesh/generate/fill.h"
#include "amesh/geometry/predicates.h"
#include "fixtures/fixtures.h"
#include "gen_test_util.h"

namespace amesh {
namespace {

using gen::Tri;
constexpr double kPi = std::numbers::pi;

// A triangle positive to the exact predicates but flat as a reader computes its area from the
// doubles (b one rounding step off the diagonal a-c): flipped across its longest edge.
TEST(FlipFlat, FlipsATriangleFlatToRounding) {
  gen::Tri tri;
  const Metric2 m = Metric2::isotropic(0.1);
  const Index a = tri.add_vertex({0, 0}, m, {}, 0), d = tri.add_vertex({1, 0}, m, {}, 0);
  const Index c = tri.add_vertex({1, 1}, m, {}, 0);
  const Index b = tri.add_vertex({0.5, std::nextafter(0.5, 1.0)}, m, {}, 0);
  const Index t0 = tri.add_triangle(a, d, c), t1 = tri.add_triangle(a, c, b);
  tri.nbr[t0][1] = t1;  // across c-a (opposite d)
  tri.nbr[t1][2] = t0;  // across a-c (opposite b)
  ASSERT_GT(geometry::orient2d(tri.xy[a], tri.xy[c], tri.xy[b]), 0);
  EXPECT_EQ(gen::flip_flat_triangles(tri, 4), 1);
  for (Index t : {t0, t1}) {
    const auto& v = tri.v[t];
    const Vec2 p = tri.xy[v[0]], q = tri.xy[v[1]], r = tri.xy[v[2]];
    EXPECT_GT((q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x), 0.4) << t;
    EXPECT_GE(tri.vertex_index(t, b), 0);
    EXPECT_GE(tri.vertex_index(t, d), 0);
  }
  EXPECT_EQ(gen::flip_flat_triangles(tri, 4), 0);  // nothing flat left
}

// flip_long_edges as it was before its later sweeps scanned only the triangles with long
// edges or changed: every sweep scans every triangle.
int flip_long_edges_every_triangle(Tri& tri, gen::Context& ctx, int max_sweeps) {
  const auto measured = [&](Index a, Index b) {
    LocateHint h = tri.hint[a];
    return edge_length(ctx.field(), tri.xy[a], tri.xy[b], h, 8);
  };
  int total = 0;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    int flips = 0;
    for (Index t = 0; t < tri.num_tri_slots(); ++t) {
      if (!tri.alive[t]) continue;
      for (int j = 0; j < 3; ++j) {
        const Index u = tri.nbr[t][j];
        if (u == kNone || tri.constrained(t, j)) continue;
        const Index b = tri.v[t][gen::next3(j)], c = tri.v[t][gen::prev3(j)];
        if (!gen::vertex_edge_longer(tri, b, c, gen::kFillSplit)) continue;
        const double l = measured(b, c);
        if (l <= gen::kFillSplit) continue;
        const Index a = tri.v[t][j], d = tri.v[u][tri.nbr_index(u, t)];
        if (!tri.flippable(t, j) || measured(a, d) >= l) continue;
        tri.flip(t, j);
        ++flips;
        break;
      }
    }
    total += flips;
    if (flips == 0) break;
  }
  return total;
}

TEST(FlipLongEdges, LaterSweepsScanOnlyWhatCanFlip) {
  // Sizes below the grid spacing in a rotating direction: many long edges, flips over several
  // sweeps. The same flips in the same order as full scans, for any sweep limit.
  const auto field = [](Vec2 p) {
    return Metric2::from_sizes(0.06, 0.012, 2 * kPi * (p.x + 0.5 * p.y));
  };
  test::Ctx c(std::make_shared<test::FnField>(field));
  int first = 0, most = 0;
  for (const int sweeps : {1, 2, 3, 100}) {
    SCOPED_TRACE(sweeps);
    const Mesh mesh = fixtures::jittered_grid(24, 0.3, 9);
    Tri a = test::grid_tri(mesh, field);
    Tri b = a;
    Tri m = a;
    const int fa = gen::flip_long_edges(a, c.ctx, sweeps);
    const int fb = flip_long_edges_every_triangle(b, c.ctx, sweeps);
    EXPECT_EQ(fa, fb);
    EXPECT_EQ(a.v, b.v);
    EXPECT_EQ(a.nbr, b.nbr);
    EXPECT_EQ(gen::check_tri(a), "");
    // With the lengths remembered across two calls (the second finds nothing left to flip,
    // as a second full scan would): the same flips.
    gen::EdgeLengthMemo memo;
    const int fm = gen::flip_long_edges(m, c.ctx, sweeps, &memo);
    EXPECT_EQ(fm, fa);
    EXPECT_EQ(m.v, a.v);
    EXPECT_EQ(m.nbr, a.nbr);
    Tri again = m;
    EXPECT_EQ(gen::flip_long_edges(m, c.ctx, sweeps, &memo),
              gen::flip_long_edges(again, c.ctx, sweeps));
    EXPECT_EQ(m.v, again.v);
    if (sweeps == 1) first = fa;
    most = std::max(most, fa);
  }
  EXPECT_GT(first, 20);
  EXPECT_GT(most, first);  // later sweeps flip too
}

}  // namespace
}  // namespace amesh
