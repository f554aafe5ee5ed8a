#include "amesh/metric/metric2.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

namespace amesh {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Metric2, FromSizesGivesSizesAlongDirections) {
  const double th = 0.3;
  Metric2 m = Metric2::from_sizes(0.2, 0.01, th);
  const Vec2 d1{std::cos(th), std::sin(th)};
  EXPECT_NEAR(m.length(d1 * 0.2), 1.0, 1e-12);
  EXPECT_NEAR(m.length(perp(d1) * 0.01), 1.0, 1e-12);
  EXPECT_NEAR(m.h_min(), 0.01, 1e-14);
  EXPECT_NEAR(m.h_max(), 0.2, 1e-12);
  EXPECT_NEAR(m.anisotropy(), 20.0, 1e-9);
  EXPECT_NEAR(m.det(), 1.0 / (0.04 * 1e-4), 1e-6);
}

TEST(Metric2, EigenOfExtremeAnisotropyKeepsSmallEigenvalue) {
  // anisotropy 1e6 rotated: lambda2 must not vanish by cancellation.
  Metric2 m = Metric2::from_sizes(1.0, 1e-6, 0.7);
  SymEigen e = m.eigen();
  EXPECT_NEAR(e.lambda1, 1e12, 1e12 * 1e-12);
  EXPECT_NEAR(e.lambda2, 1.0, 1e-3);
  EXPECT_TRUE(m.is_spd());
}

TEST(Metric2, LogExpRoundTrip) {
  Metric2 m = Metric2::from_sizes(0.5, 0.001, -1.1);
  Metric2 r = Metric2::exp(m.log());
  EXPECT_NEAR(r.m11() / m.m11(), 1.0, 1e-10);
  EXPECT_NEAR(r.m12() / m.m12(), 1.0, 1e-10);
  EXPECT_NEAR(r.m22() / m.m22(), 1.0, 1e-10);
}

// exp and log of a rotated diagonal tensor against the closed form R diag(f(l1), f(l2)) R^T, for
// eigenvalue gaps on both sides of the point where the off-diagonal switches from expm1 / log1p
// to a difference (gap 1/2), and at the extremes.
TEST(Metric2, ExpAndLogAccurateAcrossTheGapSwitch) {
  const double th = 0.37, c = std::cos(th), s = std::sin(th);
  const auto rotated = [&](double f1, double f2) {
    return Sym2{f1 * c * c + f2 * s * s, (f1 - f2) * c * s, f1 * s * s + f2 * c * c};
  };
  // (Tiny gaps only at l2 = 0: beside a large l2 the tensor's entries cannot represent them.
  // Gaps up to 15: anisotropy e^7.5 ~ 1800 in sizes, e^15 ~ 3e6 in the tensor.)
  for (double gap : {1e-12, 1e-6, 0.3, 0.499999, 0.5, 0.500001, 0.7, 2.0, 15.0}) {
    for (double l2 : {-20.0, 0.0, 13.0}) {
      if (gap < 0.1 && l2 != 0.0) continue;
      const double l1 = l2 + gap;
      const Metric2 e = Metric2::exp(rotated(l1, l2));
      // e^l1 - e^l2 from expm1: the reference off-diagonal without cancellation.
      const double e1 = std::exp(l1), e2 = std::exp(l2), d = e2 * std::expm1(gap);
      const Sym2 want{e1 * c * c + e2 * s * s, d * c * s, e1 * s * s + e2 * c * c};
      EXPECT_NEAR(e.m11() / want.a, 1.0, 1e-13) << "gap " << gap << " l2 " << l2;
      EXPECT_NEAR(e.m12() / want.b, 1.0, 1e-12) << "gap " << gap << " l2 " << l2;
      EXPECT_NEAR(e.m22() / want.c, 1.0, 1e-13) << "gap " << gap << " l2 " << l2;
      // And back: ln of the exact tensor gives the logs, the off-diagonal relative to the gap.
      const Sym2 g = Metric2::from_sym(want).log();
      const Sym2 lw = rotated(l1, l2);
      // (At gap 15 the small eigenvalue is 3e-7 of the large one: the tensor's rounding alone
      // moves its log by ~1e-11.)
      const double scale = std::max({std::abs(l1), std::abs(l2), 1.0});
      const double tol = gap > 5 ? 1e-10 : 1e-14;
      EXPECT_NEAR(g.a, lw.a, tol * scale) << "gap " << gap << " l2 " << l2;
      EXPECT_NEAR(g.b / lw.b, 1.0, gap < 1e-3 ? 1e-4 : 1e3 * tol) << "gap " << gap << " l2 " << l2;
      EXPECT_NEAR(g.c, lw.c, tol * scale) << "gap " << gap << " l2 " << l2;
    }
  }
}

TEST(Metric2, LogInterpolationOfCommutingMetricsIsGeometricMean) {
  Metric2 a = Metric2::from_sizes(0.1, 0.01, 0.4);
  Metric2 b = Metric2::from_sizes(0.4, 0.0025, 0.4);
  Metric2 m = log_interpolate({a, b}, {0.5, 0.5});
  // same eigenvectors: sizes are geometric means sqrt(0.1*0.4)=0.2 and sqrt(0.01*0.0025)=0.005.
  EXPECT_NEAR(m.h_max(), 0.2, 1e-12);
  EXPECT_NEAR(m.h_min(), 0.005, 1e-14);
  Metric2 q = log_interpolate(a, b, 0.25);
  EXPECT_NEAR(q.h_max(), 0.1 * std::pow(4.0, 0.25), 1e-12);
}

TEST(Metric2, LogInterpolationOfRotatedMetrics) {
  // Two metrics with sizes (h, h/10) rotated by 90 degrees: the midpoint is isotropic
  // with size h/sqrt(10) (log-Euclidean mean of diag(1, 100) and diag(100, 1) = 10 I).
  const double h = 0.1;
  Metric2 a = Metric2::from_sizes(h, h / 10, 0.0);
  Metric2 b = Metric2::from_sizes(h, h / 10, kPi / 2);
  Metric2 m = log_interpolate({a, b}, {0.5, 0.5});
  EXPECT_NEAR(m.anisotropy(), 1.0, 1e-9);
  EXPECT_NEAR(m.h_min(), h / std::sqrt(10.0), 1e-12);
}

TEST(Metric2, IntersectAxisAligned) {
  Metric2 a{100.0, 0.0, 1.0};
  Metric2 b{1.0, 0.0, 400.0};
  Metric2 m = intersect(a, b);
  EXPECT_NEAR(m.m11(), 100.0, 1e-9);
  EXPECT_NEAR(m.m12(), 0.0, 1e-9);
  EXPECT_NEAR(m.m22(), 400.0, 1e-9);
  // Commutes and is idempotent.
  Metric2 n = intersect(b, a);
  EXPECT_NEAR(n.m11(), 100.0, 1e-9);
  Metric2 s = intersect(a, a);
  EXPECT_NEAR(s.m11(), 100.0, 1e-9);
  EXPECT_NEAR(s.m22(), 1.0, 1e-9);
}

TEST(Metric2, IntersectRotated) {
  // Rotated copies of the axis-aligned case give the rotated answer.
  const double th = 0.6;
  Metric2 a = Metric2::from_sizes(0.1, 1.0, th);
  Metric2 b = Metric2::from_sizes(1.0, 0.05, th);
  Metric2 m = intersect(a, b);
  Metric2 expect = Metric2::from_sizes(0.1, 0.05, th);
  EXPECT_NEAR(m.m11(), expect.m11(), 1e-8);
  EXPECT_NEAR(m.m12(), expect.m12(), 1e-8);
  EXPECT_NEAR(m.m22(), expect.m22(), 1e-8);
  // Non-commuting: the result contains neither unit ball, so every direction is at least as
  // long as in each input.
  Metric2 c = Metric2::from_sizes(0.2, 0.01, 1.3);
  Metric2 r = intersect(a, c);
  for (int k = 0; k < 64; ++k) {
    const Vec2 u{std::cos(k * kPi / 64), std::sin(k * kPi / 64)};
    EXPECT_GE(r.length(u), a.length(u) * (1 - 1e-9));
    EXPECT_GE(r.length(u), c.length(u) * (1 - 1e-9));
  }
}

// intersect() against a reference by Eigen's solvers (C = A^-1/2 B A^-1/2, R = A^1/2 Q
// max(1, mu) Q^T A^1/2, in long double) on random pairs with sizes 1e-6..1 (anisotropy up to
// 1e6), compared by the metric lengths along 64 directions: the result's unit ball lies in both
// inputs' and is the largest such, either way round (the reference to 1e-5 relative; observed
// 3e-6 over 2000 pairs, the eigen_sym()-based version of before 7e-6), and a pair with nested
// balls gives the inner metric exactly (the fast path, a graded field's usual case).
TEST(Metric2, IntersectMatchesAReferenceUpToAnisotropy1e6) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0, 1);
  const auto random_metric = [&] {
    const double h1 = std::pow(10.0, -6 * u01(rng)), h2 = std::pow(10.0, -6 * u01(rng));
    return Metric2::from_sizes(h1, h2, kPi * u01(rng));
  };
  const auto reference = [](const Metric2& a, const Metric2& b) {  // in long double
    using M = Eigen::Matrix<long double, 2, 2>;
    Eigen::SelfAdjointEigenSolver<M> ea(a.matrix().cast<long double>());
    const M half = ea.operatorSqrt(), inv_half = ea.operatorInverseSqrt();
    const M c = inv_half * b.matrix().cast<long double>() * inv_half;
    Eigen::SelfAdjointEigenSolver<M> ec(0.5L * (c + c.transpose()));
    const Eigen::Matrix<long double, 2, 1> mu = ec.eigenvalues().cwiseMax(1.0L);
    const M r = half * ec.eigenvectors() * mu.asDiagonal() * ec.eigenvectors().transpose() * half;
    return Metric2::from_eigen(r.cast<double>());
  };
  double worst = 0;
  for (int pair = 0; pair < 500; ++pair) {
    const Metric2 a = random_metric(), b = random_metric();
    const Metric2 r = intersect(a, b), rb = intersect(b, a), ref = reference(a, b);
    for (int k = 0; k < 64; ++k) {
      const Vec2 u{std::cos(k * kPi / 64), std::sin(k * kPi / 64)};
      const double lr = r.length(u);
      ASSERT_GE(lr, std::max(a.length(u), b.length(u)) * (1 - 1e-9)) << pair << " " << k;
      worst = std::max(worst, std::abs(lr / ref.length(u) - 1));
      worst = std::max(worst, std::abs(rb.length(u) / ref.length(u) - 1));
    }
  }
  EXPECT_LT(worst, 1e-5);
  ::testing::Test::RecordProperty("worst_relative_length", std::to_string(worst));
  // Nested: b = 4 a, whose unit ball lies inside a's.
  const Metric2 a = Metric2::from_sizes(0.3, 1e-4, 0.4);
  const Metric2 b = Metric2::from_sym(a.sym() * 4.0);
  const Metric2 n1 = intersect(a, b), n2 = intersect(b, a);
  EXPECT_EQ(n1.m11(), b.m11());
  EXPECT_EQ(n1.m12(), b.m12());
  EXPECT_EQ(n1.m22(), b.m22());
  EXPECT_EQ(n2.m11(), b.m11());
  EXPECT_EQ(n2.m22(), b.m22());
}

TEST(Metric2, ValidateNamesTheProblem) {
  EXPECT_TRUE(Metric2(1, 0, 1).validate().ok());
  Status s = Metric2(1, 2, 1).validate("metric at vertex 7");
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("vertex 7"), std::string::npos);
  EXPECT_NE(s.message().find("positive definite"), std::string::npos);
  Status n = Metric2(NAN, 0, 1).validate();
  EXPECT_NE(n.message().find("non-finite"), std::string::npos);
}

TEST(Metric2, GeometricLawEdgeLength) {
  // Metric h(t) = h0 * r^t along e: exact length = integral |e|/h0 r^-t dt.
  const double h0 = 0.01, r = 8.0, L = 0.1;
  Vec2 e{L, 0};
  Metric2 m0 = Metric2::isotropic(h0), m1 = Metric2::isotropic(h0 * r);
  const double exact = L / h0 * (1 - 1 / r) / std::log(r);
  EXPECT_NEAR(edge_length_geometric(e, m0, m1), exact, 1e-12 * exact);
  EXPECT_NEAR(edge_length_geometric(e, m1, m0), exact, 1e-12 * exact);
  EXPECT_NEAR(edge_length_geometric(e, m0, m0), L / h0, 1e-12);
}

TEST(Metric2, ClipSizesAndAnisotropy) {
  Metric2 m = Metric2::from_sizes(10.0, 1e-6, 0.2).clipped(1e-4, 0.5, 100.0);
  EXPECT_NEAR(m.h_min(), 1e-4, 1e-12);
  EXPECT_NEAR(m.h_max(), 1e-2, 1e-9);
}

TEST(Metric2, ToMetricSpaceIsSquareRoot) {
  Metric2 m = Metric2::from_sizes(0.3, 0.02, 1.0);
  Vec2 u{0.1, -0.05};
  EXPECT_NEAR(norm(m.to_metric_space(u)), m.length(u), 1e-12);
}

}  // namespace
}  // namespace amesh
