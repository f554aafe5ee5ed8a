#include "amesh/metric/bend_limit.h"

#include <gtest/gtest.h>

#include "gen_test_util.h"

#include <cmath>
#include <functional>
#include <memory>

namespace amesh {
namespace {

using Fn = test::FnField;

// Size hn along the unit vector n, ht across it.
Metric2 aniso(Vec2 n, double hn, double ht) {
  return Metric2::from_sizes(hn, ht, std::atan2(n.y, n.x));
}

// Fine size h1 along the radius from the origin, long size h2 along the circles.
std::shared_ptr<MetricField> rings(double h1, double h2) {
  return std::make_shared<Fn>([=](Vec2 p) {
    const double r = std::hypot(p.x, p.y);
    return aniso({p.x / r, p.y / r}, h1, h2);
  });
}

double h2_of(const Metric2& m) { return 1 / std::sqrt(eigen_sym(m.sym()).lambda2); }

TEST(BendLimit, RateOfCircularLayersIsTheCurvature) {
  auto f = rings(5e-4, 0.05);
  for (double r : {0.3, 0.75, 2.0}) {
    const Vec2 p{r * std::cos(0.7), r * std::sin(0.7)};
    LocateHint h;
    EXPECT_NEAR(bend_rate(*f, p, f->at(p), h), 1 / r, 0.02 / r) << r;
  }
}

TEST(BendLimit, CapIsTheSquareRootOfRadiusTimesFineSize) {
  const double h1 = 5e-4, h2 = 0.05, R = 0.75;
  auto f = rings(h1, h2);
  const Vec2 p{R, 0};
  LocateHint h;
  const Metric2 m = f->at(p);
  double factor = 0;
  const Metric2 c = bend_cap(m, bend_rate(*f, p, m, h), &factor);
  const double want = kBendC * std::sqrt(R * h1);  // 0.034 < 0.05
  EXPECT_NEAR(h2_of(c), want, 0.01 * want);
  EXPECT_NEAR(factor, want / h2, 0.01);
  // The fine size and the directions stay.
  const SymEigen a = eigen_sym(m.sym()), b = eigen_sym(c.sym());
  EXPECT_NEAR(b.lambda1, a.lambda1, 1e-9 * a.lambda1);
  EXPECT_NEAR(std::abs(dot(a.v1, b.v1)), 1.0, 1e-12);
}

TEST(BendLimit, MetricsWithinTheCapAreUnchanged) {
  // The circle case's core (h1 = 0.002, h2 = 0.05, R = 0.75): kBendC sqrt(R h1) = 0.068.
  auto f = rings(2e-3, 0.05);
  const Vec2 p{0.75 * std::cos(0.3), 0.75 * std::sin(0.3)};
  LocateHint h;
  const Metric2 m = f->at(p);
  double factor = 0;
  const Metric2 c = bend_cap(m, bend_rate(*f, p, m, h), &factor);
  EXPECT_EQ(factor, 1.0);
  EXPECT_EQ(c.m11(), m.m11());
  EXPECT_EQ(c.m12(), m.m12());
  EXPECT_EQ(c.m22(), m.m22());
  bool near = true;
  (void)bend_cap(m, 1 / 0.75 * 0.2, nullptr, &near);
  EXPECT_FALSE(near);
}

TEST(BendLimit, StraightLayersAndIsotropicMetricsHaveNoRate) {
  auto straight = std::make_shared<Fn>([](Vec2 p) {
    return aniso(normalized(Vec2{-0.4, 1.0}), 1e-4 + std::abs(p.y - 0.4 * p.x), 0.1);
  });
  auto iso = std::make_shared<Fn>([](Vec2 p) { return Metric2::isotropic(0.01 + p.x); });
  for (Vec2 p : {Vec2{0.2, 0.3}, Vec2{0.7, 0.5}}) {
    LocateHint h;
    EXPECT_EQ(bend_rate(*straight, p, straight->at(p), h), 0.0);
    EXPECT_EQ(bend_rate(*iso, p, iso->at(p), h), 0.0);
  }
}

// Two straight layers crossing at 60 degrees: the fine direction turns where one takes over from
// the other, at one side of a point only. Not a bend: no cap (with the sides' turns not compared,
// 214 of these 1681 points were capped).
TEST(BendLimit, CrossingLayersAreNotABend) {
  auto f = std::make_shared<Fn>([](Vec2 p) {
    const auto layer = [](double d) {
      return 1e-3 + 0.1 * (1 - std::exp(-(d / 0.01) * (d / 0.01)));
    };
    const Vec2 n{0.5, 0.8660254037844386};
    return intersect(aniso({0, 1}, layer(p.y - 0.5), 0.1),
                     aniso(n, layer(dot(p - Vec2{0.5, 0.5}, n)), 0.1));
  });
  int capped = 0;
  for (int i = 0; i < 41; ++i)
    for (int j = 0; j < 41; ++j) {
      const Vec2 p{0.46 + 0.002 * i, 0.46 + 0.002 * j};
      LocateHint h;
      double factor = 1;
      const Metric2 m = f->at(p);
      (void)bend_cap(m, bend_rate(*f, p, m, h), &factor);
      capped += factor < 0.9 ? 1 : 0;
    }
  EXPECT_EQ(capped, 0);
}

TEST(BendLimit, NeverBelowTheFineSize) {
  const Metric2 m = aniso({1, 0}, 1e-3, 0.1);
  const Metric2 c = bend_cap(m, 1e6);
  EXPECT_NEAR(h2_of(c), 1e-3, 1e-9);
  EXPECT_EQ(bend_cap(m, 0.0).m22(), m.m22());
}

TEST(BendLimit, FieldCapsEachTensor) {
  auto base = rings(5e-4, 0.05);
  const BendLimitedField f(base);
  EXPECT_NEAR(h2_of(f.at(Vec2{0.75, 0})), kBendC * std::sqrt(0.75 * 5e-4), 1e-3);
  EXPECT_NEAR(h2_of(f.at(Vec2{0.0, 3.0})), 0.05, 1e-9);  // R = 3: cap 0.067
}

}  // namespace
}  // namespace amesh
