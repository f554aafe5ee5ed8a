// Point placement along the metric eigenvectors (gen::place_point, DESIGN.md §2.1).
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "amesh/generate/placement.h"
#include "gen_test_util.h"

namespace amesh {
namespace {

constexpr double kPi = std::numbers::pi;

Vec2 at_angle(double deg) { return {std::cos(deg * kPi / 180), std::sin(deg * kPi / 180)}; }

struct Placed {
  gen::PlacedPoint pl;
  double step_len;  // metric length of p - s under the constant metric
};

Placed place_constant(const Metric2& m, Vec2 n, bool aligned = true, double target = 1.0) {
  test::Ctx c(test::constant_field(m));
  LocateHint h;
  const Vec2 s{0.3, 0.7};
  Placed r{gen::place_point(c.ctx, s, m, h, n, target, aligned), 0};
  r.step_len = m.length(r.pl.p - s);
  return r;
}

void expect_vec(Vec2 got, Vec2 want, double tol, const std::string& what) {
  EXPECT_NEAR(got.x, want.x, tol) << what;
  EXPECT_NEAR(got.y, want.y, tol) << what;
}

// M = from_sizes(0.1, 0.01, theta): size 0.1 along u = (cos theta, sin theta), 0.01 along
// w = perp(u). The metric cosine of d with n is <d, n>_M / (|d|_M |n|_M), so among +-u, +-w the
// winner maximises |u.n| / 0.1 versus |w.n| / 0.01 (the small-size direction is favoured 10:1).
struct HandCase {
  double theta_deg, n_deg;
  double dir_deg;  // expected direction
  double step;     // expected physical step (the size along it)
};

TEST(Placement, DirectionIsTheEigenvectorNearestTheNormalInTheMetric) {
  const HandCase cases[] = {
      // theta 0, n at 3 deg: |u.n|/0.1 = 9.99 > |w.n|/0.01 = 5.23 -> +u.
      {0, 3, 0, 0.1},
      // n at 10 deg: 9.85 < 17.4 -> +w (90 deg), although n is 10 deg from u physically.
      {0, 10, 90, 0.01},
      // theta 45, n = +x: u gives 7.07, w = (-0.71, 0.71) gives 70.7 -> -w (at -45 deg).
      {45, 0, -45, 0.01},
      // theta 90, n = -y: u = +y gives 10, w = -x gives 0 -> -u.
      {90, -90, -90, 0.1},
      // theta 30, n at 32: cos 2 / 0.1 = 9.99 > sin 2 / 0.01 = 3.49 -> +u.
      {30, 32, 30, 0.1},
      // theta 30, n at 217: |cos 187| / 0.1 = 9.93 < |cos 97| / 0.01 = 12.2 -> -w (300 deg).
      {30, 217, 300, 0.01},
  };
  for (const HandCase& hc : cases) {
    const std::string what =
        "theta " + std::to_string(hc.theta_deg) + " n " + std::to_string(hc.n_deg);
    const Metric2 m = Metric2::from_sizes(0.1, 0.01, hc.theta_deg * kPi / 180);
    const Placed r = place_constant(m, at_angle(hc.n_deg));
    expect_vec(r.pl.dir, at_angle(hc.dir_deg), 1e-12, what);
    EXPECT_NEAR(r.step_len, 1.0, 1e-9) << what;
    expect_vec(r.pl.p, Vec2{0.3, 0.7} + at_angle(hc.dir_deg) * hc.step, 1e-12, what);
  }
}

TEST(Placement, DirectionMatchesTheMetricAngleRuleOnRandomCases) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u01(0, 1);
  int checked = 0;
  while (checked < 300) {
    const double h1 = 0.01 + u01(rng), h2 = h1 * (1.5 + 20 * u01(rng));  // anisotropy >= 1.5
    const double theta = kPi * u01(rng);
    const Vec2 n = at_angle(360 * u01(rng));
    const Vec2 u{std::cos(theta), std::sin(theta)}, w = perp(u);
    const double su = dot(u, n) / h1, sw = dot(w, n) / h2;  // ~ metric cosines (common factor)
    if (std::abs(std::abs(su) - std::abs(sw)) < 1e-3 * (std::abs(su) + std::abs(sw))) continue;
    ++checked;
    const Vec2 want =
        std::abs(su) > std::abs(sw) ? u * (su > 0 ? 1.0 : -1.0) : w * (sw > 0 ? 1.0 : -1.0);
    const Placed r = place_constant(Metric2::from_sizes(h1, h2, theta), n);
    expect_vec(r.pl.dir, want, 1e-9, "case " + std::to_string(checked));
    EXPECT_NEAR(r.step_len, 1.0, 1e-9);
    EXPECT_NEAR(norm(r.pl.p - Vec2{0.3, 0.7}), std::abs(su) > std::abs(sw) ? h1 : h2,
                1e-12 * (h1 + h2));
  }
}

TEST(Placement, IsotropicOrNotAlignedKeepsTheNormal) {
  // Isotropic: the normal itself, at distance h.
  {
    const Vec2 n = at_angle(37);
    const Placed r = place_constant(Metric2::isotropic(0.05), n);
    expect_vec(r.pl.dir, n, 1e-15, "isotropic");
    EXPECT_NEAR(r.step_len, 1.0, 1e-9);
    EXPECT_NEAR(norm(r.pl.p - Vec2{0.3, 0.7}), 0.05, 1e-12);
  }
  // aligned = false: d = n whatever the anisotropy; step 1 / |n|_M. theta 0, n at 10 deg:
  // |n|_M = sqrt(cos^2 10 / 0.01 + sin^2 10 / 1e-4) = 19.96 -> t = 0.0501.
  {
    const Vec2 n = at_angle(10);
    const Metric2 m = Metric2::from_sizes(0.1, 0.01, 0);
    const Placed r = place_constant(m, n, /*aligned=*/false);
    expect_vec(r.pl.dir, n, 1e-15, "not aligned");
    EXPECT_NEAR(r.step_len, 1.0, 1e-9);
    const double t = 1 / std::sqrt(std::pow(std::cos(kPi / 18), 2) / 0.01 +
                                   std::pow(std::sin(kPi / 18), 2) / 1e-4);
    EXPECT_NEAR(norm(r.pl.p - Vec2{0.3, 0.7}), t, 1e-12);
    EXPECT_NEAR(t, 0.0501, 1e-4);
  }
  // Advancing-front height: target sqrt(3)/2.
  {
    const Placed r = place_constant(Metric2::from_sizes(0.1, 0.01, 0.4), at_angle(100), true,
                                    std::sqrt(3.0) / 2);
    EXPECT_NEAR(r.step_len, std::sqrt(3.0) / 2, 1e-9);
  }
}

// A wall along x crossing a layer whose fine direction (size 0.0002) is 8 degrees from x and
// whose long size is 0.02: the eigenvector nearest the wall's normal (0, 1) in the metric is the
// fine one (cosine weight sin 8 / 0.0002 = 696 against cos 8 / 0.02 = 50), whose step runs
// nearly along the wall in the metric (the wall's direction is within 0.1 degree of it there):
// a point 0.14 h1 off the wall. The second pass (other = true) steps along the long direction.
TEST(Placement, WallPassStepsAlongTheOtherEigenvectorWhereTheFirstRunsAlongTheWall) {
  const double th = 8 * kPi / 180;
  const Metric2 m = Metric2::from_sizes(0.0002, 0.02, th);  // 0.0002 along (cos 8, sin 8)
  const Vec2 n{0, 1};
  test::Ctx c(test::constant_field(m));
  const Vec2 s{0.3, 0.7};
  LocateHint h1, h2;
  const gen::PlacedPoint first = gen::place_point(c.ctx, s, m, h1, n, 1.0, true);
  const gen::PlacedPoint second = gen::place_point(c.ctx, s, m, h2, n, 1.0, true, true);
  expect_vec(first.dir, at_angle(8), 1e-12, "first pass: the fine eigenvector");
  expect_vec(second.dir, at_angle(98), 1e-12, "second pass: the long one");
  EXPECT_NEAR(m.length(second.p - s), 1.0, 1e-9);
  EXPECT_GT(second.p.y - s.y, 0.019);  // away from the wall by about the long size
  EXPECT_LT(first.p.y - s.y, 0.0001);
  // A normal along the fine direction (a front along the layer): the same either way.
  const Vec2 along = at_angle(8);
  LocateHint h3, h4;
  const gen::PlacedPoint a = gen::place_point(c.ctx, s, m, h3, along, 1.0, true);
  const gen::PlacedPoint b = gen::place_point(c.ctx, s, m, h4, along, 1.0, true, true);
  EXPECT_EQ(a.p.x, b.p.x);
  EXPECT_EQ(a.p.y, b.p.y);
}

// Coarse isotropic size 0.1 except in the band lo <= x <= lo + 0.01, where the size is 0.001:
// a feature narrower than the coarse step. A step along +x from x = 0 of length 0.1 would
// jump over it.
double band_length(double lo, double x) {  // exact metric length of [0, x] along x
  const double hi = lo + 0.01;
  const double in = std::max(0.0, std::min(x, hi) - lo);
  return (x - in) / 0.1 + in / 0.001;
}

// A fixed number of quadrature samples along the step cannot see a band narrower than their
// spacing, and the step is cut by linear interpolation inside the sub-interval where the
// length crosses 1. Observed metric lengths of the step for the bands at 0.02 .. 0.08:
//   8 samples (kSub = 4, 1fa6e6a):  10.9 (jumped), 0.26, 0.26, 1.49, 0.51, 10.9 (jumped), 0.75
//   16 samples (kSub = 8):          0.14, 0.26, 0.38, 1.00, 3.84, 0.63, 0.75
// Checked on a copy of placement.cc (then advance.cc): 16 samples plus bisection, in order, of
// every piece longer than 0.05 in the metric (as boundary.cc's measure_segment refines its pieces)
// passes both band tests (sharp: 1.00-1.62; smooth: 1.000 +- 0.001).
TEST(Placement, ThinBandShortensTheStep) {
  const Vec2 s{0, 0.5};
  for (double lo : {0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08}) {
    const std::string what = "band at " + std::to_string(lo);
    test::Ctx c(std::make_shared<test::FnField>(
        [lo](Vec2 p) { return Metric2::isotropic(p.x >= lo && p.x <= lo + 0.01 ? 0.001 : 0.1); }));
    LocateHint h;
    const gen::PlacedPoint pl =
        gen::place_point(c.ctx, s, c.field->at(s), h, {1, 0}, 1.0, /*aligned=*/true);
    const double len = band_length(lo, pl.p.x);
    RecordProperty("band_" + std::to_string(lo), std::to_string(len));
    EXPECT_TRUE(pl.shortened) << what;
    EXPECT_EQ(pl.p.y, 0.5) << what;
    EXPECT_LT(pl.p.x, lo + 0.01) << what << ": the step jumped over the band";
    // A sharp band edge can only be located to within a sample's reach (the smooth band below
    // checks the accuracy): the bound is loose, the point is not to jump over the band.
    EXPECT_LE(len, 2.0) << what << ": the step overshoots unit length";
  }
}

// The same with a smooth band: size 1 / sqrt(100 + 1e6 g(x)), g a Gaussian of width 0.003 at
// xc (size 0.001 at its centre, 0.1 away from it, about 0.01 wide where it is below 0.01).
double smooth_inv_h(double x, double xc) {
  const double g = std::exp(-std::pow((x - xc) / 0.003, 2));
  return std::sqrt(100 + 1e6 * g);
}
double smooth_length(double xc, double x) {  // composite midpoint rule, 20000 pieces
  const int n = 20000;
  double s = 0;
  for (int i = 0; i < n; ++i) s += smooth_inv_h((i + 0.5) * x / n, xc);
  return s * x / n;
}

// Observed lengths for xc = 0.03, 0.045, 0.05, 0.055, 0.07 (the same by 16-point Gauss):
//   8 samples:  1.11, 0.26, 0.32, 1.14, 0.51;   16 samples: 0.94, 0.50, 0.39, 1.00, 0.70.
// The design (§2.1) asks for a step "shortened to unit Riemannian length".
TEST(Placement, SmoothThinBandShortensTheStepToUnitLength) {
  const Vec2 s{0, 0.5};
  for (double xc : {0.03, 0.045, 0.05, 0.055, 0.07}) {
    const std::string what = "band at " + std::to_string(xc);
    test::Ctx c(std::make_shared<test::FnField>(
        [xc](Vec2 p) { return Metric2::isotropic(1 / smooth_inv_h(p.x, xc)); }));
    LocateHint h;
    const gen::PlacedPoint pl = gen::place_point(c.ctx, s, c.field->at(s), h, {1, 0}, 1.0, true);
    EXPECT_TRUE(pl.shortened) << what;
    const double len = smooth_length(xc, pl.p.x);
    LocateHint h16;
    const double len16 = edge_length(*c.field, s, pl.p, h16, 16);
    RecordProperty("smooth_band_" + std::to_string(xc), std::to_string(len));
    RecordProperty("smooth_band16_" + std::to_string(xc), std::to_string(len16));
    EXPECT_LT(pl.p.x, xc + 0.005) << what << ": the step jumped over the band";
    EXPECT_NEAR(len, 1.0, 0.05) << what;
    EXPECT_NEAR(len16, 1.0, 0.05) << what;
  }
}

TEST(Placement, VaryingMetricStepHasUnitLength) {
  // Isotropic size growing fast along the step: h(x) = 0.05 * 100^x from s = (0, 0.5) along +x.
  // Exact length of [0, t]: (1 - 100^-t) / (0.05 ln 100). The iteration on the log-Euclidean
  // midpoint metric lengthens the first guess (0.05); the quadrature check only shortens.
  // Observed: 1.0000 growing, 0.998 shrinking (with g = 1000 the shrinking step falls to 0.863:
  // the check never lengthens a step).
  const double g = 100;
  test::Ctx c(std::make_shared<test::FnField>(
      [g](Vec2 p) { return Metric2::isotropic(0.05 * std::pow(g, p.x)); }));
  const Vec2 s{0, 0.5};
  LocateHint h;
  const gen::PlacedPoint pl = gen::place_point(c.ctx, s, c.field->at(s), h, {1, 0}, 1.0, true);
  const double len = (1 - std::pow(g, -pl.p.x)) / (0.05 * std::log(g));
  RecordProperty("ramp_len", std::to_string(len));
  EXPECT_GT(pl.p.x, 0.05);  // longer than the size at the start
  EXPECT_NEAR(len, 1.0, 0.05);
  // Shrinking instead (moving towards the fine end, from x = 0.3 where h = 0.2): the step must
  // not overshoot. Length of [a, 0.3] = (100^-a - 100^-0.3) / (0.05 ln 100).
  const Vec2 s2{0.3, 0.5};
  LocateHint h2;
  const gen::PlacedPoint p2 = gen::place_point(c.ctx, s2, c.field->at(s2), h2, {-1, 0}, 1.0, true);
  const double a = p2.p.x;
  const double len2 = (std::pow(g, -a) - std::pow(g, -0.3)) / (0.05 * std::log(g));
  RecordProperty("ramp_len_shrinking", std::to_string(len2));
  EXPECT_NEAR(len2, 1.0, 0.05);
}

TEST(Placement, GivenLogIsTheSamePlacement) {
  const auto f = [](Vec2 p) { return Metric2::from_sizes(0.04 + 0.1 * p.y, 0.008, 1.0 + p.x); };
  for (const Vec2 n : {Vec2{0.6, 0.8}, Vec2{-1, 0}, Vec2{0, -1}}) {
    test::Ctx c1(std::make_shared<test::FnField>(f)), c2(std::make_shared<test::FnField>(f));
    const Vec2 s{0.4, 0.45};
    const Metric2 ms = f(s);
    LocateHint h1, h2;
    const gen::PlacedPoint a = gen::place_point(c1.ctx, s, ms, h1, n, 1.0, true);
    const gen::PlacedPoint b = gen::place_point(c2.ctx, s, ms, ms.log(), h2, n, 1.0, true);
    EXPECT_EQ(a.p.x, b.p.x);
    EXPECT_EQ(a.p.y, b.p.y);
    EXPECT_EQ(a.dir.x, b.dir.x);
    EXPECT_EQ(a.dir.y, b.dir.y);
    EXPECT_GT(norm(a.p - s), 0.005);
  }
}

// Another normal that snaps to the same eigenvector gives the same point, bit for bit, with the
// same evaluations of the field (the placement is a pure function of the direction it snaps
// to); a fresh context agrees.
TEST(Placement, RepeatedPlacementIsTheSame) {
  int calls = 0;
  test::Ctx c(std::make_shared<test::FnField>([&calls](Vec2 p) {
    ++calls;
    return Metric2::from_sizes(0.05 + 0.1 * p.x, 0.01, 0.3 + p.y);
  }));
  const Vec2 s{0.3, 0.6};
  LocateHint h1, h2, h3;
  const gen::PlacedPoint a =
      gen::place_point(c.ctx, s, c.field->at(s), h1, {0.6, 0.8}, 1.0, /*aligned=*/true);
  const int first = calls;
  const gen::PlacedPoint b =
      gen::place_point(c.ctx, s, c.field->at(s), h2, {0.62, 0.78}, 1.0, /*aligned=*/true);
  ASSERT_EQ(a.dir.x, b.dir.x);
  ASSERT_EQ(a.dir.y, b.dir.y);
  EXPECT_EQ(a.p.x, b.p.x);
  EXPECT_EQ(a.p.y, b.p.y);
  EXPECT_EQ(a.shortened, b.shortened);
  EXPECT_EQ(calls - first, first);
  EXPECT_GT(first, 6 + 8);  // the direction iterations and the walk
  test::Ctx fresh(c.field);
  const gen::PlacedPoint d =
      gen::place_point(fresh.ctx, s, c.field->at(s), h3, {0.6, 0.8}, 1.0, /*aligned=*/true);
  EXPECT_EQ(d.p.x, a.p.x);
  EXPECT_EQ(d.p.y, a.p.y);
}

}  // namespace
}  // namespace amesh
