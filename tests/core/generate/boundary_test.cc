// Boundary discretisation in the metric (gen::discretize_boundary, DESIGN.md §2 step 1).
#include "amesh/generate/boundary.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "amesh/metric/analytic_field.h"
#include "gen_test_util.h"

namespace amesh {
namespace {

using test::Ctx;

std::shared_ptr<const MetricField> analytic(const std::string& name,
                                            const std::map<std::string, double>& p = {}) {
  auto f = make_analytic_field(name, p);
  EXPECT_TRUE(f.has_value()) << f.status().to_string();
  return *f;
}

// Checks shared by every case: edges chain into closed loops (each vertex has one outgoing and
// one incoming edge), every point lies on the input boundary, every edge lies on one input
// segment whose ref it carries (with `chords`, an edge of a resampled curved polyline may cut
// across input vertices: then both its ends lie on segments of its ref), every input corner
// is a boundary point with its exact coordinates, and the edge loops enclose the domain's area
// with the domain on their left (exactly when there are no chords).
void check_common(const Domain& d, const gen::BoundaryPoints& bp, bool chords = false) {
  const std::size_t n = bp.xy.size();
  ASSERT_EQ(bp.edges.size(), n);
  ASSERT_EQ(bp.edge_ref.size(), n);
  ASSERT_EQ(bp.corner.size(), n);
  ASSERT_EQ(bp.met.size(), n);
  std::vector<int> out(n, 0), in(n, 0);
  double area2 = 0;
  for (std::size_t e = 0; e < n; ++e) {
    const auto [a, b] = bp.edges[e];
    ASSERT_TRUE(a >= 0 && a < static_cast<Index>(n) && b >= 0 && b < static_cast<Index>(n));
    ASSERT_NE(a, b);
    ++out[a];
    ++in[b];
    area2 += cross(bp.xy[a], bp.xy[b]);
    const auto seg = test::find_segment(d, bp.xy[a], bp.xy[b], 1e-12);
    if (seg.first >= 0) {
      EXPECT_EQ(bp.edge_ref[e], test::segment_ref(d, seg)) << "edge " << e;
      continue;
    }
    ASSERT_TRUE(chords) << "edge " << e << " (" << bp.xy[a].x << "," << bp.xy[a].y << ")-("
                        << bp.xy[b].x << "," << bp.xy[b].y << ") is on no input segment";
    for (Index x : {a, b}) {
      const auto sx = test::find_segment(d, bp.xy[x], bp.xy[x], 1e-12);
      ASSERT_GE(sx.first, 0) << "point " << x << " is off the input boundary";
      EXPECT_EQ(bp.edge_ref[e], test::segment_ref(d, sx)) << "edge " << e;
    }
  }
  if (!chords) {
    EXPECT_NEAR(0.5 * area2, test::domain_area(d), 1e-12 * test::domain_area(d));
  }
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(out[i], 1) << "vertex " << i;
    EXPECT_EQ(in[i], 1) << "vertex " << i;
  }
  for (const BoundaryLoop& l : d.loops) {
    for (std::size_t k = 0; k < l.corner.size(); ++k) {
      if (!l.corner[k]) continue;
      const auto it = std::find(bp.xy.begin(), bp.xy.end(), l.points[k]);
      ASSERT_NE(it, bp.xy.end()) << "corner " << k << " lost";
      EXPECT_TRUE(bp.corner[it - bp.xy.begin()]) << "corner " << k << " not flagged";
    }
  }
}

// Metric lengths (16-point Gauss) of the boundary edges, grouped by ref.
std::map<std::int32_t, std::vector<double>> lengths_by_ref(const gen::BoundaryPoints& bp,
                                                           const MetricField& f) {
  std::map<std::int32_t, std::vector<double>> r;
  LocateHint h;
  for (std::size_t e = 0; e < bp.edges.size(); ++e) {
    r[bp.edge_ref[e]].push_back(
        edge_length(f, bp.xy[bp.edges[e][0]], bp.xy[bp.edges[e][1]], h, 16));
  }
  return r;
}

TEST(Boundary, UniformSquareHasEightyUnitEdges) {
  Ctx c(analytic("uniform", {{"h", 0.05}}));
  const Domain d = Domain::unit_square();
  auto bp = gen::discretize_boundary(d, c.ctx);
  ASSERT_TRUE(bp.has_value()) << bp.status().to_string();
  check_common(d, *bp);
  EXPECT_EQ(bp->xy.size(), 80u);  // 4 sides of metric length 20
  int corners = 0;
  for (auto f : bp->corner) corners += f ? 1 : 0;
  EXPECT_EQ(corners, 4);
  const auto by_ref = lengths_by_ref(*bp, *c.field);
  ASSERT_EQ(by_ref.size(), 4u);
  for (const auto& [ref, ls] : by_ref) {
    EXPECT_EQ(ls.size(), 20u) << "ref " << ref;
    for (double l : ls) EXPECT_NEAR(l, 1.0, 1e-9) << "ref " << ref;
  }
  // Counter-clockwise: the bottom side (ref 1) runs from (0,0) to (1,0) in +x.
  for (std::size_t e = 0; e < bp->edges.size(); ++e) {
    if (bp->edge_ref[e] != 1) continue;
    EXPECT_GT(bp->xy[bp->edges[e][1]].x, bp->xy[bp->edges[e][0]].x);
    EXPECT_EQ(bp->xy[bp->edges[e][0]].y, 0.0);
  }
  // The per-point metrics are the field's.
  for (std::size_t i = 0; i < bp->xy.size(); ++i) EXPECT_EQ(bp->met[i], c.field->at(bp->xy[i]));
}

TEST(Boundary, RampMetricGivesEqualUnitEdgesPerCurve) {
  // h(x) = 0.01 * 10^x. Metric lengths of the sides: bottom/top 100 * 0.9 / ln 10 = 39.09,
  // left 100, right 10 -> 39 + 10 + 39 + 100 edges.
  Ctx c(analytic("isotropic_ramp", {{"h0", 0.01}, {"growth", 10.0}}));
  const Domain d = Domain::unit_square();
  auto bp = gen::discretize_boundary(d, c.ctx);
  ASSERT_TRUE(bp.has_value()) << bp.status().to_string();
  check_common(d, *bp);
  EXPECT_EQ(bp->xy.size(), 188u);
  const auto by_ref = lengths_by_ref(*bp, *c.field);
  const std::map<std::int32_t, std::size_t> want{{1, 39}, {2, 10}, {3, 39}, {4, 100}};
  const double bottom = 100 * 0.9 / std::log(10.0);
  const std::map<std::int32_t, double> total{{1, bottom}, {2, 10.0}, {3, bottom}, {4, 100.0}};
  for (const auto& [ref, ls] : by_ref) {
    ASSERT_EQ(ls.size(), want.at(ref)) << "ref " << ref;
    const double target = total.at(ref) / static_cast<double>(ls.size());  // L / n
    double lo = 1e9, hi = 0, sum = 0;
    for (double l : ls) {
      lo = std::min(lo, l);
      hi = std::max(hi, l);
      sum += l;
      EXPECT_NEAR(l, 1.0, 0.05) << "ref " << ref;
      EXPECT_LE(std::abs(l - 1.0), 0.5 / static_cast<double>(ls.size()) + 1e-3) << "ref " << ref;
    }
    EXPECT_LE(hi - lo, 1e-3) << "ref " << ref << ": edges not equal in metric length";
    EXPECT_NEAR(sum, total.at(ref), 1e-3 * total.at(ref)) << "ref " << ref;
    EXPECT_NEAR(ls.front(), target, 1e-3) << "ref " << ref;
  }
}

TEST(Boundary, ClockwiseLoopComesOutCounterClockwiseWithItsRefs) {
  Ctx c(analytic("uniform", {{"h", 0.1}}));
  Domain d;
  BoundaryLoop l;
  // Clockwise: (0,0) -> (0,1) -> (2,1) -> (2,0); refs 7 (left), 8 (top), 9 (right), 10 (bottom).
  l.points = {{0, 0}, {0, 1}, {2, 1}, {2, 0}};
  l.edge_refs = {7, 8, 9, 10};
  l.corner = {true, true, true, true};
  d.loops.push_back(l);
  ASSERT_LT(test::signed_area(l.points), 0);
  auto bp = gen::discretize_boundary(d, c.ctx);
  ASSERT_TRUE(bp.has_value()) << bp.status().to_string();
  check_common(d, *bp);  // includes: enclosed signed area +2 (counter-clockwise)
  EXPECT_EQ(bp->xy.size(), 60u);
  std::map<std::int32_t, int> count;
  for (auto r : bp->edge_ref) ++count[r];
  EXPECT_EQ(count[7], 10);
  EXPECT_EQ(count[8], 20);
  EXPECT_EQ(count[9], 10);
  EXPECT_EQ(count[10], 20);
  // The bottom (ref 10) is now walked in +x, the left side (ref 7) downwards.
  for (std::size_t e = 0; e < bp->edges.size(); ++e) {
    const Vec2 a = bp->xy[bp->edges[e][0]], b = bp->xy[bp->edges[e][1]];
    if (bp->edge_ref[e] == 10) {
      EXPECT_GT(b.x, a.x);
    }
    if (bp->edge_ref[e] == 7) {
      EXPECT_LT(b.y, a.y);
    }
  }
}

TEST(Boundary, HoleComesOutClockwise) {
  Ctx c(analytic("uniform", {{"h", 0.05}}));
  Domain d = Domain::unit_square();
  // A counter-clockwise square hole (refs 5) and a smooth counter-clockwise circular hole of 64
  // points (ref 6, no corner flags: a smooth loop).
  BoundaryLoop sq = test::make_loop({{0.1, 0.1}, {0.4, 0.1}, {0.4, 0.4}, {0.1, 0.4}}, 5);
  sq.corner = {true, true, true, true};
  d.loops.push_back(sq);
  d.loops.push_back(test::make_loop(test::circle({0.65, 0.65}, 0.2, 64), 6));
  ASSERT_TRUE(d.validate().ok()) << d.validate().to_string();
  auto bp = gen::discretize_boundary(d, c.ctx);
  ASSERT_TRUE(bp.has_value()) << bp.status().to_string();
  check_common(d, *bp, /*chords=*/true);
  // Signed area per ref group: the outer loop +1, the holes negative.
  std::map<std::int32_t, double> area;
  for (std::size_t e = 0; e < bp->edges.size(); ++e)
    area[bp->edge_ref[e]] += 0.5 * cross(bp->xy[bp->edges[e][0]], bp->xy[bp->edges[e][1]]);
  EXPECT_NEAR(area[1] + area[2] + area[3] + area[4], 1.0, 1e-12);
  EXPECT_NEAR(area[5], -0.09, 1e-12);
  const double poly = test::signed_area(test::circle({0.65, 0.65}, 0.2, 64));
  EXPECT_LT(area[6], 0);
  // The circle is resampled between polygon vertices: the 25 chords enclose less than the
  // 64-gon (an inscribed regular 25-gon has 0.991 of its area), never more.
  EXPECT_LE(-area[6], poly + 1e-12);
  EXPECT_GT(-area[6], 0.98 * poly);
  // Counts: the square hole 4 * 6 edges; the circle's perimeter 64 * 2 * 0.2 * sin(pi/64) / 0.05
  // = 25.12 -> 25 edges.
  std::map<std::int32_t, int> count;
  for (auto r : bp->edge_ref) ++count[r];
  EXPECT_EQ(count[5], 24);
  EXPECT_EQ(count[6], 25);
  // The smooth loop has no corner: none of its points is flagged.
  for (std::size_t e = 0; e < bp->edges.size(); ++e) {
    if (bp->edge_ref[e] == 6) {
      EXPECT_FALSE(bp->corner[bp->edges[e][0]]) << "edge " << e;
    }
  }
}

TEST(Boundary, ThinFeatureCrossingTheBoundaryIsResolved) {
  // chi's fronts (width ~1/100, sizes down to 1e-4) cross the square's sides; a sampling with
  // the coarse size (0.1) would jump over them.
  Ctx c(analytic("chi"));
  const Domain d = Domain::unit_square();
  auto bp = gen::discretize_boundary(d, c.ctx);
  ASSERT_TRUE(bp.has_value()) << bp.status().to_string();
  check_common(d, *bp);
  double lmax = 0, lsum = 0;
  LocateHint h;
  for (const auto& e : bp->edges) {
    const double l = edge_length(*c.field, bp->xy[e[0]], bp->xy[e[1]], h, 16);
    lmax = std::max(lmax, l);
    lsum += l;
  }
  const double mean = lsum / static_cast<double>(bp->edges.size());
  // Observed with the first pipeline (c9caf8d): 158 points, max 1.003, mean 1.00.
  RecordProperty("chi_boundary_points", static_cast<int>(bp->xy.size()));
  RecordProperty("chi_boundary_max_len", std::to_string(lmax));
  EXPECT_LE(lmax, 1.5) << "a boundary edge jumps over a thin feature";
  EXPECT_NEAR(mean, 1.0, 0.05);
  // The left side (x = 0) is crossed by the sine front at y = 0.5: points cluster there.
  int near_front = 0;
  for (const Vec2& p : bp->xy)
    if (p.x == 0.0 && std::abs(p.y - 0.5) < 0.02) ++near_front;
  EXPECT_GE(near_front, 10);
}

TEST(Boundary, ShockFinerThanThePiecesKeepsChordsBelowTheReportsLimit) {
  // A straight shock of Gaussian half-width 2e-3 (normal size 3e-3, 0.08 elsewhere) crossing
  // the left side at y ~ 0.18: along that side its core is ~2e-3 wide, below the pieces the
  // side is first measured in (2-point Gauss on 1/362). By those pieces the chords are ~1, but
  // one 8-point node can sit on the core: the report (8 points, as evaluate.py) measured one
  // chord at 3.19 before the 8-point check of the chords. Now each chord is <= 1.9 that way.
  const Vec2 n{std::cos(1.9), std::sin(1.9)}, t{-n.y, n.x};
  auto f = std::make_shared<test::FnField>([=](Vec2 p) {
    const double d = dot(p - Vec2{0.5, 0.37}, n) / 0.002;
    const double h = 3e-3 + (0.08 - 3e-3) * (1 - std::exp(-d * d));
    return Metric2::from_sym(Sym2{n.x * n.x / (h * h) + t.x * t.x / 0.0064,
                                  n.x * n.y / (h * h) + t.x * t.y / 0.0064,
                                  n.y * n.y / (h * h) + t.y * t.y / 0.0064});
  });
  Ctx c(f);
  const Domain d = Domain::unit_square();
  auto bp = gen::discretize_boundary(d, c.ctx);
  ASSERT_TRUE(bp.has_value()) << bp.status().to_string();
  check_common(d, *bp);
  LocateHint h;
  double lmax = 0;
  for (const auto& e : bp->edges) {
    lmax = std::max(lmax, edge_length(*f, bp->xy[e[0]], bp->xy[e[1]], h, 8));
  }
  EXPECT_LE(lmax, 1.9);
  // Where the pieces see no such zone the chords are left as they were: the uniform square
  // above keeps its 80 unit edges, and here the bottom side (no shock) has equal chords.
  std::vector<double> bottom;
  for (std::size_t e = 0; e < bp->edges.size(); ++e) {
    if (bp->edge_ref[e] != 1) continue;
    bottom.push_back(norm(bp->xy[bp->edges[e][1]] - bp->xy[bp->edges[e][0]]));
  }
  ASSERT_FALSE(bottom.empty());
  for (double l : bottom) EXPECT_NEAR(l, bottom.front(), 1e-12);
}

TEST(Boundary, CancelledAndTooManyPoints) {
  {
    Ctx c(analytic("uniform", {{"h", 0.05}}));
    c.cancel = [] { return true; };
    auto bp = gen::discretize_boundary(Domain::unit_square(), c.ctx);
    ASSERT_FALSE(bp.has_value());
    EXPECT_EQ(bp.status().code(), StatusCode::kCancelled);
  }
  {
    AdaptOptions o;
    o.max_vertices = 79;  // one fewer than the 80 boundary points
    Ctx c(analytic("uniform", {{"h", 0.05}}), o);
    auto bp = gen::discretize_boundary(Domain::unit_square(), c.ctx);
    ASSERT_FALSE(bp.has_value());
    EXPECT_EQ(bp.status().code(), StatusCode::kResourceExhausted);
  }
  {
    AdaptOptions o;
    o.max_vertices = 80;
    Ctx c(analytic("uniform", {{"h", 0.05}}), o);
    EXPECT_TRUE(gen::discretize_boundary(Domain::unit_square(), c.ctx).has_value());
  }
}

TEST(Boundary, CoarseMetricStillGivesATriangle) {
  // A size far above the domain: every side rounds to one edge; a triangle domain has 3.
  Ctx c(analytic("uniform", {{"h", 10.0}}));
  Domain d;
  d.loops.push_back(test::make_loop({{0, 0}, {1, 0}, {0, 1}}, 1));
  auto bp = gen::discretize_boundary(d, c.ctx);
  ASSERT_TRUE(bp.has_value()) << bp.status().to_string();
  EXPECT_EQ(bp->xy.size(), 3u);
  check_common(d, *bp);
}

}  // namespace
}  // namespace amesh
