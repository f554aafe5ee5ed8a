#include "amesh/quality/quality_report.h"

#include <chrono>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "amesh/quality/quality_internal.h"
#include "quality_test_util.h"

namespace amesh {
namespace {

using testing_util::ConstantField;
constexpr double kSqrt2 = std::numbers::sqrt2;
constexpr double kSqrt3 = std::numbers::sqrt3;

// The unit square split along (0,0)-(1,1): two right isosceles triangles.
Mesh square_pair() {
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.tri = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(QualityReport, RightIsoscelesPairAnglesAreExact) {
  const QualityReport r = compute_quality(square_pair(), ConstantField(Metric2::isotropic(0.5)));
  EXPECT_EQ(r.vertices, 4);
  EXPECT_EQ(r.triangles, 2);
  EXPECT_EQ(r.quads, 0);
  // 6 corners: four 45 degree ones in [40, 50), two right angles in [90, 100).
  std::array<std::int64_t, 18> expect{};
  expect[4] = 4;
  expect[9] = 2;
  EXPECT_EQ(r.angles.hist10, expect);
  EXPECT_DOUBLE_EQ(r.angles.pct_gt120, 0.0);
  EXPECT_DOUBLE_EQ(r.angles.pct_gt150, 0.0);
  EXPECT_DOUBLE_EQ(r.angles.pct_gt160, 0.0);
  EXPECT_DOUBLE_EQ(r.angles.pct_70_100, 100.0 / 3.0);
  EXPECT_NEAR(r.angles.min, 45.0, 1e-12);
  EXPECT_NEAR(r.angles.max, 90.0, 1e-12);
  // JSON percentages rounded to 4 decimals as evaluate.py.
  const auto j = nlohmann::json::parse(to_json(r));
  EXPECT_DOUBLE_EQ(j["angles"]["hist10_pct"][4].get<double>(), 66.6667);
  EXPECT_DOUBLE_EQ(j["angles"]["hist10_pct"][9].get<double>(), 33.3333);
  EXPECT_EQ(j["angles"]["hist10_counts"][9].get<int>(), 2);
}

TEST(QualityReport, ConstantMetricLengthsAndQualityInClosedForm) {
  // M = I / 0.6^2: the sides have metric length 5/3, the diagonal 5 sqrt2 / 3.
  const QualityReport r = compute_quality(square_pair(), ConstantField(Metric2::isotropic(0.6)));
  EXPECT_EQ(r.edges, 5);
  EXPECT_EQ(r.boundary_edges, 4);
  const double side = 5.0 / 3.0, diag = side * kSqrt2;
  const double mean = (4 * side + diag) / 5.0;
  const double var = (4.0 * (side - mean) * (side - mean) + (diag - mean) * (diag - mean)) / 5;
  EXPECT_EQ(r.edge_length.n, 5);
  EXPECT_NEAR(r.edge_length.mean, mean, 1e-14);
  EXPECT_NEAR(r.edge_length.median, side, 1e-14);
  EXPECT_NEAR(r.edge_length.min, side, 1e-14);
  EXPECT_NEAR(r.edge_length.max, diag, 1e-14);
  EXPECT_NEAR(r.edge_length.std, std::sqrt(var), 1e-14);
  EXPECT_DOUBLE_EQ(r.edge_length.pct_unit, 0.0);
  EXPECT_DOUBLE_EQ(r.edge_length.pct_lt_half, 0.0);
  EXPECT_DOUBLE_EQ(r.edge_length.pct_gt_2, 20.0);  // the diagonal only
  ASSERT_EQ(r.edge_length.longer_than_2.size(), 1u);
  EXPECT_EQ(r.edge_length.longer_than_2[0], (std::array<Index, 2>{0, 2}));
  // h = 0.8: sides 1.25 (in [1/sqrt2, sqrt2]), diagonal 1.77.
  const QualityReport r8 = compute_quality(square_pair(), ConstantField(Metric2::isotropic(0.8)));
  EXPECT_DOUBLE_EQ(r8.edge_length.pct_unit, 80.0);
  EXPECT_DOUBLE_EQ(r8.edge_length.pct_gt_2, 0.0);
  EXPECT_TRUE(r8.edge_length.longer_than_2.empty());
  // h = 0.4: all five (sides 2.5, diagonal 3.54), each once with its smaller vertex first.
  const QualityReport r4 = compute_quality(square_pair(), ConstantField(Metric2::isotropic(0.4)));
  ASSERT_EQ(r4.edge_length.longer_than_2.size(), 5u);
  for (const auto& e : r4.edge_length.longer_than_2) EXPECT_LT(e[0], e[1]);
  // Right isosceles: Q = 4 sqrt3 (0.5 * 4) / (4 + 4 + 8) = sqrt3 / 2, whatever the scale.
  EXPECT_NEAR(r.quality.mean, kSqrt3 / 2, 1e-14);
  EXPECT_NEAR(r.quality.min, kSqrt3 / 2, 1e-14);
  EXPECT_NEAR(r.quality.median, kSqrt3 / 2, 1e-14);
  EXPECT_DOUBLE_EQ(r.quality.pct_lt_half, 0.0);
  EXPECT_DOUBLE_EQ(r.quality.pct_lt_08, 0.0);
  // Isotropic: no edge is anisotropic.
  EXPECT_EQ(r.alignment.n_aniso_edges, 0);
  const auto j = nlohmann::json::parse(to_json(r));
  EXPECT_TRUE(j["alignment"]["mean_dev_deg"].is_null());
  // Validity of a good mesh.
  EXPECT_TRUE(r.validity.ok) << r.validity.first_problem;
  EXPECT_TRUE(r.validity.orientation_consistent);
  EXPECT_TRUE(r.validity.area_ok);
  EXPECT_DOUBLE_EQ(r.validity.area_sum, 1.0);
  EXPECT_DOUBLE_EQ(r.validity.domain_area, 1.0);
  EXPECT_DOUBLE_EQ(r.validity.min_abs_area, 0.5);
  EXPECT_EQ(r.validity.n_pos, 2);
  EXPECT_TRUE(r.validity.first_problem.empty());
}

TEST(QualityReport, EquilateralInAnisotropicMetricHasUnitQuality) {
  // M = diag(1, 100): the physical triangle (0,0) (1,0) (1/2, sqrt3/20) is the image of the
  // unit equilateral triangle; every metric edge length is 1 and Q = 1.
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {0.5, kSqrt3 / 20}};
  m.tri = {{0, 1, 2}};
  const QualityReport r = compute_quality(m, ConstantField(Metric2(1.0, 0.0, 100.0)));
  EXPECT_NEAR(r.quality.mean, 1.0, 1e-14);
  EXPECT_NEAR(r.edge_length.mean, 1.0, 1e-14);
  EXPECT_NEAR(r.edge_length.max, 1.0, 1e-14);
  EXPECT_DOUBLE_EQ(r.edge_length.pct_unit, 100.0);
  // Anisotropy 10: all edges count. The base runs along an eigenvector (0 degrees); the two
  // legs make atan(sqrt3 / 10) with it.
  const double leg = std::atan(kSqrt3 / 10) * 180 / std::numbers::pi;
  EXPECT_EQ(r.alignment.n_aniso_edges, 3);
  EXPECT_DOUBLE_EQ(r.alignment.pct_aniso_edges, 100.0);
  EXPECT_NEAR(r.alignment.mean_dev_deg, 2 * leg / 3, 1e-10);
  EXPECT_NEAR(r.alignment.median_dev_deg, leg, 1e-10);
  EXPECT_DOUBLE_EQ(r.alignment.pct_within_10deg, 100.0);  // leg = 9.83 degrees
}

TEST(QualityReport, AxisEdgesAreAlignedWithDiagonalAnisotropicMetric) {
  const QualityReport r = compute_quality(square_pair(), ConstantField(Metric2(1.0, 0.0, 100.0)));
  EXPECT_EQ(r.alignment.n_aniso_edges, 5);
  // Four axis edges at 0 degrees, the diagonal at 45.
  EXPECT_NEAR(r.alignment.median_dev_deg, 0.0, 1e-12);
  EXPECT_NEAR(r.alignment.mean_dev_deg, 9.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.alignment.pct_within_10deg, 80.0);
  // A threshold above the anisotropy (10) selects nothing.
  QualityOptions o;
  o.aniso_threshold = 10.5;
  EXPECT_EQ(compute_quality(square_pair(), ConstantField(Metric2(1.0, 0.0, 100.0)), o)
                .alignment.n_aniso_edges,
            0);
}

TEST(QualityReport, RotatedMetricAlignsRotatedEdges) {
  // The square pair rotated by 30 degrees under a metric with its eigenvectors at 30 degrees.
  const double th = std::numbers::pi / 6, c = std::cos(th), s = std::sin(th);
  Mesh m = square_pair();
  for (Vec2& p : m.xy) p = {c * p.x - s * p.y, s * p.x + c * p.y};
  const QualityReport r = compute_quality(m, ConstantField(Metric2::from_sizes(0.1, 0.01, th)));
  EXPECT_EQ(r.alignment.n_aniso_edges, 5);
  EXPECT_NEAR(r.alignment.median_dev_deg, 0.0, 1e-9);
  EXPECT_NEAR(r.alignment.mean_dev_deg, 9.0, 1e-9);
  EXPECT_TRUE(r.validity.ok);
}

TEST(QualityReport, StraightAngleGoesInTheClosedLastBin) {
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {2, 0}};
  m.tri = {{0, 1, 2}};
  const QualityReport r = compute_quality(m, ConstantField(Metric2()));
  EXPECT_EQ(r.angles.hist10[0], 2);
  EXPECT_EQ(r.angles.hist10[17], 1);
  EXPECT_DOUBLE_EQ(r.angles.max, 180.0);
  EXPECT_EQ(r.validity.n_zero_area, 1);
  EXPECT_FALSE(r.validity.ok);
  EXPECT_NE(r.validity.first_problem.find("zero area"), std::string::npos);
  EXPECT_DOUBLE_EQ(r.quality.mean, 0.0);
}

TEST(QualityReport, QuadEdgesCountButNotQuadAngles) {
  // A unit quad and a triangle beside it: 6 unique edges, 5 on the boundary, area 1.5.
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 0}};
  m.quad = {{0, 1, 2, 3}};
  m.tri = {{1, 4, 2}};
  const QualityReport r = compute_quality(m, ConstantField(Metric2()));
  EXPECT_EQ(r.edges, 6);
  EXPECT_EQ(r.boundary_edges, 5);
  EXPECT_DOUBLE_EQ(r.validity.area_sum, 1.5);
  EXPECT_DOUBLE_EQ(r.validity.domain_area, 1.5);
  EXPECT_TRUE(r.validity.ok) << r.validity.first_problem;
  EXPECT_EQ(r.validity.n_pos, 3);  // the triangle and the quad's two halves
  std::int64_t corners = 0;
  for (auto c : r.angles.hist10) corners += c;
  EXPECT_EQ(corners, 3);
  // Lengths 1 x 5 and sqrt2 (the triangle's hypotenuse): median 1, mean (5 + sqrt2) / 6.
  EXPECT_NEAR(r.edge_length.mean, (5 + kSqrt2) / 6, 1e-14);
  EXPECT_NEAR(r.edge_length.median, 1.0, 1e-14);
  const auto ma = element_max_angle(m);
  ASSERT_EQ(ma.size(), 2u);
  EXPECT_NEAR(ma[0], 90.0, 1e-12);  // the triangle
  EXPECT_NEAR(ma[1], 90.0, 1e-12);  // the quad
  const auto q = element_metric_quality(m, ConstantField(Metric2()));
  EXPECT_NEAR(q[0], kSqrt3 / 2, 1e-14);
  EXPECT_NEAR(q[1], kSqrt3 / 2, 1e-14);
}

TEST(QualityReport, HoleAreaIsSubtracted) {
  // A 3x3 grid of unit cells with the middle one missing: area 8, boundary 12 + 4 edges.
  Mesh m;
  for (int j = 0; j <= 3; ++j)
    for (int i = 0; i <= 3; ++i) m.xy.push_back({double(i), double(j)});
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      if (i == 1 && j == 1) continue;
      const Index a = j * 4 + i;
      m.quad.push_back({a, a + 1, a + 5, a + 4});
    }
  const QualityReport r = compute_quality(m, ConstantField(Metric2()));
  EXPECT_DOUBLE_EQ(r.validity.domain_area, 8.0);
  EXPECT_TRUE(r.validity.area_ok);
  EXPECT_EQ(r.boundary_edges, 16);
  EXPECT_TRUE(r.validity.ok);
}

TEST(QualityReport, InvertedTriangleIsReported) {
  Mesh m = square_pair();
  m.tri[1] = {0, 3, 2};  // clockwise
  const QualityReport r = compute_quality(m, ConstantField(Metric2()));
  EXPECT_FALSE(r.validity.orientation_consistent);
  EXPECT_FALSE(r.validity.ok);
  EXPECT_EQ(r.validity.n_neg, 1);
  EXPECT_NE(r.validity.first_problem.find("triangle 1"), std::string::npos)
      << r.validity.first_problem;
}

TEST(QualityReport, OverlapFailsTheAreaCheck) {
  // Two positive triangles over the same region: areas sum to 1, the boundary encloses 0.5.
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {1, 1}, {0, 0.5}};
  m.tri = {{0, 1, 2}, {0, 1, 2}};
  QualityReport r = compute_quality(m, ConstantField(Metric2()));
  EXPECT_FALSE(r.validity.area_ok);
  EXPECT_FALSE(r.validity.ok);
  EXPECT_EQ(r.validity.unused_vertices, 1);
  EXPECT_EQ(r.boundary_edges, 0);  // every edge appears twice
}

TEST(QualityReport, DuplicateAndNonManifold) {
  Mesh m = square_pair();
  m.xy.push_back({1.0, 1.0 + 1e-14});  // within 1e-12 of vertex 2
  m.tri.push_back({0, 1, 4});
  const QualityReport r = compute_quality(m, ConstantField(Metric2()));
  EXPECT_EQ(r.validity.duplicate_vertices, 1);
  EXPECT_FALSE(r.validity.ok);
  Mesh n = square_pair();
  n.xy.push_back({2.0, 2.0});
  n.tri.push_back({0, 4, 2});  // a third element on the diagonal (0, 2)
  const QualityReport s = compute_quality(n, ConstantField(Metric2()));
  EXPECT_EQ(s.validity.nonmanifold_edges, 1);
  EXPECT_FALSE(s.validity.ok);
}

TEST(QualityReport, OutOfRangeIndexIsAProblemNotACrash) {
  Mesh m = square_pair();
  m.tri.push_back({0, 1, 7});
  m.quad.push_back({0, 1, 2, -1});
  const QualityReport r = compute_quality(m, ConstantField(Metric2()));
  EXPECT_FALSE(r.validity.ok);
  EXPECT_EQ(r.validity.bad_indices, 2);
  EXPECT_NE(r.validity.first_problem.find("triangle 2: vertex index 7"), std::string::npos)
      << r.validity.first_problem;
  EXPECT_EQ(r.edge_length.n, 0);
  const auto j = nlohmann::json::parse(to_json(r));  // still valid JSON
  EXPECT_FALSE(j["valid"]["ok"].get<bool>());
  const auto ma = element_max_angle(m);
  EXPECT_TRUE(std::isnan(ma[2]));
  EXPECT_FALSE(to_text(r).empty());
}

TEST(QualityReport, EmptyMeshGivesZerosAndNulls) {
  const QualityReport r = compute_quality(Mesh{}, ConstantField(Metric2()));
  EXPECT_EQ(r.edges, 0);
  const auto j = nlohmann::json::parse(to_json(r));
  EXPECT_TRUE(j["edge_len_metric"]["mean"].is_null());
  EXPECT_TRUE(j["angles"]["min"].is_null());
}

TEST(QualityInternal, UniqueEdgesSortedWithCounts) {
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 0}};
  m.quad = {{0, 1, 2, 3}};
  m.tri = {{1, 4, 2}};
  const auto et = quality_internal::unique_edges(m);
  const std::vector<std::array<Index, 2>> expect = {{0, 1}, {0, 3}, {1, 2}, {1, 4}, {2, 3}, {2, 4}};
  EXPECT_EQ(et.edges, expect);
  EXPECT_EQ(et.count, (std::vector<std::int32_t>{1, 1, 2, 1, 1, 1}));
  // (0,3) is run 3 -> 0 by the quad; (2,4) runs 4 -> 2 in the triangle.
  EXPECT_EQ(et.reversed, (std::vector<std::uint8_t>{0, 1, 0, 0, 0, 1}));
}

TEST(QualityInternal, GaussNodesIntegratePolynomialsExactly) {
  for (int n = 1; n <= 16; ++n) {
    const auto g = quality_internal::gauss_nodes(n);
    for (int k = 0; k < 2 * n; ++k) {  // exact for degree <= 2n - 1
      double s = 0;
      for (int i = 0; i < n; ++i) s += g.w[i] * std::pow(g.t[i], k);
      EXPECT_NEAR(s, 1.0 / (k + 1), 1e-14) << "n=" << n << " k=" << k;
    }
  }
  // numpy's leggauss(8) first node, mapped to [0, 1].
  EXPECT_NEAR(quality_internal::gauss_nodes(8).t[0], 0.019855071751231912, 1e-16);
}

TEST(QualityInternal, MedianAsNumpy) {
  EXPECT_DOUBLE_EQ(quality_internal::median_of({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(quality_internal::median_of({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(quality_internal::median_of({}), 0.0);
}

TEST(QualityReport, ThreadsDoNotChangeTheFigures) {
  const Mesh m = testing_util::jittered_square(150, 0.3, 0.1, 3);
  testing_util::ChiField f(0.0027);
  QualityOptions one, four;
  one.threads = 1;
  four.threads = 4;
  const QualityReport a = compute_quality(m, f, one), b = compute_quality(m, f, four);
  EXPECT_EQ(a.edge_length.mean, b.edge_length.mean);
  EXPECT_EQ(a.edge_length.median, b.edge_length.median);
  EXPECT_EQ(a.quality.mean, b.quality.mean);
  EXPECT_EQ(a.alignment.mean_dev_deg, b.alignment.mean_dev_deg);
}

TEST(QualityReport, LargeMeshIsFast) {
  // ~250k vertices, chi metric: well under a second in a release-ish build.
  const Mesh m = testing_util::jittered_square(500, 0.2, 0.0, 5);
  testing_util::ChiField f(0.0027);
  const auto t0 = std::chrono::steady_clock::now();
  const QualityReport r = compute_quality(m, f);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.vertices, 501 * 501);
  EXPECT_TRUE(r.validity.ok) << r.validity.first_problem;
  RecordProperty("seconds", std::to_string(s));
  EXPECT_LT(s, 10.0);  // generous: sanitizer builds and shared cores
}

}  // namespace
}  // namespace amesh
