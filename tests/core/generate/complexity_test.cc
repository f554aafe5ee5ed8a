// gen::metric_complexity (complexity.h): the integral of sqrt(det M) over the initial
// triangulation, by area-stratified samples.
#include "amesh/generate/complexity.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "amesh/generate/boundary.h"
#include "amesh/generate/initial.h"
#include "gen_test_util.h"

namespace amesh {
namespace {

// The boundary triangulation of `domain` in `field`'s metric, and its complexity estimates.
struct Estimate {
  double area = 0;
  double c256 = 0, c2048 = 0, c2048b = 0;
};
Estimate estimate(const Domain& domain, std::shared_ptr<const MetricField> field) {
  test::Ctx c(std::move(field));
  auto bp = gen::discretize_boundary(domain, c.ctx);
  EXPECT_TRUE(bp.has_value());
  auto tri = gen::initial_triangulation(*bp, c.ctx);
  EXPECT_TRUE(tri.has_value());
  Estimate e;
  for (Index t = 0; t < tri->num_tri_slots(); ++t) {
    if (!tri->alive[t]) continue;
    const auto& v = tri->v[t];
    e.area += 0.5 * cross(tri->xy[v[1]] - tri->xy[v[0]], tri->xy[v[2]] - tri->xy[v[0]]);
  }
  e.c256 = gen::metric_complexity(*tri, c.ctx, 256, 0);
  e.c2048 = gen::metric_complexity(*tri, c.ctx, 2048, 1);
  e.c2048b = gen::metric_complexity(*tri, c.ctx, 2048, 1);
  return e;
}

TEST(MetricComplexity, UniformMetricGivesTheAreaOverHSquared) {
  const Estimate e =
      estimate(Domain::unit_square(), test::constant_field(Metric2::isotropic(0.01)));
  EXPECT_NEAR(e.area, 1.0, 1e-12);
  EXPECT_NEAR(e.c256, 1e4, 1e-6);
  EXPECT_NEAR(e.c2048, 1e4, 1e-6);
}

TEST(MetricComplexity, SquareWithAHoleCountsOnlyTheDomain) {
  Domain d = Domain::unit_square();
  BoundaryLoop hole = test::make_loop(test::circle({0.5, 0.5}, 0.25, 64, /*cw=*/true), 5);
  hole.corner.assign(64, true);
  d.loops.push_back(hole);
  const Estimate e = estimate(d, test::constant_field(Metric2::from_sizes(0.02, 0.005, 0.3)));
  const double area = 1.0 - std::numbers::pi * 0.25 * 0.25;
  EXPECT_NEAR(e.area, area, 0.01);  // the hole's polygon
  EXPECT_NEAR(e.c2048, e.area / (0.02 * 0.005), 1e-6 * e.c2048);
}

// sqrt(det M) = 1 / h(x)^2 with h varying by 10 across the square: the samples stratified by
// area resolve it to a few per cent; the same offset gives the same value (deterministic).
TEST(MetricComplexity, VaryingMetricIsIntegrated) {
  const auto h = [](Vec2 p) { return 0.01 * (1.0 + 9.0 * p.x); };
  const Estimate e =
      estimate(Domain::unit_square(),
               std::make_shared<test::FnField>([h](Vec2 p) { return Metric2::isotropic(h(p)); }));
  // integral over x of 1 / (0.01 (1 + 9x))^2 = 1e4 / 9 (1 - 1/10)
  const double exact = 1e4 / 9.0 * 0.9;
  EXPECT_NEAR(e.c256, exact, 0.05 * exact);
  EXPECT_NEAR(e.c2048, exact, 0.02 * exact);
  EXPECT_EQ(e.c2048, e.c2048b);
}

}  // namespace
}  // namespace amesh
