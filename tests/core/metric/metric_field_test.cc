#include "amesh/metric/metric_field.h"

#include <cmath>

#include <gtest/gtest.h>

#include "amesh/metric/analytic_field.h"

namespace amesh {
namespace {

TEST(GaussLegendre, WeightsSumToOneAndNodesAreInside) {
  for (int n = 1; n <= 16; ++n) {
    const GaussRule r = gauss_legendre_01(n);
    ASSERT_EQ(r.n, n);
    double s = 0;
    for (int i = 0; i < n; ++i) {
      EXPECT_GT(r.t[i], 0.0);
      EXPECT_LT(r.t[i], 1.0);
      if (i > 0) {
        EXPECT_GT(r.t[i], r.t[i - 1]);
      }
      EXPECT_GT(r.w[i], 0.0);
      EXPECT_NEAR(r.t[i] + r.t[n - 1 - i], 1.0, 1e-15);
      s += r.w[i];
    }
    EXPECT_NEAR(s, 1.0, 1e-15) << n;
  }
}

TEST(GaussLegendre, ExactForPolynomialsOfDegree2nMinus1) {
  for (int n = 1; n <= 16; ++n) {
    const GaussRule r = gauss_legendre_01(n);
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double q = 0;
      for (int i = 0; i < n; ++i) q += r.w[i] * std::pow(r.t[i], k);
      EXPECT_NEAR(q, 1.0 / (k + 1), 2e-15) << "n=" << n << " degree " << k;
    }
    // and not for degree 2n (the rule is Gauss, not something higher)
    double q = 0;
    for (int i = 0; i < n; ++i) q += r.w[i] * std::pow(r.t[i], 2 * n);
    EXPECT_GT(std::abs(q - 1.0 / (2 * n + 1)), 1e-17) << n;
  }
}

TEST(GaussLegendre, OutOfRangeIsEmpty) {
  EXPECT_EQ(gauss_legendre_01(0).n, 0);
  EXPECT_EQ(gauss_legendre_01(17).n, 0);
  EXPECT_EQ(gauss_legendre_01(-3).t, nullptr);
}

// M(p) = exp(-2 k.p) M0: sizes grow geometrically along k, so the metric length follows a
// geometric law along any segment and eq. 6 is exact:
//   l(p, q) = |e|_M0 exp(-k.p) (1 - exp(-k.e)) / (k.e).
class GeometricField final : public MetricField {
 public:
  GeometricField(Metric2 m0, Vec2 k) : m0_(m0), k_(k) {}
  Metric2 at(Vec2 p, LocateHint&) const override {
    const double s = std::exp(-2.0 * dot(k_, p));
    return {m0_.m11() * s, m0_.m12() * s, m0_.m22() * s};
  }
  using MetricField::at;
  std::string describe() const override { return "geometric"; }
  double exact(Vec2 p, Vec2 q) const {
    const Vec2 e = q - p;
    const double ke = dot(k_, e);
    const double l0 = m0_.length(e) * std::exp(-dot(k_, p));
    return std::abs(ke) < 1e-14 ? l0 : l0 * (-std::expm1(-ke)) / ke;
  }

 private:
  Metric2 m0_;
  Vec2 k_;
};

TEST(EdgeLength, GeometricLawQuadratureAndEq6AgreeWithClosedForm) {
  // Isotropic h(x) = h0 r^x (the isotropic_ramp field): l = |e| r^-px (1 - r^-ex) / (h0 ex ln r).
  const double h0 = 0.01, r = 10.0;
  auto ramp = make_analytic_field("isotropic_ramp", {{"h0", h0}, {"growth", r}});
  ASSERT_TRUE(ramp);
  const Vec2 segs[][2] = {{{0.0, 0.0}, {1.0, 0.0}},    {{0.1, 0.2}, {0.9, 0.7}},
                          {{0.8, 0.3}, {0.05, 0.35}},  {{0.4, 0.0}, {0.4, 1.0}},
                          {{0.3, 0.3}, {0.3001, 0.3}}, {{0.0, 0.5}, {0.7, 0.5}}};
  for (const auto& s : segs) {
    const Vec2 p = s[0], q = s[1], e = q - p;
    const double exact =
        std::abs(e.x) < 1e-15
            ? norm(e) / (h0 * std::pow(r, p.x))
            : norm(e) * std::pow(r, -p.x) * (1 - std::pow(r, -e.x)) / (h0 * e.x * std::log(r));
    LocateHint hint;
    const double quad = edge_length(**ramp, p, q, hint, 16);
    const double eq6 = edge_length_geometric(e, (*ramp)->at(p), (*ramp)->at(q));
    EXPECT_NEAR(quad, exact, 1e-9 * exact) << p.x << "," << p.y;
    EXPECT_NEAR(eq6, exact, 1e-9 * exact) << p.x << "," << p.y;
    // 8 points (the DESIGN.md §4 default) is already accurate to ~1e-12 here.
    EXPECT_NEAR(edge_length(**ramp, p, q, hint), exact, 1e-9 * exact);
  }
  // Anisotropic, rotated, with a strong variation (a factor e^4 in sizes along the edge).
  GeometricField g(Metric2::from_sizes(0.05, 0.001, 0.6), {3.0, -2.5});
  const Vec2 p{0.1, 0.9}, q{0.8, 0.2};
  LocateHint hint;
  const double exact = g.exact(p, q);
  EXPECT_NEAR(edge_length(g, p, q, hint, 16), exact, 1e-9 * exact);
  EXPECT_NEAR(edge_length_geometric(q - p, g.at(p), g.at(q)), exact, 1e-9 * exact);
  // Too few points are visibly wrong: the test can fail.
  EXPECT_GT(std::abs(edge_length(g, p, q, hint, 1) - exact), 1e-3 * exact);
}

TEST(EdgeLength, ConstantMetricIsExactWithOnePoint) {
  auto u = make_analytic_field("uniform", {{"h", 0.25}});
  ASSERT_TRUE(u);
  LocateHint hint;
  EXPECT_NEAR(edge_length(**u, {0, 0}, {0.3, 0.4}, hint, 1), 2.0, 1e-15);
  EXPECT_NEAR(edge_length(**u, {0, 0}, {0.3, 0.4}, hint, 99), 2.0, 1e-14);  // clamped to 16
  EXPECT_EQ(edge_length(**u, {0.2, 0.2}, {0.2, 0.2}, hint), 0.0);
}

// A metric with one narrow spike: isotropic h = 0.1, and h = 1e-3 within `half` of x = x0.
class SpikeField final : public MetricField {
 public:
  SpikeField(double x0, double half) : x0_(x0), half_(half) {}
  Metric2 at(Vec2 p, LocateHint&) const override {
    return Metric2::isotropic(std::abs(p.x - x0_) < half_ ? 1e-3 : 0.1);
  }
  using MetricField::at;
  std::string describe() const override { return "spike"; }

 private:
  double x0_, half_;
};

TEST(EdgeLengthSplit, ConstantMetricSplitsAtTheFraction) {
  auto u = make_analytic_field("uniform", {{"h", 0.25}});
  ASSERT_TRUE(u);
  LocateHint hint;
  for (double f : {0.0, 0.1, 0.25, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(edge_length_split(**u, {0, 0}, {0.3, 0.4}, hint, f), f, 1e-14) << f;
  }
  // A zero-length edge has no measure to split.
  EXPECT_EQ(edge_length_split(**u, {0.2, 0.2}, {0.2, 0.2}, hint, 0.3), 0.5);
}

TEST(EdgeLengthSplit, LandsInTheCellOfTheNodeThatHoldsAFineZone) {
  // On [0, 1] x {0}, a spike far narrower than the node spacing around the 8-point rule's
  // third node: that node carries ~99% of the measure, so half of it is reached in its cell
  // (the weights' cumulative sums bound the cells), not at the edge's middle.
  const GaussRule rule = gauss_legendre_01(8);
  const double x0 = rule.t[2];
  SpikeField f(x0, 1e-4);
  LocateHint hint;
  const double t = edge_length_split(f, {0, 0}, {1, 0}, hint, 0.5);
  const double cell0 = rule.w[0] + rule.w[1], cell1 = cell0 + rule.w[2];
  EXPECT_GT(t, cell0);
  EXPECT_LT(t, cell1);
  EXPECT_NEAR(t, 0.5 * (cell0 + cell1), 0.05 * rule.w[2]);
  // The same zone between two nodes is invisible to the rule: an even split.
  SpikeField g(0.5 * (rule.t[2] + rule.t[3]), 1e-4);
  EXPECT_NEAR(edge_length_split(g, {0, 0}, {1, 0}, hint, 0.5), 0.5, 1e-12);
}

}  // namespace
}  // namespace amesh
