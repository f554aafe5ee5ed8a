#include "amesh/metric/background_field.h"

#include <cmath>
#include <limits>
#include <thread>

#include <gtest/gtest.h>

#include "amesh/generate/adapt.h"
#include "amesh/metric/analytic_field.h"
#include "test_meshes.h"

namespace amesh {
namespace {

struct RefPoint {
  double x, y, m11, m12, m22;
};

// Reference values from tests/core/metric/gen_reference.py: cases.metric(case, x, y,
// source="bg"), i.e. cases.BackgroundMetric (200 x 200 grid, log-Euclidean interpolation; points
// outside the square are clipped to it, the nearest boundary point).
// clang-format off
// cases.metric('diag', x, y, source='bg') (200 x 200 BackgroundMetric)
const RefPoint kBgDiag[] = {
    {0.970206135597348, 0.2494582894720455, 99.99999999999994, -0.0, 99.99999999999994},
    {0.17210295601917747, 0.24926050238039776, 99.99999999999994, -0.0, 99.99999999999994},
    {0.8360486779732266, 0.5702514834870785, 99.99999999999994, -0.0, 99.99999999999994},
    {0.21710695327473373, 0.5030479038888582, 752.6835872980868, -3263.417936490435, 16417.089682452177},
    {0.42024865898672914, 0.7242931675718342, 99.99999999999994, 0.0, 99.99999999999994},
    {0.317534571861521, 0.36719408743607695, 99.99999999999994, -0.0, 99.99999999999994},
    {0.8335727281056782, 0.8002832356251917, 99.99999999999994, 0.0, 99.99999999999994},
    {0.3163553035093831, 0.29663225068709864, 99.99999999999994, -0.0, 99.99999999999994},
    {0.19028211352401225, 0.6848663405879891, 99.99999999999994, 0.0, 99.99999999999994},
    {0.18869719119897443, 0.5039717375238727, 1286.6770535167843, -5933.385267583914, 29766.926337919536},
    {0.929683271488032, 0.49553653855373647, 99.99999999999994, -0.0, 99.99999999999994},
    {0.03074609774375059, 0.4371547707695165, 136.30076185819033, -181.50380929095112, 1007.5190464547547},
    {0.4339660539823712, 0.7952866822437455, 99.99999999999994, 0.0, 99.99999999999994},
    {0.6986822467528022, 0.6205165294846398, 3389.2240415276165, -16446.120207638058, 82330.60103819022},
    {0.9519878891459103, 0.21017131940154277, 99.99999999999994, -0.0, 99.99999999999994},
    {0.281419321079736, 0.1542085174514961, 99.99999999999994, -0.0, 99.99999999999994},
    {0.5, 0.5, 99.99999999999994, -0.0, 99.99999999999994},
    {0.0, 0.37, 99.99999999999994, -0.0, 99.99999999999994},
    {1.0, 0.999, 99.99999999999994, 0.0, 99.99999999999994},
    {0.123, 0.123, 99.99999999999994, -0.0, 99.99999999999994},
    {-0.1, 0.3, 99.99999999999994, -0.0, 99.99999999999994},
    {1.2, 0.45, 99.99999999999994, -0.0, 99.99999999999994},
    {0.5, -3.0, 99.99999999999994, -0.0, 99.99999999999994},
    {1.5, 1.5, 99.99999999999994, 0.0, 99.99999999999994},
    {0.7, 1.0001, 99.99999999999994, 0.0, 99.99999999999994},
};
// cases.metric('chi', x, y, source='bg') (200 x 200 BackgroundMetric)
const RefPoint kBgChi[] = {
    {0.2435020465789587, 0.162952528629545, 100.00000000000004, -0.0, 100.00000000000004},
    {0.7206156335094098, 0.17659627368421316, 99.99999999999994, -0.0, 99.99999999999994},
    {0.8391367476162522, 0.007765819240575622, 99.99999999999994, 0.0, 99.99999999999994},
    {0.8707058332349699, 0.016533410078765076, 100.00000000000004, 0.0, 100.00000000000004},
    {0.5581293682494178, 0.7258230684556216, 99.99999999999994, 0.0, 99.99999999999994},
    {0.4194003713024149, 0.4951094566672757, 99.99999999999994, 0.0, 99.99999999999994},
    {0.5634085701275933, 0.5887255652174894, 40240.563626694064, -40140.56362669462, 40240.56362669516},
    {0.4290677619491642, 0.44925641639535796, 107167.99335153872, -107067.99335146692, 107167.99335139508},
    {0.4182197383730849, 0.3499612587052706, 100.00000000000004, -0.0, 100.00000000000004},
    {0.21370838354704536, 0.9709474856997828, 99.99999999999994, 0.0, 99.99999999999994},
    {0.879601879701272, 0.5221184815595179, 99.99999999999994, -0.0, 99.99999999999994},
    {0.9872121351137997, 0.4817684866917794, 727914.3902027587, -461114.0921304112, 294453.5885186537},
    {0.7234004202119289, 0.9393223956560656, 100.00000000000004, 0.0, 100.00000000000004},
    {0.323011941302739, 0.9250583102271752, 99.99999999999994, 0.0, 99.99999999999994},
    {0.03735488686521882, 0.48812604287432515, 99.99999999999994, 0.0, 99.99999999999994},
    {0.9687513603981913, 0.43832099044801764, 848271.8083407652, -551705.6228277396, 360537.7908935576},
    {0.5, 0.5, 99.99999999999994, 0.0, 99.99999999999994},
    {0.0, 0.37, 99.99999999999994, 0.0, 99.99999999999994},
    {1.0, 0.999, 376.3758062880765, -276.3758062880997, 376.3758062880763},
    {0.123, 0.123, 99.99999999999994, 0.0, 99.99999999999994},
    {-0.1, 0.3, 99.99999999999994, 0.0, 99.99999999999994},
    {1.2, 0.45, 759.2452714964671, -419.68857467448515, 367.18204487454534},
    {0.5, -3.0, 99.99999999999994, -0.0, 99.99999999999994},
    {1.5, 1.5, 99.99999999999994, 0.0, 99.99999999999994},
    {0.7, 1.0001, 99.99999999999994, 0.0, 99.99999999999994},
};
// clang-format on

void expect_metric_near(const Metric2& m, const RefPoint& r, double rel) {
  SCOPED_TRACE("at (" + std::to_string(r.x) + ", " + std::to_string(r.y) + ")");
  const double scale = std::max(std::abs(r.m11), std::abs(r.m22));
  EXPECT_NEAR(m.m11(), r.m11, rel * std::abs(r.m11));
  EXPECT_NEAR(m.m22(), r.m22, rel * std::abs(r.m22));
  EXPECT_NEAR(m.m12(), r.m12, rel * scale);
}

TEST(SampledBackground, MatchesCasesBackgroundMetric) {
  for (const char* name : {"diag", "chi"}) {
    auto bg = make_sampled_background(name, {}, 200);
    ASSERT_TRUE(bg) << bg.status().to_string();
    EXPECT_EQ((*bg)->mesh().num_vertices(), 201 * 201);
    EXPECT_EQ((*bg)->mesh().num_triangles(), 2 * 200 * 200);
    LocateHint hint;
    const auto& ref = std::string(name) == "diag" ? kBgDiag : kBgChi;
    for (const RefPoint& r : ref) expect_metric_near((*bg)->at({r.x, r.y}, hint), r, 1e-10);
  }
}

TEST(SampledBackground, BadArguments) {
  auto n0 = make_sampled_background("chi", {}, 0);
  ASSERT_FALSE(n0);
  EXPECT_NE(n0.status().message().find("n = 0"), std::string::npos);
  auto name = make_sampled_background("nope", {}, 4);
  ASSERT_FALSE(name);
  EXPECT_EQ(name.status().code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(make_sampled_background("chi", {{"eps", -1.0}}, 4));
}

std::vector<Metric2> sample(const Mesh& m, const MetricField& f) {
  std::vector<Metric2> out;
  for (Vec2 p : m.xy) out.push_back(f.at(p));
  return out;
}

TEST(BackgroundField, ExactAtVerticesAndGeometricMeanInside) {
  // Isotropic sizes h_i at the vertices: inside, h(p) = prod h_i^(b_i) (log-Euclidean).
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {0, 1}};
  m.tri = {{0, 1, 2}};
  const double h[3] = {0.1, 0.01, 0.4};
  auto bg = BackgroundField::create(
      m, {Metric2::isotropic(h[0]), Metric2::isotropic(h[1]), Metric2::isotropic(h[2])},
      MetricInterpolation::kLogEuclidean);
  ASSERT_TRUE(bg) << bg.status().to_string();
  for (int v = 0; v < 3; ++v) {
    EXPECT_NEAR((*bg)->at(m.xy[v]).h_min(), h[v], 1e-12 * h[v]);
  }
  const double b1 = 0.2, b2 = 0.3, b0 = 0.5;
  LocateHint hint;
  const Metric2 q = (*bg)->at({b1, b2}, hint);
  const double expected = std::pow(h[0], b0) * std::pow(h[1], b1) * std::pow(h[2], b2);
  EXPECT_NEAR(q.h_min(), expected, 1e-12 * expected);
  EXPECT_NEAR(q.anisotropy(), 1.0, 1e-12);
  EXPECT_EQ(hint.triangle, 0);
  EXPECT_EQ((*bg)->interpolated().size(), 3u);
  EXPECT_NEAR((*bg)->interpolated()[1].a, -2.0 * std::log(0.01), 1e-12);
}

TEST(BackgroundField, RotatedMetricsInterpolateLogEuclidean) {
  // Midpoint of an edge between sizes (h, h/10) at 0 and 90 degrees: isotropic h / sqrt(10).
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {0.5, 1}};
  m.tri = {{0, 1, 2}};
  const double h = 0.1;
  auto bg = BackgroundField::create(
      m,
      {Metric2::from_sizes(h, h / 10, 0.0), Metric2::from_sizes(h, h / 10, 1.5707963267948966),
       Metric2::isotropic(h)},
      MetricInterpolation::kLogEuclidean);
  ASSERT_TRUE(bg);
  const Metric2 q = (*bg)->at({0.5, 0.0});
  EXPECT_NEAR(q.anisotropy(), 1.0, 1e-9);
  EXPECT_NEAR(q.h_min(), h / std::sqrt(10.0), 1e-12);
}

TEST(BackgroundField, LinearSizeIsTheDefault) {
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {0, 1}};
  m.tri = {{0, 1, 2}};
  auto bg = BackgroundField::create(
      m, {Metric2::isotropic(1e-4), Metric2::isotropic(0.1), Metric2::isotropic(0.1)});
  ASSERT_TRUE(bg);
  EXPECT_EQ((*bg)->interpolation(), MetricInterpolation::kLinearSize);
  EXPECT_NEAR((*bg)->at({0.5, 0.0}).h_min(), 0.5 * (1e-4 + 0.1), 1e-12);
  EXPECT_NE((*bg)->describe().find("linear-size"), std::string::npos) << (*bg)->describe();
}

// The corner singularity's sizes h = c r^(2/3) about (0, 0), clipped to [1e-5, 0.1]: the vertex
// at the corner itself carries hmin, its neighbours sizes ~400 times larger.
class CornerSizes final : public MetricField {
 public:
  Metric2 at(Vec2 p, LocateHint&) const override {
    const double r = std::hypot(p.x, p.y);
    return Metric2::isotropic(std::clamp(0.05 * std::pow(r, 2.0 / 3.0), 1e-5, 0.1));
  }
  using MetricField::at;
  std::string describe() const override { return "corner sizes"; }
};

TEST(BackgroundField, ASingularSampleRefinesOnlyItsNeighbourhood) {
  // Sampled on an 80 x 80 grid, the vertex count follows the field's: under log-Euclidean
  // interpolation the sizes grow geometrically from 1e-5 across every cell at the corner, which
  // fills them with vertices (23x the field's count when this test was written).
  const auto field = std::make_shared<CornerSizes>();
  const Mesh grid = unit_square_grid(80);
  std::vector<Metric2> samples;
  for (Vec2 p : grid.xy) samples.push_back(field->at(p));
  const AdaptOptions opt;
  auto exact = adapt({Domain::unit_square(), field}, opt);
  ASSERT_TRUE(exact) << exact.status().to_string();
  const double n_exact = static_cast<double>(exact->mesh.xy.size());
  auto count = [&](MetricInterpolation mode) {
    auto bg = BackgroundField::create(grid, samples, mode);
    EXPECT_TRUE(bg);
    auto r = adapt({Domain::unit_square(), *bg}, opt);
    EXPECT_TRUE(r) << r.status().to_string();
    return r ? static_cast<double>(r->mesh.xy.size()) : 0.0;
  };
  const double n_linear = count(MetricInterpolation::kLinearSize);
  const double n_log = count(MetricInterpolation::kLogEuclidean);
  ::testing::Test::RecordProperty("vertices_exact", std::to_string(n_exact));
  ::testing::Test::RecordProperty("vertices_linear_size", std::to_string(n_linear));
  ::testing::Test::RecordProperty("vertices_log_euclidean", std::to_string(n_log));
  EXPECT_NEAR(n_linear / n_exact, 1.0, 0.15) << n_linear << " vs " << n_exact;
  EXPECT_GT(n_log / n_exact, 5.0) << n_log << " vs " << n_exact;
}

TEST(BackgroundField, OutsidePointsGetTheNearestBoundaryMetric) {
  const Mesh m = testing::perturbed_grid(12, 0.2);
  auto field = make_analytic_field("circle");
  ASSERT_TRUE(field);
  auto bg = BackgroundField::create(m, sample(m, **field));
  ASSERT_TRUE(bg);
  const std::pair<Vec2, Vec2> cases[] = {{{1.7, 0.3}, {1.0, 0.3}},    {{-0.2, 0.55}, {0.0, 0.55}},
                                         {{0.41, -5.0}, {0.41, 0.0}}, {{0.8, 1.01}, {0.8, 1.0}},
                                         {{2.0, 2.0}, {1.0, 1.0}},    {{-1.0, -0.5}, {0.0, 0.0}}};
  for (const auto& [outside, nearest] : cases) {
    LocateHint h1, h2;
    const Metric2 a = (*bg)->at(outside, h1);
    const Metric2 b = (*bg)->at(nearest, h2);
    EXPECT_NEAR(a.m11(), b.m11(), 1e-9 * b.m11()) << outside.x << " " << outside.y;
    EXPECT_NEAR(a.m12(), b.m12(), 1e-9 * b.m11()) << outside.x << " " << outside.y;
    EXPECT_NEAR(a.m22(), b.m22(), 1e-9 * b.m22()) << outside.x << " " << outside.y;
    EXPECT_GE(h1.triangle, 0);
  }
}

TEST(BackgroundField, HintWalksAndResultsDoNotDependOnIt) {
  auto bg = make_sampled_background("chi", {}, 50);
  ASSERT_TRUE(bg);
  const Mesh& m = (*bg)->mesh();
  LocateHint walking;
  for (int k = 0; k < 500; ++k) {
    const Vec2 p{0.05 + 0.9 * std::fmod(k * 0.6180339887, 1.0), 0.05 + 0.9 * k / 500.0};
    LocateHint fresh;
    const Metric2 a = (*bg)->at(p, walking);
    const Metric2 b = (*bg)->at(p, fresh);
    EXPECT_NEAR(a.m11(), b.m11(), 1e-12 * b.m11());
    EXPECT_NEAR(a.m22(), b.m22(), 1e-12 * b.m22());
    ASSERT_GE(walking.triangle, 0);
    ASSERT_LT(walking.triangle, m.num_triangles());
    // the hint is the triangle containing p
    const auto& t = m.tri[walking.triangle];
    for (int j = 0; j < 3; ++j) {
      EXPECT_GE(cross(m.xy[t[(j + 1) % 3]] - m.xy[t[j]], p - m.xy[t[j]]), -1e-15);
    }
  }
  LocateHint bogus{1 << 30};  // out of range: ignored, not read
  EXPECT_EQ((*bg)->at({0.3, 0.3}, bogus), (*bg)->at({0.3, 0.3}));
}

// A query strictly inside its hint's triangle is answered without the locator, by the same
// arithmetic: the same tensor to the bit as the locator's answer from no hint. Points on an edge
// or at a vertex go to the locator, whose answer there depends on the triangle it settles in
// (the two sides' interpolations agree to rounding), as before.
TEST(BackgroundField, HintTriangleAnswerIsTheLocatorsToTheBit) {
  auto bg = make_sampled_background("chi", {}, 40);
  ASSERT_TRUE(bg);
  const Mesh& m = (*bg)->mesh();
  for (Index t = 0; t < m.num_triangles(); t += 7) {
    const auto& v = m.tri[t];
    const Vec2 a = m.xy[v[0]], b = m.xy[v[1]], c = m.xy[v[2]];
    const Vec2 inside[] = {(a + b + c) * (1.0 / 3.0), a * 0.8 + b * 0.15 + c * 0.05,
                           a * 0.999 + b * 0.0005 + c * 0.0005};
    for (const Vec2 p : inside) {
      LocateHint hint{t}, none;
      const Metric2 fast = (*bg)->at(p, hint);
      const Metric2 located = (*bg)->at(p, none);
      EXPECT_EQ(hint.triangle, t);
      EXPECT_EQ(none.triangle, t);
      EXPECT_EQ(fast.m11(), located.m11()) << t;
      EXPECT_EQ(fast.m12(), located.m12()) << t;
      EXPECT_EQ(fast.m22(), located.m22()) << t;
    }
    for (const Vec2 p : {(a + b) * 0.5, a, a + (a - (b + c) * 0.5) * 0.1}) {
      LocateHint hint{t}, none;
      const Metric2 fast = (*bg)->at(p, hint);
      const Metric2 located = (*bg)->at(p, none);
      EXPECT_NEAR(fast.m11(), located.m11(), 1e-12 * located.m11()) << t;
      EXPECT_NEAR(fast.m22(), located.m22(), 1e-12 * located.m22()) << t;
    }
  }
}

TEST(BackgroundField, ConcurrentQueriesWithSeparateHints) {
  auto bg = make_sampled_background("chi", {}, 100);
  ASSERT_TRUE(bg);
  const int kPoints = 20000;
  auto point = [](int k) {
    return Vec2{std::fmod(k * 0.7548776662, 1.0), std::fmod(k * 0.5698402910, 1.0)};
  };
  std::vector<Metric2> serial(kPoints);
  LocateHint h;
  for (int k = 0; k < kPoints; ++k) serial[k] = (*bg)->at(point(k), h);
  std::vector<Metric2> par(kPoints);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      LocateHint mine;
      for (int k = t; k < kPoints; k += 4) par[k] = (*bg)->at(point(k), mine);
    });
  }
  for (auto& th : threads) th.join();
  for (int k = 0; k < kPoints; ++k) {
    ASSERT_NEAR(par[k].m11(), serial[k].m11(), 1e-12 * serial[k].m11()) << k;
    ASSERT_NEAR(par[k].m12(), serial[k].m12(), 1e-12 * serial[k].m11()) << k;
  }
}

TEST(BackgroundField, QuadsAreSplit) {
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.quad = {{0, 1, 2, 3}};
  auto bg = BackgroundField::create(m, std::vector<Metric2>(4, Metric2::isotropic(0.5)));
  ASSERT_TRUE(bg) << bg.status().to_string();
  EXPECT_EQ((*bg)->mesh().num_triangles(), 2);
  EXPECT_EQ((*bg)->mesh().num_quads(), 0);
  EXPECT_NEAR((*bg)->at({0.9, 0.2}).m11(), 4.0, 1e-12);
  EXPECT_NE((*bg)->describe().find("4 vertices"), std::string::npos) << (*bg)->describe();
}

TEST(BackgroundField, BadInputsNameWhatIsWrong) {
  const Mesh m = unit_square_grid(2);  // 9 vertices, 8 triangles
  std::vector<Metric2> good(9, Metric2::isotropic(0.1));
  auto expect_error = [](auto r, const std::string& mentions) {
    ASSERT_FALSE(r) << mentions;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find(mentions), std::string::npos) << r.status().message();
  };
  expect_error(BackgroundField::create(m, std::vector<Metric2>(8)), "8 metrics for 9 vertices");
  auto bad = good;
  bad[4] = Metric2(1.0, 0.0, -1.0);
  expect_error(BackgroundField::create(m, bad), "metric at vertex 4");
  bad[4] = Metric2(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0);
  expect_error(BackgroundField::create(m, bad), "metric at vertex 4");
  Mesh idx = m;
  idx.tri[3][2] = 9;
  expect_error(BackgroundField::create(idx, good), "triangle 3");
  Mesh inv = m;
  std::swap(inv.tri[5][0], inv.tri[5][1]);
  expect_error(BackgroundField::create(inv, good), "triangle 5");
  Mesh empty;
  expect_error(BackgroundField::create(empty, {}), "no triangle");
}

}  // namespace
}  // namespace amesh
