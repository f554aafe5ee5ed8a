// Analytic metric fields against ../shared/eval/cases.py. The reference values below were
// computed once with tests/core/metric/gen_reference.py (numpy, cases.metric) and pasted here.
#include "amesh/metric/analytic_field.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

namespace amesh {
namespace {

struct RefPoint {
  double x, y, m11, m12, m22;
};
struct RefValue {
  const char* name;
  double x, y, f;
};

// clang-format off
// Cross: cases.metric('cross', x, y)
const RefPoint kCross[] = {
    {0.5, 0.5, 40000.0, 0.0, 40000.0},
    {0.0, 0.0, 99.99999999999999, 0.0, 99.99999999999999},
    {1.0, 1.0, 99.99999999999999, 0.0, 99.99999999999999},
    {0.0, 1.0, 99.99999999999999, 0.0, 99.99999999999999},
    {1.0, 0.0, 99.99999999999999, 0.0, 99.99999999999999},
    {0.5, 0.5, 40000.0, 0.0, 40000.0},
    {0.51, 0.493, 30314.331330207955, 0.0, 32943.64069070291},
    {0.55, 0.465, 9999.999999999985, 0.0, 15157.16566510399},
    {0.6, 0.43, 2500.0000000000005, 0.0, 5743.491774985174},
    {0.7, 0.36, 156.25000000000014, 0.0, 824.6924442330586},
    {0.715, 0.34950000000000003, 103.08655552913251, 0.0, 616.39544030835},
    {0.72, 0.346, 99.99999999999999, 0.0, 559.3906693299824},
    {0.8, 0.29000000000000004, 99.99999999999999, 0.0, 118.41535675862497},
    {1.0, 0.15000000000000002, 99.99999999999999, 0.0, 99.99999999999999},
    {0.26914788409400814, 0.3659241307524337, 99.99999999999999, 0.0, 971.9091209196667},
    {0.020049600675553614, 0.1506199504182667, 99.99999999999999, 0.0, 99.99999999999999},
    {0.33346018988407566, 0.37472967762726805, 395.11258111874196, 0.0, 1240.6663616391313},
    {0.4006368082037607, 0.25554399592876786, 2544.5321557294965, 0.0, 99.99999999999999},
    {0.5870650392012083, 0.22631756512799617, 3578.4294255585655, 0.0, 99.99999999999999},
    {0.010369376982180878, 0.19980572136506747, 99.99999999999999, 0.0, 99.99999999999999},
};
// Circle: cases.metric('circle', x, y)
const RefPoint kCircle[] = {
    {0.5, 0.5, 31536.31322817305, 31315.60573304474, 31536.313228173043},
    {0.0, 0.0, 99.99999999999999, 0.0, 99.99999999999999},
    {1.0, 1.0, 100.0, 0.0, 100.0},
    {0.0, 1.0, 99.99999999999999, 0.0, 99.99999999999999},
    {1.0, 0.0, 99.99999999999999, 0.0, 99.99999999999999},
    {0.0, 0.0, 99.99999999999999, 0.0, 99.99999999999999},
    {0.0373599272490082, 0.29766463652229297, 99.99999999999996, 0.0, 99.99999999999996},
    {0.4893670391286927, 0.34715976295420026, 1363.9227446461348, 896.6339890913329, 736.0772553538643},
    {0.23275782719870358, 0.660169519046236, 5706.071560997208, 15616.83513721136, 44493.928439002906},
    {0.7328436517317573, 0.10266538908737739, 177713.98621201504, 24847.490092566288, 3829.1499327259535},
    {0.17874635630503266, 0.7283884541284784, 14577.395322887935, 57772.65213274679, 235822.6046771113},
    {0.40687936248426043, 0.641910573510362, 52182.21948699613, 81775.57099541098, 129360.91665774611},
    {0.7718005248607391, 0.2105325386364012, 46551.042654266275, 12643.684947231106, 3648.9573457335},
    {0.8908209808339024, 0.12821068639596309, 1961.4417750597147, 267.90649614372364, 138.55822494029093},
    {0.28223556065714794, 1.1663374675884102, 100.00000000000003, 0.0, 100.00000000000003},
    {0.820774989746722, 0.8708686121803232, 100.0, 0.0, 100.0},
    {0.1845353320952028, 0.5083363350731667, 122.98778132214508, 63.32404952529086, 274.4376802653223},
    {0.4928239144908426, 0.3436512309636749, 1413.8995008918869, 916.1957599207472, 738.8728132760177},
    {0.7320256256261993, 0.5263264336393033, 1286.3556761205434, 852.9897454151666, 713.2996372240575},
    {0.17397857379968917, 0.24959245616423031, 100.0, 0.0, 100.0},
};
// Diag: cases.metric('diag', x, y)
const RefPoint kDiag[] = {
    {0.5, 0.5, 100.0, -0.0, 100.0},
    {0.0, 0.0, 99.99999999999999, -0.0, 99.99999999999999},
    {1.0, 1.0, 99.99999999999999, 0.0, 99.99999999999999},
    {0.0, 1.0, 99.99999999999999, 0.0, 99.99999999999999},
    {1.0, 0.0, 99.99999999999999, -0.0, 99.99999999999999},
    {0.5051737628939488, 0.6010347525787898, 99.99999999999999, 0.0, 99.99999999999999},
    {0.3660288307664441, 0.5752057661532888, 1082.440266316146, -4912.201331580731, 24661.006657903647},
    {0.2832552307492494, 0.5526510461498498, 1992.0682188707815, -9460.34109435391, 47401.705471769565},
    {0.9417661664896823, 0.6983532332979365, 3728.6487792869784, -18143.243896434888, 90816.21948217442},
    {0.6213866996038467, 0.6042773399207694, 3293.056557991716, -15965.282789958565, 79926.41394979274},
    {0.5499201887636521, 0.6399840377527305, 1730.9999827584088, -8154.999913792044, 40874.999568960215},
    {0.26464998118959304, 0.6029299962379187, 358.38553291111145, -1291.9276645555574, 6559.638322777788},
    {0.8734955915478274, 0.5746991183095655, 100.0, -0.0, 100.0},
    {0.03258752667615772, 0.5075175053352315, 594.2418456601534, -2471.209228300767, 12456.046141503832},
    {0.18575051973063006, 0.5356501039461261, 840.1838818233354, -3700.919409116673, 18604.59704558335},
    {0.5952066949815235, 0.6250413389963048, 2760.7318824386903, -13303.65941219345, 66618.29706096726},
    {0.9239240257383259, 0.6767848051476651, 3345.52099029397, -16227.604951469833, 81238.02475734908},
    {0.2444399235703063, 0.6832328914759512, 100.0, 0.0, 100.0},
    {0.15034463852848412, 0.6862746973080287, 100.0, 0.0, 100.0},
    {0.55299151843154, 0.2629087769505988, 100.00000000000001, -0.0, 100.00000000000001},
};
// Chi: cases.metric('chi', x, y)
const RefPoint kChi[] = {
    {0.5, 0.5, 100.0, -0.0, 100.0},
    {0.0, 0.0, 99.99999999999999, 0.0, 99.99999999999999},
    {1.0, 1.0, 99.99999999999999, 0.0, 99.99999999999999},
    {0.0, 1.0, 99.99999999999999, 0.0, 99.99999999999999},
    {1.0, 0.0, 99.99999999999999, 0.0, 99.99999999999999},
    {0.5379229083798039, 0.44099291764743126, 18989.88188978279, -0.024707184653433967, 100.00000003231594},
    {0.764054007622216, 0.2539740649063845, 81681.96478537482, -60209.99251204824, 434643.50862576254},
    {0.8874861406771738, 0.33162143436335856, 864775.180667043, -728778.0370563719, 640959.276668587},
    {0.42292129218289576, 0.6263971999385878, 995772.2525124681, 719795.7283243302, 528544.2791973043},
    {0.7920248682959233, 0.2386647824968657, 21361.327431300135, -42305.49007968451, 112309.54201942838},
    {0.9027866318778933, 0.39661728389088063, 3707.9601288002546, -2774.183654797327, 2233.087582956139},
    {0.09556654978389056, 0.09556654978389056, 99.99999999999999, 0.0, 99.99999999999999},
    {0.4551678781558579, 0.4571678781558579, 309309.8024757951, -309209.8017388677, 309309.80100194033},
    {0.43797747555346234, 0.42997747555346233, 605299.7353710092, -605199.7353710264, 605299.7353710434},
    {0.7633072432829172, 0.7783072432829172, 266724.5920745571, -266624.59207455715, 266724.59207455715},
    {0.5356794100311338, 0.5056794100311338, 16079.247821183108, -15958.074184847677, 16036.972343961643},
    {0.1, 0.101, 160932.13005275326, -160832.13005275332, 160932.13005275335},
    {0.75, 0.251, 79656.6131785952, 5.908069187491299e-11, 160882.1300527532},
    {0.48643071627631007, 0.5114950721776316, 1347879.7256178777, 790085.3848638876, 574050.5098422772},
    {0.3016139881985055, 0.7049698145275313, 3202.727650711129, 5389.15429315592, 10766.953232294294},
};
// ChiScaled: cases.metric('chi', x, y, scale=4.0)
const RefPoint kChiScaled[] = {
    {0.5, 0.5, 100.0, -0.0, 100.0},
    {0.0, 0.0, 99.99999999999999, 0.0, 99.99999999999999},
    {1.0, 1.0, 99.99999999999999, 0.0, 99.99999999999999},
    {0.0, 1.0, 99.99999999999999, 0.0, 99.99999999999999},
    {1.0, 0.0, 99.99999999999999, 0.0, 99.99999999999999},
    {0.012213378905001182, 0.5191659068922635, 24672.14562331369, 1.41164673036336e-08, 99.99999999999996},
    {0.9923028030348798, 0.49091398404110753, 4293971.609090491, -2727752.5275904443, 1738574.0345030527},
    {0.391407795415059, 0.6516459034849226, 3848512.1451343014, 3038323.6527063935, 2492209.4759562886},
    {0.03248363929980125, 0.5606716582033326, 4912802.496777944, -3201049.9896587725, 2097349.443404984},
    {0.21823266592754975, 0.7250364894770236, 65372.08081444491, -138339.89705282147, 444175.398034407},
};
// DiagEps: cases.metric('diag', x, y, eps=0.02)
const RefPoint kDiagEps[] = {
    {0.5, 0.5, 100.0, -0.0, 100.0},
    {0.0, 0.0, 99.99999999999999, -0.0, 99.99999999999999},
    {1.0, 1.0, 99.99999999999999, 0.0, 99.99999999999999},
    {0.0, 1.0, 99.99999999999999, 0.0, 99.99999999999999},
    {1.0, 0.0, 99.99999999999999, -0.0, 99.99999999999999},
    {0.10702868457346548, 0.521405736914693, 100.0, -0.0, 100.0},
    {0.4880818002416417, 0.5996163600483284, 315.43811671947435, -1077.1905835973716, 5485.952917986858},
    {0.9498661065596606, 0.6859732213119322, 517.6786606268123, -2088.3933031340594, 10541.966515670287},
    {0.2903900323522074, 0.5680780064704415, 903.7782699133882, -4018.8913495669403, 20194.456747834694},
    {0.5782873910960442, 0.5956574782192088, 806.9316333196488, -3534.658166598244, 17773.290832991224},
};
// CrossScaled: cases.metric('cross', x, y, scale=2.5)
const RefPoint kCrossScaled[] = {
    {0.5, 0.5, 100000.0, 0.0, 100000.0},
    {0.0, 0.0, 249.99999999999997, 0.0, 249.99999999999997},
    {1.0, 1.0, 249.99999999999997, 0.0, 249.99999999999997},
    {0.0, 1.0, 249.99999999999997, 0.0, 249.99999999999997},
    {1.0, 0.0, 249.99999999999997, 0.0, 249.99999999999997},
    {0.5, 0.5, 100000.0, 0.0, 100000.0},
    {0.51, 0.493, 75785.82832551989, 0.0, 82359.10172675728},
    {0.55, 0.465, 24999.999999999964, 0.0, 37892.914162759975},
};
// f(x, y): cases.f_diag / cases.f_chi
const RefValue kFunctions[] = {
    {"diag", 0.5, 0.5, -0.9999092042625951},
    {"diag", 0.0, 0.0, -1.0},
    {"diag", 1.0, 1.0, 0.9999999999998128},
    {"diag", 0.0, 1.0, 1.0},
    {"diag", 1.0, 0.0, -1.0},
    {"diag", 0.9703253286197092, 0.6940650657239419, 0.0},
    {"diag", 0.32866090984371576, 0.5677321819687432, 0.0996679946249559},
    {"diag", 0.9080539513261784, 0.6776107902652357, -0.1973753202249015},
    {"chi", 0.5, 0.5, 3.061616997868383e-15},
    {"chi", 0.0, 0.0, 1.0},
    {"chi", 1.0, 1.0, -1.0},
    {"chi", 0.0, 1.0, 0.0},
    {"chi", 1.0, 0.0, 0.0},
    {"chi", 0.1857721975225447, 0.7299176804844364, 1.0000000000000027},
    {"chi", 0.23049713851658482, 0.7511253383100912, 0.7086873875484114},
    {"chi", 0.08394209859566659, 0.6198272171092537, 1.5370495669980357},
};
// clang-format on

// Diagonal entries relative to themselves, the off-diagonal relative to the tensor norm
// max(m11, m22): a point exactly on a front (tanh argument u = 0 up to rounding, as some of the
// reference points are) has an m12 that depends on the last bit of sin(2 pi x), so m12 can only
// agree norm-wise there (the difference seen is 2e-13 of the norm).
void expect_metric_near(const Metric2& m, const RefPoint& r, double rel, const std::string& what) {
  SCOPED_TRACE(what + " at (" + std::to_string(r.x) + ", " + std::to_string(r.y) + ")");
  EXPECT_NEAR(m.m11(), r.m11, rel * std::abs(r.m11));
  EXPECT_NEAR(m.m22(), r.m22, rel * std::abs(r.m22));
  EXPECT_NEAR(m.m12(), r.m12, rel * std::max(std::abs(r.m11), std::abs(r.m22)));
}

template <std::size_t N>
void check_case(const std::string& name, const std::map<std::string, double>& params,
                const RefPoint (&ref)[N]) {
  auto field = make_analytic_field(name, params);
  ASSERT_TRUE(field) << field.status().to_string();
  for (const RefPoint& r : ref) expect_metric_near((*field)->at({r.x, r.y}), r, 1e-12, name);
}

TEST(AnalyticField, CrossMatchesCases) { check_case("cross", {}, kCross); }
TEST(AnalyticField, CircleMatchesCases) { check_case("circle", {}, kCircle); }
TEST(AnalyticField, DiagMatchesCases) { check_case("diag", {}, kDiag); }
TEST(AnalyticField, ChiMatchesCases) { check_case("chi", {}, kChi); }
TEST(AnalyticField, ScaleDividesEpsForHessianCases) {
  check_case("chi", {{"scale", 4.0}}, kChiScaled);
}
TEST(AnalyticField, EpsParameter) { check_case("diag", {{"eps", 0.02}}, kDiagEps); }
TEST(AnalyticField, ScaleMultipliesTensorForCross) {
  check_case("cross", {{"scale", 2.5}}, kCrossScaled);
}

TEST(AnalyticField, ClippingBoundsHold) {
  // Sizes of the Hessian metrics stay in [1e-4, 0.1], of cross in [0.005, 0.1].
  for (const std::string name : {"diag", "chi", "cross", "circle"}) {
    auto field = make_analytic_field(name);
    ASSERT_TRUE(field);
    for (int i = 0; i <= 40; ++i) {
      for (int j = 0; j <= 40; ++j) {
        const Metric2 m = (*field)->at({i / 40.0, j / 40.0});
        ASSERT_TRUE(m.is_spd()) << name;
        EXPECT_GE(m.h_min(), 1e-4 * (1 - 1e-12)) << name;
        EXPECT_LE(m.h_max(), 0.1 * (1 + 1e-12)) << name;
      }
    }
  }
}

TEST(AnalyticField, FunctionsMatchCases) {
  for (const RefValue& r : kFunctions) {
    auto f = analytic_function(r.name);
    ASSERT_TRUE(f) << f.status().to_string();
    EXPECT_NEAR((*f)({r.x, r.y}), r.f, 1e-14) << r.name << " at " << r.x << ", " << r.y;
  }
}

TEST(AnalyticField, HessianMatchesFiniteDifferences) {
  // cases.check_hessians, in C++: central differences of f against the analytic Hessian.
  for (const std::string name : {"diag", "chi"}) {
    auto f = analytic_function(name);
    auto hess = analytic_hessian(name);
    ASSERT_TRUE(f && hess);
    const double h = 1e-4;
    double err = 0, scale = 0;
    for (int k = 0; k < 200; ++k) {
      const Vec2 p{0.02 + 0.96 * std::fmod(k * 0.618034, 1.0),
                   0.02 + 0.96 * std::fmod(k * 0.414214, 1.0)};
      auto F = [&](double dx, double dy) { return (*f)({p.x + dx, p.y + dy}); };
      const double fxx = (F(h, 0) - 2 * F(0, 0) + F(-h, 0)) / (h * h);
      const double fyy = (F(0, h) - 2 * F(0, 0) + F(0, -h)) / (h * h);
      const double fxy = (F(h, h) - F(h, -h) - F(-h, h) + F(-h, -h)) / (4 * h * h);
      const Sym2 H = (*hess)(p);
      scale = std::max({scale, std::abs(H.a), std::abs(H.b), std::abs(H.c)});
      err = std::max({err, std::abs(fxx - H.a), std::abs(fxy - H.b), std::abs(fyy - H.c)});
    }
    EXPECT_LT(err / scale, 1e-3) << name;
  }
}

TEST(AnalyticField, DiagHessianMatchesTanhFormulaAcrossTheLayer) {
  // cases._tanh_derivs with std::tanh, along a line crossing the layer: u = 50 (y - 0.2 x - 0.5)
  // from -25 to 25 (the |u| = 1/2 switch of the fast path, and the |u| >= 20 cut-off).
  auto hess = analytic_hessian("diag");
  ASSERT_TRUE(hess);
  for (int k = 0; k <= 2000; ++k) {
    const double u = -25.0 + 50.0 * k / 2000.0;
    const Vec2 p{0.3, 0.5 + 0.2 * 0.3 + u / 50.0};
    const double uu = 50.0 * (p.y - 0.2 * p.x - 0.5);
    const double t = std::tanh(uu), d1 = 1.0 - t * t, d2 = -2.0 * t * d1;
    const Sym2 H = (*hess)(p);
    const double tol = 1e-13 * 2500.0 + 1e-14 * std::abs(d2) * 2500.0;
    EXPECT_NEAR(H.a, d2 * 100.0, tol) << "u " << uu;
    EXPECT_NEAR(H.b, d2 * -500.0, tol) << "u " << uu;
    EXPECT_NEAR(H.c, d2 * 2500.0, tol) << "u " << uu;
  }
}

TEST(AnalyticField, UniformAndRamp) {
  auto u = make_analytic_field("uniform", {{"h", 0.2}});
  ASSERT_TRUE(u);
  EXPECT_DOUBLE_EQ((*u)->at({0.3, 0.9}).m11(), 25.0);
  EXPECT_DOUBLE_EQ((*u)->at({0.3, 0.9}).m12(), 0.0);
  auto r = make_analytic_field("isotropic_ramp", {{"h0", 0.02}, {"growth", 3.0}});
  ASSERT_TRUE(r);
  const Metric2 m = (*r)->at({0.5, 0.1});
  EXPECT_NEAR(m.h_min(), 0.02 * std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(m.h_max(), 0.02 * std::sqrt(3.0), 1e-15);
}

TEST(AnalyticField, NamesAndCatalog) {
  const auto names = analytic_field_names();
  for (const std::string n : {"cross", "circle", "diag", "chi", "uniform", "isotropic_ramp"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
    EXPECT_TRUE(make_analytic_field(n)) << n;
  }
  const auto cat = analytic_field_catalog();
  ASSERT_EQ(cat.size(), names.size());
  for (const auto& info : cat) {
    if (info.name == "chi") {
      EXPECT_DOUBLE_EQ(info.defaults.at("eps"), 0.002726023959201992);
    }
    if (info.name == "diag") {
      EXPECT_DOUBLE_EQ(info.defaults.at("eps"), 0.004446665108286566);
    }
  }
}

TEST(AnalyticField, DescribeNamesFieldAndParameters) {
  auto f = make_analytic_field("chi", {{"scale", 2.0}});
  ASSERT_TRUE(f);
  const std::string d = (*f)->describe();
  EXPECT_NE(d.find("analytic:chi"), std::string::npos) << d;
  EXPECT_NE(d.find("eps=0.00272602"), std::string::npos) << d;
  EXPECT_NE(d.find("scale=2"), std::string::npos) << d;
}

TEST(AnalyticField, BadNameOrParameterIsInvalidArgument) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    std::string name;
    std::map<std::string, double> params;
    std::string mentions;
  };
  const Bad bad[] = {
      {"chii", {}, "chii"},
      {"", {}, "unknown analytic metric field"},
      {"chi", {{"epsilon", 0.1}}, "epsilon"},
      {"cross", {{"eps", 0.1}}, "eps"},
      {"diag", {{"eps", 0.0}}, "eps"},
      {"diag", {{"eps", -1.0}}, "eps"},
      {"chi", {{"eps", nan}}, "eps"},
      {"chi", {{"scale", std::numeric_limits<double>::infinity()}}, "scale"},
      {"uniform", {{"h", 0.0}}, "h"},
      {"isotropic_ramp", {{"growth", -2.0}}, "growth"},
  };
  for (const Bad& b : bad) {
    auto f = make_analytic_field(b.name, b.params);
    ASSERT_FALSE(f) << b.name;
    EXPECT_EQ(f.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(f.status().message().find(b.mentions), std::string::npos) << f.status().message();
  }
  auto fn = analytic_function("cross");
  ASSERT_FALSE(fn);
  EXPECT_EQ(fn.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(fn.status().message().find("cross"), std::string::npos);
  EXPECT_FALSE(analytic_hessian("nope"));
}

TEST(AnalyticField, ConcurrentQueriesAgree) {
  auto f = make_analytic_field("chi");
  ASSERT_TRUE(f);
  const MetricField& field = **f;
  // No state: the same point gives bit-identical answers, whatever the hint.
  LocateHint h1, h2{17};
  EXPECT_EQ(field.at({0.3, 0.4}, h1), field.at({0.3, 0.4}, h2));
}

}  // namespace
}  // namespace amesh
