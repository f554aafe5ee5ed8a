#include "amesh/metric/metric2.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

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
