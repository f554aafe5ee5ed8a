// Edge measures (edge_measure.h): the vertex-metric lengths and their bounds, the screen at the
// edge's thirds, and the memo of 8-point lengths.
#include "amesh/generate/edge_measure.h"

#include <memory>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "gen_test_util.h"

namespace amesh {
namespace {

using gen::Tri;

Metric2 random_metric(std::mt19937& rng) {
  std::uniform_real_distribution<double> lh(std::log(0.01), std::log(2.0)), th(0, std::numbers::pi);
  return Metric2::from_sizes(std::exp(lh(rng)), std::exp(lh(rng)), th(rng));
}

// metric_length is Metric2::length bit for bit; vertex_edge_longer and EdgeEnds::longer answer
// vertex_edge_length(...) > threshold, the same for every threshold.
TEST(EdgeMeasure, BoundsAgreeWithTheVertexEdgeLength) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1), th(0.3, 3.0);
  int longer = 0, shorter = 0;
  for (int k = 0; k < 20000; ++k) {
    Tri t;
    const Index a = t.add_vertex({u(rng), u(rng)}, random_metric(rng), {}, 0);
    const Index b = t.add_vertex({u(rng), u(rng)}, random_metric(rng), {}, 0);
    const Vec2 e = t.xy[b] - t.xy[a];
    ASSERT_EQ(gen::metric_length(t.met[a], e), t.met[a].length(e));
    const double l = gen::vertex_edge_length(t, a, b);
    ASSERT_EQ(l, edge_length_geometric(e, t.met[a], t.met[b]));
    const gen::EdgeEnds ends(t, a, b);
    for (double threshold : {th(rng), l * 0.999, l * 1.001}) {
      const bool want = l > threshold;
      ASSERT_EQ(gen::vertex_edge_longer(t, a, b, threshold), want) << l << " " << threshold;
      ASSERT_EQ(ends.longer(threshold), want);
      (want ? longer : shorter)++;
    }
  }
  EXPECT_GT(longer, 1000);
  EXPECT_GT(shorter, 1000);
}

// The screen is the edge's length where the field is the vertex metrics, and sees a fine zone
// at the edge's thirds that the vertex metrics do not.
TEST(EdgeMeasure, ScreenSeesTheFieldAtTheThirds) {
  const Metric2 m = Metric2::isotropic(0.1);
  Tri t;
  const Index a = t.add_vertex({0, 0}, m, {}, 0), b = t.add_vertex({0.3, 0}, m, {}, 0);
  const gen::EdgeEnds ends(t, a, b);
  test::Ctx flat(test::constant_field(m));
  LocateHint h;
  EXPECT_NEAR(gen::screen_length(flat.ctx, t.xy[a], ends, h), 3.0, 1e-12);
  // Size 0.01 around x = 0.1 and 0.2 only.
  test::Ctx fine(std::make_shared<test::FnField>([](Vec2 p) {
    const double d = std::min(std::abs(p.x - 0.1), std::abs(p.x - 0.2));
    return Metric2::isotropic(d < 0.01 ? 0.01 : 0.1);
  }));
  EXPECT_NEAR(gen::screen_length(fine.ctx, t.xy[a], ends, h), (3.0 + 3 * (30 + 30) + 3.0) / 8,
              1e-9);
}

// The memo gives edge_length()'s 8-point value, measured once per directed edge.
TEST(EdgeMeasure, MemoMeasuresEachDirectedEdgeOnce) {
  auto calls = std::make_shared<int>(0);
  const auto field = std::make_shared<test::FnField>([calls](Vec2 p) {
    ++*calls;
    return Metric2::from_sizes(0.05 + 0.1 * p.x, 0.02, p.y);
  });
  Tri t;
  const Index a = t.add_vertex({0.1, 0.2}, field->at({0.1, 0.2}), {}, 0);
  const Index b = t.add_vertex({0.6, 0.5}, field->at({0.6, 0.5}), {}, 0);
  LocateHint h;
  const double want = edge_length(*field, t.xy[a], t.xy[b], h, 8);
  gen::EdgeLengthMemo memo;
  *calls = 0;
  EXPECT_EQ(memo.get(t, *field, a, b), want);
  const int first = *calls;
  EXPECT_GT(first, 0);
  EXPECT_EQ(memo.get(t, *field, a, b), want);
  EXPECT_EQ(*calls, first);  // remembered
  memo.get(t, *field, b, a);
  EXPECT_GT(*calls, first);  // the other direction is another edge
}

}  // namespace
}  // namespace amesh
