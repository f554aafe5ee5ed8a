// The three interpolations of a metric between samples: each exact at the samples, and between
// them the law its name says (sizes linear, sizes geometric, tensor linear).
#include "amesh/metric/interpolation.h"

#include <array>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace amesh {
namespace {

constexpr MetricInterpolation kAll[] = {MetricInterpolation::kLinearSize,
                                        MetricInterpolation::kLogEuclidean,
                                        MetricInterpolation::kLinearMetric};

Metric2 mix(MetricInterpolation mode, const Metric2& a, const Metric2& b, double t) {
  return from_interpolated(mode, to_interpolated(mode, a) * (1 - t) + to_interpolated(mode, b) * t);
}

TEST(MetricInterpolation, NamesRoundTripAndUnknownNamesAreRefused) {
  for (MetricInterpolation m : kAll) {
    auto back = parse_metric_interpolation(to_string(m));
    ASSERT_TRUE(back) << to_string(m);
    EXPECT_EQ(*back, m);
  }
  auto bad = parse_metric_interpolation("cubic");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("linear-size"), std::string::npos);
}

TEST(MetricInterpolation, EveryModeIsExactAtTheSamples) {
  const Metric2 samples[] = {Metric2::isotropic(1e-5), Metric2::from_sizes(0.3, 1e-4, 0.7),
                             Metric2(4.0, -1.0, 1.0), Metric2::from_sizes(2e3, 1e-3, -1.2)};
  for (MetricInterpolation mode : kAll) {
    for (const Metric2& m : samples) {
      const Metric2 back = from_interpolated(mode, to_interpolated(mode, m));
      // The size tensor holds the fine size as a small part of large entries: relative
      // accuracy ~ anisotropy x machine epsilon (2e6 x 2e-16 for the last sample).
      const double s = (std::abs(m.m11()) + std::abs(m.m22())) * 1e-14 * m.anisotropy();
      EXPECT_NEAR(back.m11(), m.m11(), s) << to_string(mode);
      EXPECT_NEAR(back.m12(), m.m12(), s) << to_string(mode);
      EXPECT_NEAR(back.m22(), m.m22(), s) << to_string(mode);
    }
  }
}

TEST(MetricInterpolation, LinearSizeMakesCoaxialSizesLinear) {
  // Sizes (0.1, 1e-4) and (0.02, 0.01) along the same axes at 30 degrees: each size linear in t.
  const double th = std::numbers::pi / 6;
  const Metric2 a = Metric2::from_sizes(0.1, 1e-4, th), b = Metric2::from_sizes(0.02, 0.01, th);
  for (double t : {0.0, 0.25, 0.5, 0.9}) {
    const Metric2 m = mix(MetricInterpolation::kLinearSize, a, b, t);
    const double h_long = (1 - t) * 0.1 + t * 0.02, h_short = (1 - t) * 1e-4 + t * 0.01;
    EXPECT_NEAR(m.h_max(), h_long, 1e-10 * h_long) << t;
    EXPECT_NEAR(m.h_min(), h_short, 1e-10 * h_long) << t;
    const Vec2 along{std::cos(th), std::sin(th)};
    EXPECT_NEAR(m.length(along * h_long), 1.0, 1e-9) << t;  // h_long lies along theta
  }
}

TEST(MetricInterpolation, AFineSampleSpreadsLeastUnderLinearSize) {
  // One sample 1000 times finer than the other: at t = 0.9, near the coarse one, the sizes are
  // 0.09 (linear), 0.05 (geometric) and 3e-4 (tensor-linear): log-Euclidean keeps the fine
  // sample's cell fine far from it, and the tensor-linear law even more.
  const Metric2 fine = Metric2::isotropic(1e-4), coarse = Metric2::isotropic(0.1);
  const double t = 0.9;
  const double ls = mix(MetricInterpolation::kLinearSize, fine, coarse, t).h_min();
  const double le = mix(MetricInterpolation::kLogEuclidean, fine, coarse, t).h_min();
  const double lm = mix(MetricInterpolation::kLinearMetric, fine, coarse, t).h_min();
  EXPECT_NEAR(ls, 0.1 * 1e-4 + 0.9 * 0.1, 1e-12);
  EXPECT_NEAR(le, std::pow(1e-4, 0.1) * std::pow(0.1, 0.9), 1e-12);
  EXPECT_NEAR(lm, 1.0 / std::sqrt(0.1 / 1e-8 + 0.9 / 1e-2), 1e-12);
  EXPECT_GT(ls, le);
  EXPECT_GT(le, lm);
}

TEST(MetricInterpolation, LinearSizeOfCrossedLayersIsIsotropicAndCoarse) {
  // (h, h/10) at 0 and 90 degrees: the mean of the size tensors is isotropic 0.55 h.
  const double h = 0.1;
  const Metric2 m = mix(MetricInterpolation::kLinearSize, Metric2::from_sizes(h, h / 10, 0.0),
                        Metric2::from_sizes(h, h / 10, std::numbers::pi / 2), 0.5);
  EXPECT_NEAR(m.anisotropy(), 1.0, 1e-9);
  EXPECT_NEAR(m.h_min(), 0.55 * h, 1e-12);
}

}  // namespace
}  // namespace amesh
