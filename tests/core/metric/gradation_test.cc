#include "amesh/metric/gradation.h"

#include <chrono>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "amesh/metric/analytic_field.h"
#include "test_meshes.h"

namespace amesh {
namespace {

// Every edge pq: M_q >= eta_p M_p with eta_p = (1 + l_Mp(pq) ln ratio)^-2, within tol.
double worst_violation(const Mesh& m, const std::vector<Metric2>& metrics, double ratio) {
  double worst = 0.0;
  auto check = [&](Index p, Index q) {
    const Metric2& mp = metrics[p];
    const double s = 1.0 / (1.0 + mp.length(m.xy[q] - m.xy[p]) * std::log(ratio));
    const Metric2 grown{mp.m11() * s * s, mp.m12() * s * s, mp.m22() * s * s};
    worst = std::max(worst, max_generalized_eigenvalue(grown, metrics[q]) - 1.0);
  };
  for (const auto& t : m.tri) {
    for (int j = 0; j < 3; ++j) {
      check(t[j], t[(j + 1) % 3]);
      check(t[(j + 1) % 3], t[j]);
    }
  }
  return worst;
}

TEST(MaxGeneralizedEigenvalue, ClosedForm) {
  EXPECT_NEAR(max_generalized_eigenvalue(Metric2(4, 0, 1), Metric2(1, 0, 1)), 4.0, 1e-14);
  EXPECT_NEAR(max_generalized_eigenvalue(Metric2(1, 0, 1), Metric2(4, 0, 0.5)), 2.0, 1e-14);
  const Metric2 a = Metric2::from_sizes(0.1, 0.001, 0.4);
  EXPECT_NEAR(max_generalized_eigenvalue(a, a), 1.0, 1e-9);
  EXPECT_NEAR(max_generalized_eigenvalue(a.scaled_lengths(2.0), a), 4.0, 4e-9);
}

TEST(Gradation, IsotropicJumpGrowsLinearlyAway) {
  // Size 0.005 for x < 0.5, 0.1 beyond, on a 20 x 20 grid (edges 0.05 along x). Along an x-chain
  // h_{k+1} = h_k (1 + (0.05 / h_k) ln r) = h_k + 0.05 ln r: linear growth from the jump.
  const int n = 20;
  const Mesh m = unit_square_grid(n);
  std::vector<Metric2> metrics;
  for (Vec2 p : m.xy) metrics.push_back(Metric2::isotropic(p.x < 0.5 - 1e-9 ? 0.005 : 0.1));
  const std::vector<Metric2> before = metrics;
  const double ratio = 1.3;
  EXPECT_GT(worst_violation(m, metrics, ratio), 1.0);  // there is a jump to grade
  GradationOptions opt;
  opt.ratio = ratio;
  auto stats = apply_gradation(m, metrics, opt);
  ASSERT_TRUE(stats) << stats.status().to_string();
  EXPECT_TRUE(stats->converged);
  EXPECT_GT(stats->updates, 0);
  EXPECT_LE(worst_violation(m, metrics, ratio), 2e-3);
  for (std::size_t v = 0; v < m.xy.size(); ++v) {
    // metrics only grow: the old one is below the new one
    EXPECT_LE(max_generalized_eigenvalue(before[v], metrics[v]), 1.0 + 1e-9) << v;
    const double x = m.xy[v].x;
    const double expected =
        x < 0.5 - 1e-9
            ? 0.005
            : std::min(0.1, 0.005 + (std::round((x - 0.45) / 0.05)) * 0.05 * std::log(ratio));
    EXPECT_NEAR(metrics[v].h_max(), expected, 1e-3 * expected) << "x = " << x;
    EXPECT_NEAR(metrics[v].anisotropy(), 1.0, 1e-6);
  }
}

TEST(Gradation, AnisotropicStripSatisfiesTheBound) {
  // A thin anisotropic strip (sizes 0.2 x 0.001 along 30 degrees) near y = 0.5 on a perturbed grid.
  const Mesh m = testing::perturbed_grid(30, 0.2);
  std::vector<Metric2> metrics;
  for (Vec2 p : m.xy) {
    metrics.push_back(std::abs(p.y - 0.5) < 0.04 ? Metric2::from_sizes(0.2, 0.001, 0.5236)
                                                 : Metric2::isotropic(0.2));
  }
  for (double ratio : {1.1, 1.3, 2.0}) {
    std::vector<Metric2> g = metrics;
    ASSERT_TRUE(apply_gradation(m, g, ratio).ok());
    EXPECT_LE(worst_violation(m, g, ratio), 2e-3) << ratio;
    EXPECT_GT(worst_violation(m, metrics, ratio), 1.0);
    // the strip is finer than anything grown into it, so it is left exactly as it was
    for (std::size_t v = 0; v < m.xy.size(); ++v) {
      if (std::abs(m.xy[v].y - 0.5) < 0.04) {
        EXPECT_EQ(g[v], metrics[v]) << v;
      }
    }
  }
}

TEST(Gradation, ChiBackgroundTerminatesQuickly) {
  const Mesh m = unit_square_grid(100);
  auto field = make_analytic_field("chi");
  ASSERT_TRUE(field);
  std::vector<Metric2> metrics;
  for (Vec2 p : m.xy) metrics.push_back((*field)->at(p));
  GradationOptions opt;
  const auto t0 = std::chrono::steady_clock::now();
  auto stats = apply_gradation(m, metrics, opt);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(stats);
  EXPECT_TRUE(stats->converged);
  EXPECT_LE(worst_violation(m, metrics, opt.ratio), 2e-3);
  RecordProperty("seconds", std::to_string(s));
  RecordProperty("visits", std::to_string(stats->visits));
  std::printf("chi 101x101 gradation: %.3f s, %lld visits, %lld updates\n", s,
              static_cast<long long>(stats->visits), static_cast<long long>(stats->updates));
}

TEST(Gradation, MaxPassesBoundsTheWork) {
  const Mesh m = unit_square_grid(30);
  std::vector<Metric2> metrics(m.xy.size(), Metric2::isotropic(0.5));
  metrics[0] = Metric2::isotropic(1e-5);
  GradationOptions opt;
  opt.max_passes = 1;
  auto stats = apply_gradation(m, metrics, opt);
  ASSERT_TRUE(stats);
  EXPECT_LE(stats->visits, static_cast<std::int64_t>(m.xy.size()));
}

TEST(Gradation, BadInputsAreInvalidArgument) {
  const Mesh m = unit_square_grid(3);
  std::vector<Metric2> metrics(m.xy.size(), Metric2::isotropic(0.1));
  for (double r : {1.0, 0.5, -2.0, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    const Status s = apply_gradation(m, metrics, r);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << r;
    EXPECT_NE(s.message().find("ratio"), std::string::npos) << s.message();
  }
  std::vector<Metric2> short_m(metrics.begin(), metrics.end() - 1);
  EXPECT_EQ(apply_gradation(m, short_m, 1.3).code(), StatusCode::kInvalidArgument);
  std::vector<Metric2> bad = metrics;
  bad[6] = Metric2(1.0, 2.0, 1.0);
  const Status s = apply_gradation(m, bad, 1.3);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("vertex 6"), std::string::npos) << s.message();
  EXPECT_EQ(bad[0], metrics[0]);  // nothing was touched
  Mesh broken = m;
  broken.tri[2][0] = -4;
  const Status si = apply_gradation(broken, metrics, 1.3);
  EXPECT_NE(si.message().find("triangle 2"), std::string::npos) << si.message();
}

}  // namespace
}  // namespace amesh
