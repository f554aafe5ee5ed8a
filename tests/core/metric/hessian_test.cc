#include "amesh/metric/hessian.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "test_meshes.h"

namespace amesh {
namespace {

using testing::min_signed_area;
using testing::perturbed_grid;

std::vector<double> sample(const Mesh& m, double (*f)(Vec2)) {
  std::vector<double> v;
  for (Vec2 p : m.xy) v.push_back(f(p));
  return v;
}

double quadratic(Vec2 p) {
  return 3.0 + 2.0 * p.x - p.y + 1.5 * p.x * p.x - 2.2 * p.x * p.y + 0.7 * p.y * p.y;
}

TEST(RecoverHessian, ExactForQuadraticsOnAnIrregularMesh) {
  const Mesh m = perturbed_grid(10, 0.24);
  ASSERT_GT(min_signed_area(m), 0.0);
  auto h = recover_hessian(m, sample(m, quadratic));
  ASSERT_TRUE(h) << h.status().to_string();
  ASSERT_EQ(h->size(), m.xy.size());
  for (std::size_t v = 0; v < h->size(); ++v) {  // boundary and corner vertices included
    EXPECT_NEAR((*h)[v].a, 3.0, 1e-9) << "vertex " << v;
    EXPECT_NEAR((*h)[v].b, -2.2, 1e-9) << "vertex " << v;
    EXPECT_NEAR((*h)[v].c, 1.4, 1e-9) << "vertex " << v;
  }
}

TEST(RecoverHessian, ExactOnAShiftedScaledMeshAndWithQuads) {
  // Far from the origin and tiny: the patch scaling keeps the fit exact.
  Mesh m = perturbed_grid(6, 0.2, 7);
  for (Vec2& p : m.xy) p = Vec2{1000.0, -50.0} + p * 1e-3;
  // Replace the first two triangles (one cell) by a quad.
  const auto t0 = m.tri[0], t1 = m.tri[1];  // (00,10,11), (00,11,01)
  m.quad.push_back({t0[0], t0[1], t0[2], t1[2]});
  m.tri.erase(m.tri.begin(), m.tri.begin() + 2);
  auto f = [](Vec2 p) {
    const double x = p.x - 1000.0, y = p.y + 50.0;
    return 4e6 * x * x + 1e6 * x * y - 2e6 * y * y + 10.0 * x;
  };
  std::vector<double> vals;
  for (Vec2 p : m.xy) vals.push_back(f(p));
  auto h = recover_hessian(m, vals);
  ASSERT_TRUE(h);
  for (const Sym2& s : *h) {
    EXPECT_NEAR(s.a, 8e6, 8e6 * 1e-7);
    EXPECT_NEAR(s.b, 1e6, 8e6 * 1e-7);
    EXPECT_NEAR(s.c, -4e6, 8e6 * 1e-7);
  }
}

TEST(RecoverHessian, LinearFieldHasZeroHessian) {
  const Mesh m = perturbed_grid(5, 0.2);
  auto h = recover_hessian(m, sample(m, [](Vec2 p) { return 1.0 + 3.0 * p.x - 7.0 * p.y; }));
  ASSERT_TRUE(h);
  for (const Sym2& s : *h) {
    EXPECT_NEAR(s.a, 0.0, 1e-9);
    EXPECT_NEAR(s.b, 0.0, 1e-9);
    EXPECT_NEAR(s.c, 0.0, 1e-9);
  }
}

// A wall layer as an aligned mesh makes it: straight rows whose spacing grows from 1e-4 at the
// wall y = 0 by 1.2 per row, columns 0.05 apart, each cell split in two.
Mesh layer_mesh() {
  std::vector<double> ys{0.0};
  for (double dy = 1e-4; ys.back() < 0.05; dy *= 1.2) ys.push_back(ys.back() + dy);
  const int nx = 21, ny = static_cast<int>(ys.size());
  Mesh m;
  for (double y : ys)
    for (int i = 0; i < nx; ++i) m.xy.push_back({0.05 * i, y});
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      const Index a = j * nx + i, b = a + 1, c = a + nx + 1, d = a + nx;
      m.tri.push_back({a, b, c});
      m.tri.push_back({a, c, d});
    }
  }
  return m;
}

TEST(RecoverHessian, ThinLayerRowsKeepTheLayersSecondDerivative) {
  // u = exp(-y / 0.01): f_yy = 1e4 at the wall. Patches 500 times thinner across than along
  // were scaled alike in both directions and their Y^2 column failed the conditioning test:
  // the fit dropped it and gave f_yy = 0 in the rows next to the wall.
  const Mesh m = layer_mesh();
  auto h = recover_hessian(m, sample(m, [](Vec2 p) { return std::exp(-p.y / 0.01); }));
  ASSERT_TRUE(h);
  for (std::size_t v = 0; v < m.xy.size(); ++v) {
    const double y = m.xy[v].y, exact = 1e4 * std::exp(-y / 0.01);
    if (y > 0.01) continue;  // beyond, rows grow to a fifth of the layer: truncation error
    EXPECT_NEAR((*h)[v].c / exact, 1.0, 0.02) << "y = " << y << " x = " << m.xy[v].x;
    EXPECT_LT(std::abs((*h)[v].a), 1e-3 * exact) << "y = " << y;
  }
}

TEST(RecoverHessian, BoundaryVerticesAreAsFaithfulAsInteriorOnes) {
  // sin(2x) cos(3y) on a perturbed 40 x 40 grid: a quadratic fit on a one-sided patch takes the
  // cubic terms into the Hessian (the boundary's rms error was 2.9 times the interior's here,
  // 260 times on a regular grid); the boundary's cubic fit gives 1.3 times.
  const Mesh m = perturbed_grid(40, 0.2);
  const auto u = [](Vec2 p) { return std::sin(2 * p.x) * std::cos(3 * p.y); };
  auto h = recover_hessian(m, sample(m, u));
  ASSERT_TRUE(h);
  double se[2] = {0, 0};
  int n[2] = {0, 0};
  for (std::size_t v = 0; v < m.xy.size(); ++v) {
    const Vec2 p = m.xy[v];
    const Sym2 e{-4 * std::sin(2 * p.x) * std::cos(3 * p.y),
                 -6 * std::cos(2 * p.x) * std::sin(3 * p.y),
                 -9 * std::sin(2 * p.x) * std::cos(3 * p.y)};
    const Sym2 r = (*h)[v];
    const double err = std::abs(e.a - r.a) + 2 * std::abs(e.b - r.b) + std::abs(e.c - r.c);
    const int k = (p.x == 0 || p.x == 1 || p.y == 0 || p.y == 1) ? 1 : 0;
    se[k] += err * err;
    ++n[k];
  }
  const double interior = std::sqrt(se[0] / n[0]), boundary = std::sqrt(se[1] / n[1]);
  RecordProperty("rms_interior", std::to_string(interior));
  RecordProperty("rms_boundary", std::to_string(boundary));
  EXPECT_LT(boundary, 2.0 * interior) << boundary << " vs " << interior;
}

TEST(RecoverHessian, TinyMeshDoesNotFail) {
  // Two triangles, four points: no quadratic is determined; the answer is finite.
  const Mesh m = unit_square_grid(1);
  auto h = recover_hessian(m, sample(m, quadratic));
  ASSERT_TRUE(h);
  for (const Sym2& s : *h) EXPECT_TRUE(std::isfinite(s.a + s.b + s.c));
}

TEST(RecoverHessian, BadInputsAreInvalidArgument) {
  Mesh m = unit_square_grid(3);
  std::vector<double> v(m.xy.size(), 1.0);
  auto short_values = recover_hessian(m, std::span<const double>(v).first(v.size() - 1));
  ASSERT_FALSE(short_values);
  EXPECT_EQ(short_values.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(short_values.status().message().find("15 values for 16 vertices"), std::string::npos)
      << short_values.status().message();
  v[5] = std::numeric_limits<double>::quiet_NaN();
  auto nan = recover_hessian(m, v);
  ASSERT_FALSE(nan);
  EXPECT_NE(nan.status().message().find("vertex 5"), std::string::npos);
  v[5] = 0.0;
  m.tri[4][1] = 99;
  auto idx = recover_hessian(m, v);
  ASSERT_FALSE(idx);
  EXPECT_NE(idx.status().message().find("triangle 4"), std::string::npos) << idx.status().message();
}

double smooth(Vec2 p) {  // H = diag(12 x^2 + 4, 12 y^2 + 2): positive definite, varying
  return p.x * p.x * p.x * p.x + p.y * p.y * p.y * p.y + 2.0 * p.x * p.x + p.y * p.y;
}

// Complexity by a quadrature independent of the vertex-lumped one used for normalisation:
// the log-Euclidean interpolated metric at each triangle centroid (sqrt det there is the geometric
// mean of the vertex values, since det exp(S) = exp(tr S)).
double centroid_complexity(const Mesh& m, const std::vector<Metric2>& metrics) {
  double c = 0.0;
  for (const auto& t : m.tri) {
    const double area = 0.5 * cross(m.xy[t[1]] - m.xy[t[0]], m.xy[t[2]] - m.xy[t[0]]);
    double lg = 0.0;
    for (Index v : t) lg += std::log(metrics[v].sqrt_det()) / 3.0;
    c += area * std::exp(lg);
  }
  return c;
}

TEST(LpMetric, ComplexityEqualsTargetForSeveralNorms) {
  const Mesh m = perturbed_grid(60, 0.2);
  const auto vals = sample(m, smooth);
  for (double p : {1.0, 2.0, 4.0, 0.0, std::numeric_limits<double>::infinity()}) {
    LpMetricOptions opt;
    opt.p = p;
    opt.complexity = 2500.0;
    auto metric = lp_metric(m, vals, opt);
    ASSERT_TRUE(metric) << metric.status().to_string();
    EXPECT_NEAR(metric_complexity(m, *metric), 2500.0, 2500.0 * 1e-12) << "p = " << p;
    EXPECT_NEAR(centroid_complexity(m, *metric), 2500.0, 2500.0 * 0.02) << "p = " << p;
  }
}

TEST(LpMetric, MatchesClosedFormForAConstantHessian) {
  // H = diag(8, 2) everywhere on the unit square: M = N |H| / sqrt(det|H|) for every p, i.e.
  // diag(2N, N/2) (sizes 1/sqrt(2N) along x, sqrt(2/N) along y).
  const Mesh m = perturbed_grid(8, 0.2);
  auto vals = sample(m, [](Vec2 p) { return 4.0 * p.x * p.x + p.y * p.y; });
  for (double p : {1.0, 2.0, 0.0}) {
    LpMetricOptions opt;
    opt.p = p;
    opt.complexity = 300.0;
    auto metric = lp_metric(m, vals, opt);
    ASSERT_TRUE(metric);
    for (const Metric2& q : *metric) {
      EXPECT_NEAR(q.m11(), 600.0, 1e-6);
      EXPECT_NEAR(q.m12(), 0.0, 1e-6);
      EXPECT_NEAR(q.m22(), 150.0, 1e-6);
    }
  }
}

TEST(LpMetric, DirectionFollowsHessianEigenvectors) {
  // f = 50 (x c + y s)^2 + 0.5 (-x s + y c)^2: H = R diag(100, 1) R^T with R at 35 degrees, so
  // the metric's small size is along (c, s) with anisotropy sqrt(100 / 1) = 10 (M ~ |H|).
  const double th = 35.0 * std::numbers::pi / 180.0;
  const Mesh m = perturbed_grid(12, 0.2);
  std::vector<double> vals;
  for (Vec2 p : m.xy) {
    const double u = p.x * std::cos(th) + p.y * std::sin(th);
    const double w = -p.x * std::sin(th) + p.y * std::cos(th);
    vals.push_back(50.0 * u * u + 0.5 * w * w);
  }
  LpMetricOptions opt;
  auto metric = lp_metric(m, vals, opt);
  ASSERT_TRUE(metric);
  for (const Metric2& q : *metric) {
    const SymEigen e = q.eigen();
    EXPECT_NEAR(std::abs(e.v1.x * std::cos(th) + e.v1.y * std::sin(th)), 1.0, 1e-9);
    EXPECT_NEAR(q.anisotropy(), 10.0, 1e-6);
  }
  // A varying Hessian: f = (x^2 + y^2)^2 has radial eigenvector 12 r^2, tangential 4 r^2.
  const Mesh fine = perturbed_grid(40, 0.2);
  auto vf = sample(fine, [](Vec2 p) {
    const double r2 = p.x * p.x + p.y * p.y;
    return r2 * r2;
  });
  auto mf = lp_metric(fine, vf, opt);
  ASSERT_TRUE(mf);
  int checked = 0;
  double worst_angle = 0.0, worst_aniso = 0.0;
  for (std::size_t v = 0; v < fine.xy.size(); ++v) {
    const Vec2 p = fine.xy[v];
    // interior (the boundary patches are one-sided there), away from H = 0 at 0
    if (norm(p) < 0.3 || p.x < 0.06 || p.y < 0.06 || p.x > 0.94 || p.y > 0.94) continue;
    const SymEigen e = (*mf)[v].eigen();
    const double c = std::abs(dot(e.v1, normalized(p)));
    ++checked;
    worst_angle = std::max(worst_angle, std::acos(std::min(1.0, c)) * 180 / std::numbers::pi);
    worst_aniso = std::max(worst_aniso, std::abs((*mf)[v].anisotropy() / std::sqrt(3.0) - 1));
  }
  // Least squares on irregular patches is first-order for a quartic (error O(h f3)): measured
  // worst 2.2 degrees and 10% here (n = 40, perturbation 0.2).
  EXPECT_LT(worst_angle, 4.0);
  EXPECT_LT(worst_aniso, 0.15);
  EXPECT_GT(checked, 1000);
}

TEST(LpMetric, ZeroHessianGivesUniformMetricOfTargetComplexity) {
  const Mesh m = perturbed_grid(6, 0.2);
  auto vals = sample(m, [](Vec2 p) { return 2.0 - p.x + 0.5 * p.y; });
  LpMetricOptions opt;
  opt.complexity = 400.0;
  auto metric = lp_metric(m, vals, opt);
  ASSERT_TRUE(metric);
  // Rounding leaves a ~1e-14 Hessian; after the 1e-12 relative floor the metric is still
  // isotropic-ish and bounded; its complexity is N (no clipping with the default bounds).
  EXPECT_NEAR(metric_complexity(m, *metric), 400.0, 400.0 * 1e-9);
  // Exactly zero Hessians: exactly uniform isotropic, h = 1 / sqrt(N) on the unit square.
  std::vector<Sym2> zero(m.xy.size());
  auto u = lp_metric_from_hessians(m, zero, opt);
  ASSERT_TRUE(u);
  for (const Metric2& q : *u) {
    EXPECT_NEAR(q.m11(), 400.0, 1e-9);
    EXPECT_NEAR(q.m12(), 0.0, 1e-12);
    EXPECT_NEAR(q.m22(), 400.0, 1e-9);
  }
}

TEST(LpMetric, ClippingBoundsSizesAndAnisotropy) {
  const Mesh m = perturbed_grid(20, 0.2);
  // Strongly anisotropic and partly flat: f = exp(8x) (Hessian rank one, zero along y).
  auto vals = sample(m, [](Vec2 p) { return std::exp(8.0 * p.x); });
  LpMetricOptions opt;
  opt.complexity = 1e4;
  opt.hmin = 0.004;
  opt.hmax = 0.2;
  opt.max_anisotropy = 20.0;
  auto metric = lp_metric(m, vals, opt);
  ASSERT_TRUE(metric);
  double amax = 0;
  for (const Metric2& q : *metric) {
    EXPECT_GE(q.h_min(), 0.004 * (1 - 1e-9));
    EXPECT_LE(q.h_max(), 0.2 * (1 + 1e-9));
    amax = std::max(amax, q.anisotropy());
    EXPECT_LE(q.anisotropy(), 20.0 * (1 + 1e-9));
  }
  EXPECT_GT(amax, 19.0);  // the bound is reached: the test can fail
}

TEST(LpMetric, BadOptionsAndInputs) {
  const Mesh m = unit_square_grid(4);
  const auto vals = sample(m, quadratic);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    LpMetricOptions opt;
    const char* mentions;
  };
  std::vector<Case> cases;
  auto with = [](auto f) {
    LpMetricOptions o;
    f(o);
    return o;
  };
  cases.push_back({with([](auto& o) { o.p = -1; }), "p ="});
  cases.push_back({with([&](auto& o) { o.p = nan; }), "p ="});
  cases.push_back({with([](auto& o) { o.complexity = 0; }), "complexity"});
  cases.push_back({with([&](auto& o) { o.complexity = nan; }), "complexity"});
  cases.push_back({with([](auto& o) { o.hmin = 0; }), "hmin"});
  cases.push_back({with([](auto& o) { o.hmax = 1e-9; }), "hmax"});
  cases.push_back({with([](auto& o) { o.max_anisotropy = 0.5; }), "max_anisotropy"});
  for (const Case& c : cases) {
    auto r = lp_metric(m, vals, c.opt);
    ASSERT_FALSE(r) << c.mentions;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find(c.mentions), std::string::npos) << r.status().message();
  }
  std::vector<double> bad = vals;
  bad[7] = std::numeric_limits<double>::infinity();
  auto r = lp_metric(m, bad, {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.status().message().find("vertex 7"), std::string::npos);
  EXPECT_FALSE(lp_metric(m, std::span<const double>(vals).first(3), {}));
  std::vector<Sym2> hs(m.xy.size());
  hs[2].b = nan;
  auto rh = lp_metric_from_hessians(m, hs, {});
  ASSERT_FALSE(rh);
  EXPECT_NE(rh.status().message().find("vertex 2"), std::string::npos);
}

TEST(IntersectMetrics, VertexWiseIntersection) {
  std::vector<Metric2> a = {Metric2::isotropic(0.1), Metric2::from_sizes(0.5, 0.01, 0.0)};
  std::vector<Metric2> b = {Metric2::from_sizes(0.2, 0.05, 0.3), Metric2::isotropic(0.02)};
  std::vector<std::vector<Metric2>> fields = {a, b};
  auto r = intersect_metrics(fields);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->size(), 2u);
  EXPECT_NEAR((*r)[0].h_max(), 0.1, 1e-12);
  EXPECT_NEAR((*r)[0].h_min(), 0.05, 1e-12);
  EXPECT_NEAR((*r)[1].h_max(), 0.02, 1e-12);
  EXPECT_NEAR((*r)[1].h_min(), 0.01, 1e-12);
  std::vector<std::vector<Metric2>> single = {a};
  auto one = intersect_metrics(single);
  ASSERT_TRUE(one);
  EXPECT_EQ((*one)[1], a[1]);
  EXPECT_FALSE(intersect_metrics({}));
  std::vector<std::vector<Metric2>> mismatch = {a, {b[0]}};
  auto e = intersect_metrics(mismatch);
  ASSERT_FALSE(e);
  EXPECT_NE(e.status().message().find("field 1"), std::string::npos);
}

}  // namespace
}  // namespace amesh
