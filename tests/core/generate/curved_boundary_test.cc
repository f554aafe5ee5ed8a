// Curved walls (Domain geometry, AdaptOptions::hausd and ::reconstruct): boundary points on the
// true curve, corners and refs kept, the Hausdorff bound, and the solver loop of the issue
// "a geometry that survives every adaptation" (a square with a circular hole of radius 0.3,
// adapted again and again on its own output with a uniform size alternating 0.1 and 0.2).
//
// The loop tests print one line per call (radius range of the hole's vertices, area error); the
// table of docs/geometry.md is their output.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "amesh/generate/adapt.h"
#include "amesh/generate/boundary.h"
#include "amesh/generate/reconstruct.h"
#include "amesh/geometry/curve.h"
#include "gen_test_util.h"

namespace amesh {
namespace {

using geometry::Curve;
constexpr double kPi = std::numbers::pi;
constexpr Vec2 kCentre{0.5, 0.5};
constexpr double kRadius = 0.3;
constexpr std::int32_t kHoleRef = 5;

std::vector<Curve> square_curves() {
  return {Curve::segment({0, 0}, {1, 0}, 1), Curve::segment({1, 0}, {1, 1}, 2),
          Curve::segment({1, 1}, {0, 1}, 3), Curve::segment({0, 1}, {0, 0}, 4)};
}

Domain hole_geometry() {
  auto d = Domain::from_curves({square_curves(), {Curve::circle(kCentre, kRadius, kHoleRef)}});
  EXPECT_TRUE(d.has_value()) << d.status().to_string();
  return *d;
}

// The starting point: the square and the hole as a 400-gon, no geometry.
Domain hole_polygon(int n = 400) {
  Domain d = Domain::unit_square();
  BoundaryLoop h;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    h.points.push_back({kCentre.x + kRadius * std::cos(a), kCentre.y + kRadius * std::sin(a)});
  }
  h.edge_refs.assign(static_cast<std::size_t>(n), kHoleRef);
  d.loops.push_back(h);
  return d;
}

double mesh_area(const Mesh& m) {
  double a = 0;
  for (const auto& t : m.tri) a += 0.5 * cross(m.xy[t[1]] - m.xy[t[0]], m.xy[t[2]] - m.xy[t[0]]);
  for (const auto& q : m.quad) {
    a += 0.5 * cross(m.xy[q[1]] - m.xy[q[0]], m.xy[q[2]] - m.xy[q[0]]);
    a += 0.5 * cross(m.xy[q[2]] - m.xy[q[0]], m.xy[q[3]] - m.xy[q[0]]);
  }
  return a;
}

struct HoleStats {
  double rmin = INFINITY, rmax = 0;
  double area_error = 0;  // mesh area - true area
  double segments = 0;    // sum over the hole's edges of the circular segment cut by the chord
  double chord_sag = 0;   // sum of chord x sag over the hole's edges
  double max_sag = 0;
  int hole_edges = 0;
};

HoleStats hole_stats(const Mesh& m) {
  HoleStats s;
  for (std::size_t e = 0; e < m.edge.size(); ++e) {
    if (m.edge_ref[e] != kHoleRef) continue;
    ++s.hole_edges;
    const Vec2 a = m.xy[m.edge[e][0]], b = m.xy[m.edge[e][1]];
    for (Vec2 p : {a, b}) {
      s.rmin = std::min(s.rmin, norm(p - kCentre));
      s.rmax = std::max(s.rmax, norm(p - kCentre));
    }
    const double c = norm(b - a);
    const double theta = 2 * std::asin(std::min(1.0, c / (2 * kRadius)));
    const double sag = kRadius - std::sqrt(kRadius * kRadius - 0.25 * c * c);
    s.segments += 0.5 * kRadius * kRadius * (theta - std::sin(theta));
    s.chord_sag += c * sag;
    s.max_sag = std::max(s.max_sag, sag);
  }
  s.area_error = mesh_area(m) - (1.0 - kPi * kRadius * kRadius);
  return s;
}

enum class Mode { kGeometry, kChords, kReconstruct };

// `calls` adaptations, each of the previous output (its boundary is the next domain, except with
// the geometry, which is sent every time), uniform size 0.1 on odd calls and 0.2 on even ones.
std::vector<HoleStats> hole_loop(Mode mode, int calls, const char* name) {
  std::vector<HoleStats> out;
  Mesh prev;
  for (int k = 1; k <= calls; ++k) {
    const double h = k % 2 == 1 ? 0.1 : 0.2;
    AdaptInput in;
    if (mode == Mode::kGeometry) {
      in.domain = hole_geometry();
    } else if (k == 1) {
      in.domain = hole_polygon();
    } else {
      auto d = Domain::from_mesh_boundary(prev);
      EXPECT_TRUE(d.has_value()) << d.status().to_string();
      if (!d) return out;
      in.domain = *d;
    }
    in.metric = test::constant_field(Metric2::isotropic(h));
    AdaptOptions o;
    o.reconstruct = mode == Mode::kReconstruct;
    auto r = adapt(in, o);
    EXPECT_TRUE(r.has_value()) << r.status().to_string();
    if (!r) return out;
    EXPECT_TRUE(r->report.validity.ok) << r->report.validity.first_problem;
    out.push_back(hole_stats(r->mesh));
    const HoleStats& s = out.back();
    std::printf("[%s] call %2d h %.1f: %4d hole edges, radius %.5f-%.5f, area error %.2e\n", name,
                k, h, s.hole_edges, s.rmin, s.rmax, std::abs(s.area_error));
    prev = std::move(r->mesh);
  }
  return out;
}

TEST(CurvedBoundary, DiscretisedPointsLieOnTheCurves) {
  // An arc, a spline and segments in one loop; a circle as a hole.
  auto top = Curve::arc_through({1, 1}, {0.5, 1.2}, {0, 1}, 3);
  ASSERT_TRUE(top.has_value());
  auto right = Curve::spline({{1, 0}, {1.1, 0.3}, {0.95, 0.7}, {1, 1}}, false,
                             geometry::SplineParam::kCentripetal, 2);
  ASSERT_TRUE(right.has_value());
  std::vector<Curve> outer = {Curve::segment({0, 0}, {1, 0}, 1), *right, *top,
                              Curve::segment({0, 1}, {0, 0}, 4)};
  auto dom = Domain::from_curves({outer, {Curve::circle({0.5, 0.5}, 0.2, 5)}});
  ASSERT_TRUE(dom.has_value()) << dom.status().to_string();
  ASSERT_TRUE(dom->validate().ok()) << dom->validate().to_string();
  test::Ctx c(test::constant_field(Metric2::isotropic(0.05)));
  auto bp = gen::discretize_boundary(*dom, c.ctx);
  ASSERT_TRUE(bp.has_value()) << bp.status().to_string();
  std::vector<const Curve*> by_ref(6, nullptr);
  for (const Curve& k : outer) by_ref[static_cast<std::size_t>(k.ref())] = &k;
  const Curve hole = dom->loops[1].curves[0];
  by_ref[5] = &hole;
  int corners = 0;
  for (std::uint8_t f : bp->corner) corners += f;
  EXPECT_EQ(corners, 4);  // the outer loop's four curve ends; the circle has none
  for (std::size_t e = 0; e < bp->edges.size(); ++e) {
    const std::int32_t ref = bp->edge_ref[e];
    ASSERT_TRUE(ref >= 1 && ref <= 5);
    for (Index v : bp->edges[e]) {
      const double d = by_ref[static_cast<std::size_t>(ref)]->project(bp->xy[v]).distance;
      EXPECT_LT(d, 1e-12) << "ref " << ref << " vertex " << v;
    }
    // Unit in the metric (0.05), within the rounding of the counts.
    const double len = norm(bp->xy[bp->edges[e][1]] - bp->xy[bp->edges[e][0]]);
    EXPECT_GT(len, 0.05 * 0.6);
    EXPECT_LT(len, 0.05 * 1.3);
  }
}

TEST(CurvedBoundary, ReversedLoopsAreOrientedAndStayOnTheCurve) {
  // The outer loop given clockwise, the hole counter-clockwise: both get reversed.
  std::vector<Curve> outer;
  for (const Curve& k : square_curves()) outer.insert(outer.begin(), k.reversed());
  auto dom = Domain::from_curves({outer, {Curve::circle(kCentre, kRadius, kHoleRef)}});
  ASSERT_TRUE(dom.has_value());
  auto r = adapt({*dom, test::constant_field(Metric2::isotropic(0.1))});
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  EXPECT_TRUE(r->report.validity.ok) << r->report.validity.first_problem;
  EXPECT_EQ(r->mesh.corners.size(), 4u);
  const HoleStats s = hole_stats(r->mesh);
  EXPECT_GT(s.hole_edges, 10);
  EXPECT_NEAR(s.rmin, kRadius, 1e-12);
  EXPECT_NEAR(s.rmax, kRadius, 1e-12);
  EXPECT_GT(s.area_error, 0);  // the polygon is inscribed: the mesh covers a little more
}

TEST(CurvedBoundary, LaterStagesKeepTheBoundaryOnTheCurves) {
  // Smoothing, quad merging, gradation (a first mesh, then the final one) and the scaffold
  // (beyond 10k vertices) never move a boundary vertex off its curve.
  struct Case {
    double h;
    bool smoothing, quads;
    double gradation;
  };
  for (const Case& k : {Case{0.02, true, true, 1.5}, Case{0.006, false, false, 0.0}}) {
    AdaptOptions o;
    o.smoothing = k.smoothing;
    o.quad_dominant = k.quads;
    o.gradation = k.gradation;
    auto r = adapt({hole_geometry(), test::constant_field(Metric2::isotropic(k.h))}, o);
    ASSERT_TRUE(r.has_value()) << r.status().to_string();
    EXPECT_TRUE(r->report.validity.ok) << r->report.validity.first_problem;
    if (k.quads) {
      EXPECT_GT(r->mesh.quad.size(), 0u);
    }
    const HoleStats s = hole_stats(r->mesh);
    EXPECT_GT(s.hole_edges, 60);
    EXPECT_NEAR(s.rmin, kRadius, 1e-12) << k.h;
    EXPECT_NEAR(s.rmax, kRadius, 1e-12) << k.h;
    EXPECT_NEAR(s.area_error, s.segments, 1e-12) << k.h;
  }
}

TEST(CurvedBoundary, ValidationNamesLoopAndCurve) {
  auto bad = Domain::from_curves({{Curve::segment({0, 0}, {1, 0}), Curve::segment({1, 0}, {1, 1}),
                                   Curve::segment({1, 1}, {0, 0.5})}});
  ASSERT_TRUE(bad.has_value());
  const Status st = bad->validate();
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("loop 0 curve 2"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("not closed"), std::string::npos) << st.message();
  auto open = Domain::from_curves({{Curve::arc({0, 0}, 1, 0, 1.0)}});
  ASSERT_TRUE(open.has_value());
  EXPECT_NE(open->validate().message().find("loop 0 curve 0"), std::string::npos);
  auto zero = Domain::from_curves({{Curve::circle({0, 0}, 1)}, {Curve::segment({0, 0}, {0, 0})}});
  ASSERT_FALSE(zero.has_value());
  EXPECT_NE(zero.status().message().find("loop 1 curve 0"), std::string::npos);
}

TEST(CurvedBoundary, HausdorffBoundsTheSag) {
  // A coarse metric (size 0.5) around a hole of radius 0.3: without hausd, a few long chords;
  // with hausd, every chord within it of the circle.
  const Domain dom = hole_geometry();
  for (double hausd : {0.0, 0.002, 0.0005}) {
    AdaptOptions o;
    o.hausd = hausd;
    auto r = adapt({dom, test::constant_field(Metric2::isotropic(0.5))}, o);
    ASSERT_TRUE(r.has_value()) << r.status().to_string();
    EXPECT_TRUE(r->report.validity.ok);
    const HoleStats s = hole_stats(r->mesh);
    EXPECT_NEAR(s.rmin, kRadius, 1e-12);
    if (hausd == 0.0) {
      EXPECT_GT(s.max_sag, 0.01);
    } else {
      // The rounding of the count lets an edge be up to ~1.5 times the size: sag x 2.25.
      EXPECT_LT(s.max_sag, 2.25 * hausd) << hausd;
      EXPECT_GT(s.max_sag, 0.25 * hausd) << hausd;
    }
  }
  // The default (0.01 x the diagonal) applies to curves only: a polygon's mesh is unchanged.
  AdaptOptions off;
  off.hausd = 0.0;
  auto a = adapt({hole_polygon(40), test::constant_field(Metric2::isotropic(0.3))});
  auto b = adapt({hole_polygon(40), test::constant_field(Metric2::isotropic(0.3))}, off);
  ASSERT_TRUE(a.has_value() && b.has_value());
  EXPECT_EQ(a->mesh.xy, b->mesh.xy);
}

TEST(CurvedBoundary, HoleLoopWithGeometryKeepsTheCircle) {
  const std::vector<HoleStats> st = hole_loop(Mode::kGeometry, 7, "geometry");
  ASSERT_EQ(st.size(), 7u);
  for (std::size_t k = 0; k < st.size(); ++k) {
    const HoleStats& s = st[k];
    EXPECT_NEAR(s.rmin, kRadius, 1e-12) << "call " << k + 1;
    EXPECT_NEAR(s.rmax, kRadius, 1e-12) << "call " << k + 1;
    // The area error is exactly the circular segments the final chords cut off, below
    // chord x sag summed.
    EXPECT_GT(s.area_error, 0);
    EXPECT_NEAR(s.area_error, s.segments, 1e-12) << "call " << k + 1;
    EXPECT_LE(s.area_error, s.chord_sag) << "call " << k + 1;
  }
}

TEST(CurvedBoundary, HoleLoopOnChordsDrifts) {
  // What the issue measured: without a geometry every coarsening cuts new chords.
  const std::vector<HoleStats> st = hole_loop(Mode::kChords, 7, "chords");
  ASSERT_EQ(st.size(), 7u);
  EXPECT_LT(st.back().rmin, 0.27);
  EXPECT_GT(std::abs(st.back().area_error), 10 * std::abs(st.front().area_error));
}

TEST(CurvedBoundary, HoleLoopWithReconstructionDegradesSlowly) {
  const std::vector<HoleStats> st = hole_loop(Mode::kReconstruct, 20, "reconstruct");
  ASSERT_EQ(st.size(), 20u);
  for (std::size_t k = 0; k < st.size(); ++k) {
    EXPECT_GT(st[k].rmin, kRadius - 2e-3) << "call " << k + 1;
    EXPECT_LT(st[k].rmax, kRadius + 2e-3) << "call " << k + 1;
  }
}

TEST(CurvedBoundary, ReconstructionFindsRidgesAndSplines) {
  Domain d = hole_polygon(64);
  d.loops[0].corner.clear();  // the square's corners by angle (90 > 45 degrees)
  const Domain r = gen::reconstruct_geometry(d, 45.0);
  ASSERT_EQ(r.loops.size(), 2u);
  ASSERT_EQ(r.loops[0].curves.size(), 4u);
  for (const Curve& k : r.loops[0].curves) EXPECT_EQ(k.kind(), Curve::Kind::kSegment);
  ASSERT_EQ(r.loops[1].curves.size(), 1u);
  const Curve& c = r.loops[1].curves[0];
  EXPECT_EQ(c.kind(), Curve::Kind::kSpline);
  EXPECT_TRUE(c.closed());
  EXPECT_EQ(c.ref(), kHoleRef);
  double worst = 0;
  for (int i = 0; i <= 2000; ++i)
    worst = std::max(worst, std::abs(norm(c.point(i / 2000.0) - kCentre) - kRadius));
  EXPECT_LT(worst, 1e-6);  // a 64-gon's chords sag by 7.2e-4
  // One ref and a ridge angle above 90 degrees: the square becomes one closed spline too.
  d.loops[0].edge_refs.assign(4, 1);
  const Domain s = gen::reconstruct_geometry(d, 100.0);
  ASSERT_EQ(s.loops[0].curves.size(), 1u);
}

}  // namespace
}  // namespace amesh
