// The generator end to end (amesh::adapt): validity, boundary preservation, size conformity in
// the metric, determinism, cancellation, limits, bad input, progress, quad-dominant output.
//
// Observed figures are recorded as test properties (--gtest_output=xml shows them) and quoted
// in the comments next to the thresholds, which are set with some margin below them.
#include "amesh/generate/adapt.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "amesh/generate/boundary.h"
#include "amesh/generate/complexity.h"
#include "amesh/generate/initial.h"
#include "amesh/geometry/predicates.h"
#include "amesh/metric/analytic_field.h"
#include "amesh/metric/background_field.h"
#include "fixtures/fixtures.h"
#include "gen_test_util.h"

namespace amesh {
namespace {

constexpr double kPi = std::numbers::pi;
using Clock = std::chrono::steady_clock;

// CPU time of the calling thread, in seconds: latency figures that a loaded machine (other
// processes taking the cores) does not inflate. adapt() runs the generator on the caller's
// thread.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::shared_ptr<const MetricField> analytic(const std::string& name,
                                            const std::map<std::string, double>& p = {}) {
  auto f = make_analytic_field(name, p);
  EXPECT_TRUE(f.has_value()) << f.status().to_string();
  return f.has_value() ? *f : nullptr;
}

Domain l_shape() {  // [0,1]^2 minus (0.5,1] x (0.5,1], refs 1..6, 6 corners
  BoundaryLoop l;
  l.points = {{0, 0}, {1, 0}, {1, 0.5}, {0.5, 0.5}, {0.5, 1}, {0, 1}};
  l.edge_refs = {1, 2, 3, 4, 5, 6};
  l.corner.assign(6, true);
  Domain d;
  d.loops.push_back(l);
  return d;
}

Domain square_with_round_hole() {  // hole: 64-gon of radius 0.2 at the centre, every vertex kept
  Domain d = Domain::unit_square();
  BoundaryLoop h = test::make_loop(test::circle({0.5, 0.5}, 0.2, 64, /*cw=*/true), 5);
  h.corner.assign(64, true);
  d.loops.push_back(h);
  return d;
}

// Distance from p to the nearest input boundary segment.
double boundary_distance(const Domain& d, Vec2 p, std::int32_t* ref = nullptr) {
  double best = 1e300;
  for (const BoundaryLoop& l : d.loops) {
    for (std::size_t k = 0; k < l.points.size(); ++k) {
      const double dist =
          test::point_segment_distance(p, l.points[k], l.points[(k + 1) % l.points.size()]);
      if (dist < best) {
        best = dist;
        if (ref) *ref = l.edge_refs.empty() ? 0 : l.edge_refs[k];
      }
    }
  }
  return best;
}

// % of the unique element edges whose 8-point metric length is within [1/sqrt2 - tol,
// sqrt2 + tol] (tol = 0: the report's pct_unit).
double pct_unit_tol(const Mesh& m, const MetricField& f, double tol) {
  std::vector<std::pair<Index, Index>> edges;
  auto add = [&](Index a, Index b) { edges.push_back({std::min(a, b), std::max(a, b)}); };
  for (const auto& t : m.tri)
    for (int k = 0; k < 3; ++k) add(t[k], t[(k + 1) % 3]);
  for (const auto& q : m.quad)
    for (int k = 0; k < 4; ++k) add(q[k], q[(k + 1) % 4]);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  LocateHint h;
  std::size_t in = 0;
  for (const auto& [a, b] : edges) {
    const double l = edge_length(f, m.xy[a], m.xy[b], h, 8);
    if (l >= std::sqrt(0.5) - tol && l <= std::sqrt(2.0) + tol) ++in;
  }
  return edges.empty() ? 0.0 : 100.0 * static_cast<double>(in) / static_cast<double>(edges.size());
}

struct Figures {
  Index nv = 0;
  double seconds = 0;
};

// Runs adapt and checks everything a valid result must satisfy; fills *out (when given).
// min_unit: the threshold on the report's % of edges within [1/sqrt2, sqrt2]. Right-angle
// placement makes hypotenuses of metric length sqrt2 up to rounding, so on structured parts of
// a mesh (uniform metrics) about half the edges sit at the upper end of that interval and fall
// on either side of it by a few ulps: there the strict figure is low (square 79.5%, channel
// 73%), while the same figure with the interval widened by 1e-3 is 100%. So every case also
// asserts >= 85% within [1/sqrt2 - 1e-3, sqrt2 + 1e-3], and the strict figure is asserted
// against min_unit, set below the observed value. (The full-scale cross case is the exception:
// its hypotenuses really are longer, up to 1.45; see PaperCasesOnTheSquare.)
Figures check_adapt(const std::string& name, const Domain& d,
                    std::shared_ptr<const MetricField> field, double min_unit = 85.0,
                    const AdaptOptions& opt = {}, AdaptResult* out = nullptr,
                    double min_unit_slack = 85.0) {
  SCOPED_TRACE(name);
  Figures fig;
  const auto t0 = Clock::now();
  auto r = adapt(AdaptInput{d, field}, opt);
  fig.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_TRUE(r.has_value()) << r.status().to_string();
  if (!r.has_value()) return fig;
  Mesh& m = r->mesh;
  fig.nv = m.num_vertices();

  // Validity, without and with adjacency.
  MeshCheck chk = check_valid(m);
  EXPECT_TRUE(chk.ok()) << chk.status().to_string();
  EXPECT_TRUE(build_adjacency(m).ok());
  chk = check_valid(m);
  EXPECT_TRUE(chk.ok()) << chk.status().to_string();
  EXPECT_TRUE(r->report.validity.ok) << r->report.validity.first_problem;

  // Boundary preserved: every output boundary edge lies on the input boundary (its ends and 7
  // interior points within 1e-12 of an input segment) and carries the ref of the segment under
  // its midpoint; their total length is the input perimeter; input corners are output
  // vertices with their exact coordinates and are flagged as corners.
  double blen = 0;
  int off_boundary = 0;
  for (Index e = 0; e < m.num_edges(); ++e) {
    const Vec2 a = m.xy[m.edge[e][0]], b = m.xy[m.edge[e][1]];
    blen += norm(b - a);
    for (int k = 0; k <= 8; ++k) {
      const double dist = boundary_distance(d, a + (b - a) * (k / 8.0));
      if (dist > 1e-12 && off_boundary++ < 5) {
        ADD_FAILURE() << "boundary edge " << e << " leaves the input boundary by " << dist;
      }
    }
    std::int32_t ref = -1;
    boundary_distance(d, (a + b) * 0.5, &ref);
    EXPECT_EQ(m.edge_ref[e], ref) << "boundary edge " << e;
  }
  const double perim = test::domain_perimeter(d);
  EXPECT_NEAR(blen, perim, 1e-12 * perim);
  for (const BoundaryLoop& l : d.loops) {
    for (std::size_t k = 0; k < l.corner.size(); ++k) {
      if (!l.corner[k]) continue;
      const auto it = std::find(m.xy.begin(), m.xy.end(), l.points[k]);
      if (it == m.xy.end()) {
        ADD_FAILURE() << "input corner " << k << " is not an output vertex";
        continue;
      }
      const Index v = static_cast<Index>(it - m.xy.begin());
      EXPECT_NE(std::find(m.corners.begin(), m.corners.end(), v), m.corners.end())
          << "input corner " << k << " not in mesh.corners";
    }
  }
  const double area = test::domain_area(d);
  EXPECT_NEAR(signed_area(m), area, 1e-10 * area);

  // Size conformity in the metric (8-point Gauss, DESIGN.md §4).
  const auto& el = r->report.edge_length;
  const std::string p = name + "_";
  ::testing::Test::RecordProperty(p + "nv", static_cast<int>(m.num_vertices()));
  ::testing::Test::RecordProperty(p + "nt", static_cast<int>(m.num_triangles()));
  ::testing::Test::RecordProperty(p + "nq", static_cast<int>(m.num_quads()));
  ::testing::Test::RecordProperty(p + "len_mean", std::to_string(el.mean));
  ::testing::Test::RecordProperty(p + "len_median", std::to_string(el.median));
  ::testing::Test::RecordProperty(p + "len_min", std::to_string(el.min));
  ::testing::Test::RecordProperty(p + "len_max", std::to_string(el.max));
  ::testing::Test::RecordProperty(p + "pct_unit", std::to_string(el.pct_unit));
  const double unit_tol = pct_unit_tol(m, *field, 1e-3);
  ::testing::Test::RecordProperty(p + "pct_unit_tol1e-3", std::to_string(unit_tol));
  ::testing::Test::RecordProperty(p + "q_mean", std::to_string(r->report.quality.mean));
  ::testing::Test::RecordProperty(p + "gt120", std::to_string(r->report.angles.pct_gt120));
  ::testing::Test::RecordProperty(p + "seconds", std::to_string(fig.seconds));
  EXPECT_GE(el.median, 0.8);
  EXPECT_LE(el.median, 1.25);
  EXPECT_GE(el.pct_unit, min_unit);
  EXPECT_GE(unit_tol, min_unit_slack);
  EXPECT_LE(el.max, 2.5);
  if (out) *out = std::move(*r);
  return fig;
}

// Memory running out is RESOURCE_EXHAUSTED, not an exception out of adapt(): in a child
// process whose address space is capped 48 MB above what it has (chi with eps / 64 asks for
// ~300k vertices, ~100 MB), adapt() returns the status (before the guard the child died of the
// uncaught std::bad_alloc). Not under a sanitizer, whose shadow memory needs the address space.
TEST(Adapt, MemoryRunningOutIsResourceExhausted) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "the address space is capped: not under a sanitizer";
#else
  std::fflush(nullptr);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the child leaves by _exit only (an exception would run gtest on in it)
    try {
      auto f = make_analytic_field("chi", {{"scale", 64.0}});
      if (!f) _exit(3);
      long pages = 0;
      std::FILE* statm = std::fopen("/proc/self/statm", "r");
      if (statm == nullptr || std::fscanf(statm, "%ld", &pages) != 1) _exit(4);
      std::fclose(statm);
      rlimit lim{};
      lim.rlim_cur = lim.rlim_max =
          static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) +
          (rlim_t{48} << 20);
      if (setrlimit(RLIMIT_AS, &lim) != 0) _exit(4);
      auto r = adapt({Domain::unit_square(), *f}, AdaptOptions{});
      if (r.has_value()) _exit(5);
      _exit(r.status().code() == StatusCode::kResourceExhausted ? 0 : 6);
    } catch (...) {
      _exit(7);
    }
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "the child died (signal " << WTERMSIG(status) << ")";
  EXPECT_EQ(WEXITSTATUS(status), 0)
      << "3: no field, 4: no address-space limit, 5: it meshed within the limit, 6: another "
         "status, 7: an exception out of adapt()";
#endif
}

TEST(Adapt, SquareUniform) {
  // Observed: 457 vertices, median 1.000, mean 1.106, max 1.4146, 79.5% strict (100% with 1e-3
  // slack: the rest are sqrt2 hypotenuses).
  const Figures f =
      check_adapt("square_uniform", Domain::unit_square(), analytic("uniform", {{"h", 0.05}}), 70);
  // A right-angle mesh (two triangles per h x h cell) has (1/h + 1)^2 = 441 vertices, an
  // equilateral one about 2 / (sqrt3 h^2) = 462.
  EXPECT_GT(f.nv, 400);
  EXPECT_LT(f.nv, 520);
}

TEST(Adapt, EquilateralBelowMakesIsotropicZonesEquilateral) {
  // An isotropic ramp on the L-shape: advancing-point makes right triangles (mean edge ~1.1,
  // the sqrt2 hypotenuses, many angles near 90 degrees); with equilateral_below every front edge
  // there places one point from its midpoint: mean edge near 1, few right angles.
  auto f = analytic("isotropic_ramp", {{"h0", 0.02}, {"growth", 5}});
  AdaptOptions right, equilateral;
  right.equilateral_below = 0.0;
  equilateral.equilateral_below = 1.5;
  auto r = adapt({l_shape(), f}, right);
  auto e = adapt({l_shape(), f}, equilateral);
  ASSERT_TRUE(r && e);
  EXPECT_TRUE(e->report.validity.ok) << e->report.validity.first_problem;
  RecordProperty("right_mean_edge", std::to_string(r->report.edge_length.mean));
  RecordProperty("equilateral_mean_edge", std::to_string(e->report.edge_length.mean));
  RecordProperty("right_pct_70_100", std::to_string(r->report.angles.pct_70_100));
  RecordProperty("equilateral_pct_70_100", std::to_string(e->report.angles.pct_70_100));
  EXPECT_GT(r->report.edge_length.mean, 1.07);
  EXPECT_LT(e->report.edge_length.mean, 1.04);
  EXPECT_LT(e->report.angles.pct_70_100, 0.5 * r->report.angles.pct_70_100);
  EXPECT_LT(e->report.edge_length.max, 2.0);
  // Sizes 0.05 r^(2/3) about the corner (0, 0), as at a corner singularity: the fronts expand
  // (their perimeter grows faster than the sizes), and their edges stretch; split when longer
  // than 1.5, they stay unit (median 1.14 without the split).
  auto corner = std::make_shared<test::FnField>([](Vec2 p) {
    return Metric2::isotropic(std::clamp(0.05 * std::pow(norm(p), 2.0 / 3.0), 1e-4, 0.1));
  });
  auto k = adapt({Domain::unit_square(), corner}, equilateral);
  ASSERT_TRUE(k);
  RecordProperty("corner_median_edge", std::to_string(k->report.edge_length.median));
  EXPECT_LT(k->report.edge_length.median, 1.05);
  EXPECT_LT(k->report.edge_length.mean, 1.08);
  // An anisotropic metric is left to the right triangles: chi's layers look the same.
  AdaptOptions chi_eq;
  chi_eq.equilateral_below = 1.5;
  auto chi = analytic("chi", {});
  auto c0 = adapt({Domain::unit_square(), chi}, right);
  auto c1 = adapt({Domain::unit_square(), chi}, chi_eq);
  ASSERT_TRUE(c0 && c1);
  EXPECT_NEAR(c1->report.alignment.pct_within_10deg, c0->report.alignment.pct_within_10deg, 3.0);
}

// By default (equilateral_below 2, no smoothing) the vertices of the isotropic zones are
// smoothed and no other: a metric anisotropic everywhere gives the right-triangle mesh byte for
// byte, an isotropic one fewer poor triangles than the unsmoothed equilateral fronts.
TEST(Adapt, EquilateralZonesAreSmoothedAndNothingElse) {
  AdaptOptions off;
  off.equilateral_below = 0.0;
  auto aniso = std::make_shared<test::FnField>([](Vec2 p) {
    const double hx = 0.02 + 0.05 * p.x, hy = 0.006 + 0.004 * p.y;  // anisotropy >= 2.33
    return Metric2::from_sym(Sym2{1 / (hx * hx), 0.0, 1 / (hy * hy)});
  });
  auto a0 = adapt({Domain::unit_square(), aniso}, off);
  auto a1 = adapt({Domain::unit_square(), aniso});
  ASSERT_TRUE(a0 && a1);
  EXPECT_EQ(a0->mesh.xy, a1->mesh.xy);
  EXPECT_EQ(a0->mesh.tri, a1->mesh.tri);
  auto iso = analytic("isotropic_ramp", {{"h0", 0.02}, {"growth", 5}});
  auto i1 = adapt({l_shape(), iso});
  ASSERT_TRUE(i1);
  EXPECT_TRUE(i1->report.validity.ok);
  RecordProperty("default_q_mean", std::to_string(i1->report.quality.mean));
  RecordProperty("default_pct_gt120", std::to_string(i1->report.angles.pct_gt120));
  RecordProperty("default_q_lt08", std::to_string(i1->report.quality.pct_lt_08));
  RecordProperty("default_q_min", std::to_string(i1->report.quality.min));
  // Observed: 1.8% of the triangles below metric quality 0.8 (3.5% unsmoothed), mean 0.971.
  EXPECT_LT(i1->report.quality.pct_lt_08, 2.5);
  EXPECT_GT(i1->report.quality.mean, 0.95);
  EXPECT_LT(i1->report.angles.pct_gt120, 1.0);
}

TEST(Adapt, LShapeRamp) {
  // Observed: 851 vertices, median 1.000, max 1.51, 99.0% within [1/sqrt2, sqrt2].
  check_adapt("lshape_ramp", l_shape(), analytic("isotropic_ramp", {{"h0", 0.02}, {"growth", 5}}));
}

TEST(Adapt, SquareWithRoundHole) {
  // Observed: 84.4% strict, 94.0% with slack; 77.6% since points of one generation too close
  // together are merged (right triangles: diagonals at sqrt 2, the edge of the unit band).
  check_adapt("hole_uniform", square_with_round_hole(), analytic("uniform", {{"h", 0.04}}), 75);
}

TEST(Adapt, ThinChannel) {
  // [0,1] x [0,0.02] at h = 0.005: four layers of elements across.
  // Observed: 1005 vertices, median 1.000, max 1.41421, 73.2% strict, 100% with slack.
  check_adapt("channel", Domain::rectangle({0, 0}, {1, 0.02}), analytic("uniform", {{"h", 0.005}}),
              65);
}

TEST(Adapt, SquareCrossAnisotropic) {
  // The paper's cross case at a quarter of the tensor (sizes x2: h from 0.01 to 0.2 -> 0.1 cap).
  // Observed: 353 vertices, median 1.000, max 1.66, 89.5% within [1/sqrt2, sqrt2].
  check_adapt("square_cross", Domain::unit_square(), analytic("cross", {{"scale", 0.25}}));
}

TEST(Adapt, SquareDiagSampledBackground) {
  auto bg = make_sampled_background("diag", {}, 100);
  ASSERT_TRUE(bg.has_value()) << bg.status().to_string();
  // Observed: 391 vertices, median 1.00, 82.4% strict (87.4% before the fronts went finest
  // first: the layer is now one block of right triangles, whose diagonals sit at sqrt 2, the
  // edge of the unit band, so about half of them fall outside it).
  check_adapt("square_diag_bg", Domain::unit_square(), *bg, 80.0);
}

TEST(Adapt, LShapeCustomBackground) {
  // Background: the fixture L-shape [0,2]^2 minus (1,2]^2 (cells 1/8) carrying an anisotropic
  // metric that turns around the reentrant corner: size 0.04 radially, 0.2 tangentially.
  Mesh bgm = fixtures::l_shape(8);
  std::vector<Metric2> met;
  for (const Vec2& p : bgm.xy) {
    const double ang = std::atan2(p.y - 1, p.x - 1);
    met.push_back(Metric2::from_sizes(0.04, 0.2, ang));
  }
  auto domain = Domain::from_mesh_boundary(bgm);
  ASSERT_TRUE(domain.has_value()) << domain.status().to_string();
  auto bg = BackgroundField::create(bgm, met);
  ASSERT_TRUE(bg.has_value()) << bg.status().to_string();
  // Observed: 522 vertices, median 1.000, max 1.77, min 0.40, 91.7% within [1/sqrt2, sqrt2].
  check_adapt("lshape_bg", *domain, *bg);
}

TEST(Adapt, PaperCasesOnTheSquare) {
  // The paper's section 5 metrics at full scale (analytic), each well under a second.
  // Observed cross: 1266 vertices, median 1.003, mean 1.077, max 1.45, only 71.7% within
  // [1/sqrt2, sqrt2] (72.6% with 1e-3 slack: 27% of the edges, the hypotenuses, are in
  // (1.415, 1.45]) -- below the 85% asked of the other cases, asserted at 65%.
  check_adapt("paper_cross", Domain::unit_square(), analytic("cross"), 65, {}, nullptr, 65);
  // Observed circle: 1444 vertices, median 1.000, max 1.84, min 0.41, 87.0%.
  check_adapt("paper_circle", Domain::unit_square(), analytic("circle"));
  // Observed chi: 4819 vertices, mean 1.16 (the paper's 1.13-1.21), max 1.97, 79% within
  // [1/sqrt2, sqrt2]: tangential spacing along the fronts ranges over [0.9, 1.8] before an
  // edge is split (it was [0.73, 1.45]: 6336 vertices, mean 1.00, 93%), so more hypotenuses
  // exceed sqrt2. Asserted at 75%.
  check_adapt("paper_chi", Domain::unit_square(), analytic("chi"), 75, {}, nullptr, 75);
}

TEST(Adapt, SmoothHoleIsResampledByChords) {
  // The same 64-gon hole without corner flags (turns of 5.6 deg < corner_angle_deg): one smooth
  // curve, resampled in the metric; its edges are chords across the input vertices.
  Domain d = Domain::unit_square();
  d.loops.push_back(test::make_loop(test::circle({0.5, 0.5}, 0.2, 64, /*cw=*/true), 5));
  auto r = adapt({d, analytic("uniform", {{"h", 0.04}})});
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  Mesh& m = r->mesh;
  ASSERT_TRUE(build_adjacency(m).ok());
  EXPECT_TRUE(check_valid(m).ok()) << check_valid(m).status().to_string();
  int hole_edges = 0;
  for (Index e = 0; e < m.num_edges(); ++e) {
    const Vec2 a = m.xy[m.edge[e][0]], b = m.xy[m.edge[e][1]];
    EXPECT_LE(boundary_distance(d, a), 1e-12) << "edge " << e;
    EXPECT_LE(boundary_distance(d, b), 1e-12) << "edge " << e;
    if (m.edge_ref[e] != 5) continue;
    ++hole_edges;
    // A chord of the circle of radius 0.2 with length c is within its sagitta of the arc.
    const double c = norm(b - a);
    // (plus the gap between the circle and the inscribed 64-gon, 0.2 (1 - cos(pi / 64)))
    const double sag = 0.2 - std::sqrt(0.04 - c * c / 4) + 0.2 * (1 - std::cos(kPi / 64));
    EXPECT_LE(boundary_distance(d, (a + b) * 0.5), sag + 1e-12) << "edge " << e;
  }
  // Perimeter of the 64-gon 1.2561 / 0.04 = 31.4 -> 31 edges.
  EXPECT_EQ(hole_edges, 31);
  // The chords cut into the (convex) hole: the mesh covers a little more than the domain.
  const double hole = std::abs(test::signed_area(d.loops[1].points));
  const double area = signed_area(m);
  EXPECT_GE(area, test::domain_area(d) - 1e-12);
  EXPECT_LE(area, test::domain_area(d) + 0.02 * hole);
  EXPECT_GE(r->report.edge_length.pct_unit, 75.0);
  EXPECT_LE(r->report.edge_length.max, 2.5);
}

TEST(Adapt, EveryOptionKeepsTheMeshValid) {
  // Observed (cross at scale 0.25 on the square; vertices, median, max, % strict):
  //   default          353, 1.000, 1.66, 89.5
  //   smoothing        353, 0.989, 1.48, 95.4     advancing front  377, 0.988, 1.43, 99.2
  //   aligned = false  362, 0.999, 1.54, 95.1     hmax = 0.05 on uniform 0.1: as h = 0.05
  auto cross = analytic("cross", {{"scale", 0.25}});
  {
    AdaptOptions o;
    o.smoothing = true;
    check_adapt("opt_smoothing", Domain::unit_square(), cross, 85, o);
  }
  {
    AdaptOptions o;
    o.placement = Placement::kAdvancingFront;
    check_adapt("opt_advancing_front", Domain::unit_square(), cross, 85, o);
  }
  {
    AdaptOptions o;
    o.aligned = false;
    check_adapt("opt_not_aligned", Domain::unit_square(), cross, 85, o);
  }
  {
    // hmax clips the metric: uniform 0.1 with hmax = 0.05 meshes like uniform 0.05 (the report
    // measures against the unclipped field: lengths are about half).
    AdaptOptions o;
    o.hmax = 0.05;
    o.compute_report = false;
    auto r = adapt({Domain::unit_square(), analytic("uniform", {{"h", 0.1}})}, o);
    ASSERT_TRUE(r.has_value()) << r.status().to_string();
    auto ref = adapt({Domain::unit_square(), analytic("uniform", {{"h", 0.05}})});
    ASSERT_TRUE(ref.has_value());
    EXPECT_EQ(r->mesh.num_vertices(), ref->mesh.num_vertices());
    EXPECT_TRUE(check_valid(r->mesh).ok());
    EXPECT_EQ(r->report.vertices, 0);  // compute_report = false: no report
  }
}

// BUG (core/amesh/generate/adapt.cc): AdaptOptions::gradation is validated but never applied
// (nothing in core/amesh/generate reads it; metric/gradation.h's apply_gradation works on a
// background mesh only): gradation = 1.5 gives the very same mesh as 0 (observed: same
// vertex count, bit for bit the same figures on the cross case). Also, the server accepts
// gradation = 1 (server/src/upload.cc: "0 = off, or >= 1") which adapt() rejects ("> 1").
TEST(Adapt, GradationRefinesAroundAJump) {
  // Size 0.005 in the strip x < 0.1 along the left side, 0.1 elsewhere: a jump by 20 at
  // x = 0.1. With a gradation of 1.5 the sizes right of the strip must grow gradually: more
  // vertices.
  auto f = std::make_shared<test::FnField>(
      [](Vec2 p) { return Metric2::isotropic(p.x < 0.1 ? 0.005 : 0.1); });
  AdaptOptions plain, graded;
  graded.gradation = 1.5;
  auto a = adapt({Domain::unit_square(), f}, plain);
  auto b = adapt({Domain::unit_square(), f}, graded);
  ASSERT_TRUE(a.has_value()) << a.status().to_string();
  ASSERT_TRUE(b.has_value()) << b.status().to_string();
  ::testing::Test::RecordProperty("jump_nv_plain", a->mesh.num_vertices());
  ::testing::Test::RecordProperty("jump_nv_graded", b->mesh.num_vertices());
  EXPECT_TRUE(check_valid(b->mesh).ok());
  EXPECT_GT(b->mesh.num_vertices(), a->mesh.num_vertices())
      << "gradation 1.5 did not refine around the jump";
  // Where it must: right of the jump, 0.1 < x < 0.3. Observed 32 vertices plain, 526 graded (the
  // whole mesh grows by only ~9%: the graded sizes shrink back to 0.1 within a few elements).
  const auto in_zone = [](const Mesh& m) {
    return std::count_if(m.xy.begin(), m.xy.end(), [](Vec2 p) { return p.x > 0.1 && p.x < 0.3; });
  };
  ::testing::Test::RecordProperty("jump_zone_plain", static_cast<int>(in_zone(a->mesh)));
  ::testing::Test::RecordProperty("jump_zone_graded", static_cast<int>(in_zone(b->mesh)));
  EXPECT_GT(in_zone(b->mesh), 5 * in_zone(a->mesh)) << "no graded transition right of the jump";
}

// BUG (core/amesh/generate/advance.cc): a refinement zone inside the domain, away from the
// boundary, is missed: "too large" is decided from the metrics at the vertices only
// (triangle_large / fill_long_edges use vertex_edge_length, the geometric law between the two
// end metrics), so a coarse triangle whose vertices all lie outside a small zone is never
// refined and no front reaches the zone. Observed, disk of radius r at the centre with size h
// inside and 0.1 outside (vertices inside the disk / about pi r^2 / h^2 expected, max metric
// edge length):
//   r = 0.05, h = 0.02:  0 / 20,     max 4.95      r = 0.1, h = 0.005:  0 / 1257,  max 38.6
//   r = 0.1,  h = 0.02: 96 / 79,     max 2.44      r = 0.2, h = 0.005: 5919 / 5027, max 5.33
// (With 16 step samples instead of 8 the second case gets 1590 vertices but max 3.2.)
// A metric check inside the triangle (e.g. edge quadrature with the field, or the metric at the
// centroid) is needed. (Hessian metrics of smooth solutions usually touch the boundary, which is
// why the paper cases pass.)
TEST(Adapt, InteriorRefinementZoneIsFound) {
  for (auto [r0, h] : {std::pair{0.05, 0.02}, std::pair{0.1, 0.005}}) {
    const std::string name = "disk_r" + std::to_string(r0) + "_h" + std::to_string(h);
    auto f = std::make_shared<test::FnField>([r0 = r0, h = h](Vec2 p) {
      return Metric2::isotropic(norm(p - Vec2{0.5, 0.5}) < r0 ? h : 0.1);
    });
    // The field jumps by 5x and 20x at the disk's edge: no mesh has all edges near unit across
    // such a jump, so the zone is meshed with gradation (edges across the jump reach ~3 without).
    AdaptResult res;
    AdaptOptions opt;
    opt.gradation = 1.5;
    // Measured against the raw (ungraded) field, the graded transition is finer than unit:
    // observed 63% / 70% within [1/sqrt2, sqrt2] (strict / 1e-3 slack).
    check_adapt(name, Domain::unit_square(), f, 55, opt, &res, 60);
    int inside = 0;
    for (const Vec2& p : res.mesh.xy) inside += norm(p - Vec2{0.5, 0.5}) < r0 ? 1 : 0;
    ::testing::Test::RecordProperty(name + "_inside", inside);
    EXPECT_GE(inside, 0.5 * kPi * r0 * r0 / (h * h)) << name;
  }
}

// A metric of the kind a shock gives: across a circular arc of radius 0.9 centred at
// (-0.2, 0.5), size hn in the normal direction within ~0.01 of the arc (a Gaussian profile),
// 0.05 along it and elsewhere; the domain is the square minus a disk the shock passes near.
// The arc bends by ~15 degrees over one coarse edge and the normal size changes 100x within
// a few fine layers, where splits of long edges are refused (every split point is close to a
// vertex of a neighbouring layer). Observed max 8-point metric length before the last-resort
// flips: 2.15 (hn = 5e-4), after: below 1.9.
TEST(Adapt, CurvedShockNearAHoleKeepsEdgesBelowTwo) {
  for (double hn : {2e-3, 5e-4}) {
    const std::string name = "shock_hn" + std::to_string(hn);
    auto f = std::make_shared<test::FnField>([hn](Vec2 p) {
      const Vec2 q = p - Vec2{-0.2, 0.5};
      const double r = norm(q), dd = (r - 0.9) / 0.01;
      const double h = hn + (0.05 - hn) * (1 - std::exp(-dd * dd));
      const Vec2 n = q * (1 / r), t{-n.y, n.x};
      return Metric2::from_sym(Sym2{n.x * n.x / (h * h) + t.x * t.x / 0.0025,
                                    n.x * n.y / (h * h) + t.x * t.y / 0.0025,
                                    n.y * n.y / (h * h) + t.y * t.y / 0.0025});
    });
    Domain d = Domain::unit_square();
    BoundaryLoop hole;
    for (int i = 0; i < 64; ++i) {
      const double a = -2 * kPi * i / 64;
      hole.points.push_back({0.3 + 0.15 * std::cos(a), 0.5 + 0.15 * std::sin(a)});
    }
    hole.corner.assign(64, true);  // every vertex kept, so the boundary check is exact
    d.loops.push_back(hole);
    AdaptResult res;
    check_adapt(name, d, f, 75, {}, &res, 75);
    EXPECT_LE(res.report.edge_length.max, 2.0) << name;
    // Observed aligned: 78.0% (hn = 2e-3: 205 anisotropic edges in all, a band 0.02 wide
    // where a few rows decide; 86.9% before the fronts went finest first) and 91.3% (5e-4).
    EXPECT_GE(res.report.alignment.pct_within_10deg, hn > 1e-3 ? 75.0 : 88.0) << name;
  }
}

// A circular shock of radius 0.787 about (-0.238, 0.832) whose core (normal size 1.04e-4, a
// Gaussian of half-width 3.7e-3) is twenty times narrower than the coarse size 0.083, between
// three holes (a case of amesh_stress --kind cshock, seed 162). Coarse vertices fan into the
// core at grazing angles: an edge from one of them to a core vertex carries its whole 8-point
// measure (2.19) at the quadrature point next to the core, and every split point that measure
// or the walk proposes lies within the core's rows. The repair then scans the edge at fixed
// fractions for a split with a short part. Observed max 8-point length: 2.19 before, 1.89.
TEST(Adapt, EdgeGrazingIntoAShocksCoreIsSplit) {
  const Vec2 o{-0.23766127095797285, 0.83191077286133153};
  const double R = 0.78676268210227085, hn = 1.0377866003029158e-4, w = 3.676396439460211e-3,
               hmax = 0.082831393982703019;
  auto f = std::make_shared<test::FnField>([=](Vec2 p) {
    const Vec2 q = p - o;
    const double r = std::max(1e-12, norm(q)), d = (r - R) / w;
    const double h = hn + (hmax - hn) * (1 - std::exp(-d * d));
    const Vec2 n = q * (1 / r), t{-n.y, n.x};
    const double a = 1 / (h * h), b = 1 / (hmax * hmax);
    return Metric2::from_sym(Sym2{a * n.x * n.x + b * t.x * t.x, a * n.x * n.y + b * t.x * t.y,
                                  a * n.y * n.y + b * t.y * t.y});
  });
  Domain d = Domain::unit_square();
  const struct {
    Vec2 c;
    double r;
    int n;
  } holes[] = {{{0.71616537805937341, 0.18308424106689425}, 0.061043217868601951, 27},
               {{0.79137934665577192, 0.76330057407033047}, 0.092190684362317685, 30},
               {{0.33794859943501304, 0.4345197561732872}, 0.059353394736180176, 44}};
  for (const auto& h : holes) {
    BoundaryLoop l;
    l.points = test::circle(h.c, h.r, h.n, /*cw=*/true);
    d.loops.push_back(l);
  }
  auto r = adapt({d, f});
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  EXPECT_TRUE(r->report.validity.ok);
  ::testing::Test::RecordProperty("grazing_max_lm", std::to_string(r->report.edge_length.max));
  EXPECT_LE(r->report.edge_length.max, 2.0);
}

// The 48 thin straight shocks of the two tests below: a Gaussian dip of the normal size to hn,
// of half-width w, across the unit square at angle `ang` through (0.5, off); size 0.08 along.
template <typename F>
void for_each_thin_shock(const F& run) {
  for (double ang : {0.3, 0.7, 1.1, 1.9}) {
    for (double w : {0.002, 0.003, 0.004}) {
      for (double hn : {1e-3, 3e-3}) {
        for (double off : {0.37, 0.52}) {
          const Vec2 n{std::cos(ang), std::sin(ang)}, t{-n.y, n.x};
          auto f = std::make_shared<test::FnField>([=](Vec2 p) {
            const double d = dot(p - Vec2{0.5, off}, n) / w;
            const double h = hn + (0.08 - hn) * (1 - std::exp(-d * d));
            return Metric2::from_sym(Sym2{n.x * n.x / (h * h) + t.x * t.x / 0.0064,
                                          n.x * n.y / (h * h) + t.x * t.y / 0.0064,
                                          n.y * n.y / (h * h) + t.y * t.y / 0.0064});
          });
          SCOPED_TRACE("angle " + std::to_string(ang) + " w " + std::to_string(w) + " hn " +
                       std::to_string(hn) + " offset " + std::to_string(off));
          run(f);
        }
      }
    }
  }
}

// Straight shocks narrower than the coarse size (Gaussian core of half-width w = 2-4e-3 with a
// normal size of 1-3e-3, 0.08 elsewhere), across the square at four angles: the placement's walks
// and the fill's screens sample them every ~5e-3 and miss some, while the report (as
// evaluate.py) measures each edge at 8 points. Observed over these 48 runs before the report's
// recheck and the boundary's 8-point check of its chords: 31 with an edge above 2 (up to 10.8; a
// boundary chord 3.19); after: none (max 1.98). Without the report (compute_report = false, so
// without its repair) 30 of them kept an edge above 2 with 4-point screens (up to 10.8), 36 with
// the screens at the edges' thirds (up to 7.6); with a gradation of 1.5, 4 (5.5) and 5 (3.6).
TEST(Adapt, ShocksNarrowerThanTheCoarseSizeKeepEdgesBelowTwo) {
  int runs = 0;
  for_each_thin_shock([&](const std::shared_ptr<test::FnField>& f) {
    auto r = adapt({Domain::unit_square(), f}, AdaptOptions{});
    ASSERT_TRUE(r.has_value()) << r.status().to_string();
    EXPECT_TRUE(r->report.validity.ok) << r->report.validity.first_problem;
    EXPECT_LE(r->report.edge_length.max, 2.0);
    EXPECT_TRUE(r->warnings.empty()) << r->warnings.front();
    ++runs;
  });
  EXPECT_EQ(runs, 48);
}

// A circular shock (radius 0.96, normal size 1.1e-4 in a Gaussian core of half-width 0.012,
// 0.096 along it) across an L-shape. A chord of the size asked along the shock leaves its core
// by 1.2e-3, 11 normal sizes: no straight unit element follows such a metric (22% of the
// angles are above 160 degrees), but none may be longer than 2. Observed: max 2.17 when the
// report's repair kept the usual distance to the boundary (its split point, in the core next
// to the reentrant side, was refused), 1.86 with half of it as a last try.
// The same shocks with a gradation: the generator follows the graded field (the input sampled at
// a first mesh's vertices and interpolated between them), which is coarser than the input across
// a shock that mesh did not resolve; the report's repair measures and splits in the input metric,
// the one the report measures. It measured in the graded field and found nothing to split: 12 of
// the 48 meshes kept an edge above 2 (up to 3.9); then 1 (2.6); none since the generator follows
// the graded field intersected with the input (never coarser than it): max 1.996.
TEST(Adapt, ShocksNarrowerThanTheCoarseSizeWithAGradationKeepEdgesBelowTwo) {
  int runs = 0, long_edges = 0;
  for_each_thin_shock([&](const std::shared_ptr<test::FnField>& f) {
    AdaptOptions opt;
    opt.gradation = 1.5;
    auto r = adapt({Domain::unit_square(), f}, opt);
    ASSERT_TRUE(r.has_value()) << r.status().to_string();
    EXPECT_TRUE(r->report.validity.ok) << r->report.validity.first_problem;
    ::testing::Test::RecordProperty("graded_shock_" + std::to_string(runs) + "_max",
                                    std::to_string(r->report.edge_length.max));
    EXPECT_LE(r->report.edge_length.max, 2.0);
    if (r->report.edge_length.max > 2.0) ++long_edges;
    ++runs;
  });
  EXPECT_EQ(runs, 48);
  EXPECT_EQ(long_edges, 0);
}

TEST(Adapt, CurvedShockTighterThanItsCurvatureAllowsKeepsEdgesBelowTwo) {
  BoundaryLoop l;
  l.points = {{0, 0}, {1, 0}, {1, 0.65}, {0.69, 0.65}, {0.69, 1}, {0, 1}};
  Domain d;
  d.loops = {l};
  auto f = std::make_shared<test::FnField>([](Vec2 p) {
    const Vec2 q = p - Vec2{1.05, -0.467};
    const double r = norm(q), dd = (r - 0.96) / 0.012;
    const double h = 1.1e-4 + (0.096 - 1.1e-4) * (1 - std::exp(-dd * dd)), ht = 0.096;
    const Vec2 n = q * (1 / r), t{-n.y, n.x};
    return Metric2::from_sym(Sym2{n.x * n.x / (h * h) + t.x * t.x / (ht * ht),
                                  n.x * n.y / (h * h) + t.x * t.y / (ht * ht),
                                  n.y * n.y / (h * h) + t.y * t.y / (ht * ht)});
  });
  auto r = adapt({d, f}, AdaptOptions{});
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  EXPECT_TRUE(r->report.validity.ok) << r->report.validity.first_problem;
  EXPECT_LE(r->report.edge_length.max, 2.0);
  EXPECT_TRUE(r->warnings.empty()) << r->warnings.front();
}

// Circular shocks (normal size 1.1e-4 or 2e-4 in a Gaussian core of half-width 0.01 or 0.02,
// 0.08 along and elsewhere) through the point (0.4, 0) of the square's bottom wall, meeting it
// at 10-60 degrees (radius 0.3 or 0.6). Next to the wall the rows of such a core run nearly
// along the wall, and the report's repair found the splits of an edge from a wall vertex into
// the core refused: its field midpoint lay too close to the wall or to a wall vertex. Last, a
// third of the edge's measure from either end with half the limits, then its middle and thirds
// with a quarter of them, where both parts are then short: 21 of these 32 meshes kept an edge
// above 2 (up to 4.4) before, 10 with the half limits only (up to 4.1), none now (max 1.997).
TEST(Adapt, CurvedShocksMeetingAWallKeepEdgesBelowTwo) {
  int runs = 0, long_edges = 0;
  double worst = 0;
  for (double radius : {0.3, 0.6})
    for (double deg : {100.0, 115.0, 130.0, 150.0})
      for (double hn : {1.1e-4, 2e-4})
        for (double w : {0.01, 0.02}) {
          const double phi = deg * kPi / 180, hmax = 0.08;
          const Vec2 o{0.4 + radius * std::cos(phi), radius * std::sin(phi)};
          auto f = std::make_shared<test::FnField>([=](Vec2 p) {
            const Vec2 q = p - o;
            const double r = std::max(1e-12, norm(q)), d = (r - radius) / w;
            const double h = hn + (hmax - hn) * (1 - std::exp(-d * d));
            const Vec2 n = q * (1 / r), t{-n.y, n.x};
            return Metric2::from_sym(Sym2{n.x * n.x / (h * h) + t.x * t.x / (hmax * hmax),
                                          n.x * n.y / (h * h) + t.x * t.y / (hmax * hmax),
                                          n.y * n.y / (h * h) + t.y * t.y / (hmax * hmax)});
          });
          auto r = adapt({Domain::unit_square(), f}, AdaptOptions{});
          ASSERT_TRUE(r.has_value()) << r.status().to_string();
          EXPECT_TRUE(r->report.validity.ok) << r->report.validity.first_problem;
          if (r->report.edge_length.max > 2.0) ++long_edges;
          worst = std::max(worst, r->report.edge_length.max);
          ++runs;
        }
  ::testing::Test::RecordProperty("long_edge_meshes", std::to_string(long_edges));
  ::testing::Test::RecordProperty("worst", std::to_string(worst));
  EXPECT_EQ(runs, 32);
  EXPECT_LE(long_edges, 2);
  EXPECT_LE(worst, 2.5);
}

// chi on the L-shape: the reentrant corner cuts both fronts. Observed: 5026 vertices, max
// 1.88 (2.27 before the last-resort flips), 4.1% of angles above 120 degrees.
TEST(Adapt, ChiOnTheLShapeKeepsEdgesBelowTwo) {
  AdaptResult res;
  check_adapt("l_chi", l_shape(), analytic("chi"), 75, {}, &res, 75);
  EXPECT_LE(res.report.edge_length.max, 2.0);
  EXPECT_LE(res.report.angles.pct_gt120, 6.0);
}

// A wavy layer y = 0.5 + 0.1 sin 6x (normal size 5e-4 growing by 0.2 per unit distance, 0.05
// along) on a square with two holes. Observed before the last pass that splits the edges the
// report measures above 1.9: max 2.27 with the layer's normal as the metric's eigenvector, 3.15
// with the eigenvectors left on the axes (a metric no aligned edge can follow across the
// slope); after: 1.90 and 1.92.
TEST(Adapt, WavyLayerBetweenTwoHolesKeepsEdgesBelowTwo) {
  for (bool follow : {true, false}) {
    const std::string name = follow ? "wavy_normal" : "wavy_axes";
    auto f = std::make_shared<test::FnField>([follow](Vec2 p) {
      const double dd = std::abs(p.y - 0.5 - 0.1 * std::sin(6 * p.x));
      const double hn = std::min(0.05, 5e-4 + 0.2 * dd);
      const Vec2 n = follow ? normalized(Vec2{-0.6 * std::cos(6 * p.x), 1.0}) : Vec2{0, 1};
      const Vec2 t{-n.y, n.x};
      return Metric2::from_sym(Sym2{n.x * n.x / (hn * hn) + t.x * t.x / 0.0025,
                                    n.x * n.y / (hn * hn) + t.x * t.y / 0.0025,
                                    n.y * n.y / (hn * hn) + t.y * t.y / 0.0025});
    });
    Domain d = Domain::unit_square();
    for (auto [c, r] : {std::pair{Vec2{0.25, 0.3}, 0.08}, std::pair{Vec2{0.7, 0.7}, 0.12}}) {
      BoundaryLoop hole;
      for (int i = 0; i < 48; ++i) {
        const double a = -2 * kPi * i / 48;
        hole.points.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
      }
      hole.corner.assign(48, true);
      d.loops.push_back(hole);
    }
    AdaptResult res;
    check_adapt(name, d, f, 75, {}, &res, 75);
    EXPECT_LE(res.report.edge_length.max, 2.0) << name;
    EXPECT_TRUE(res.warnings.empty()) << name;
  }
}

// NACA 0012 (100 points, closed sharp trailing edge) at 4 degrees in the box [-1,2] x [-1,1],
// a hole with a boundary-layer metric: normal size 1e-4 growing by 0.25 per unit distance from
// the profile (anisotropy 100 at the wall), tangential 0.01 growing by 0.5, both capped at 0.1;
// the normal is that of the nearest point of the profile (of its segment on the profile
// itself). The layer wraps a leading edge whose radius (0.016) is near the tangential size and
// meets itself at the trailing edge, a corner of about 16 degrees. With every profile point a
// corner (the boundary checked to 1e-12 by check_adapt) and without flags (a smooth curve
// resampled by chords between its corners: vertices on it, the trailing edge kept). Observed
// (flagged / not): 4393 / 4421 vertices, 1.69 / 1.38% of the angles above 120, 0.82 / 0.44%
// above 160, max 1.99 / 1.99, 88.2 / 87.0% aligned (2.30 / 2.27%, 0.80 / 0.60% and 87.2 /
// 86.1% before rows dropped columns rather than merging two points at their midpoint).
TEST(Adapt, BoundaryLayerAroundAnAirfoil) {
  constexpr int n = 100;
  const double ca = std::cos(4 * kPi / 180), sa = std::sin(4 * kPi / 180);
  BoundaryLoop wing;
  for (int i = 0; i < n; ++i) {  // upper surface from the trailing edge, then the lower one
    const double th = 2 * kPi * i / n;
    const double x = 0.5 * (1 + std::cos(th));
    const double yt = 0.6 * (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x +
                             0.2843 * x * x * x - 0.1036 * x * x * x * x);
    const double y = i == 0 ? 0.0 : (th < kPi ? yt : -yt);
    wing.points.push_back({ca * x + sa * y, -sa * x + ca * y});
  }
  const std::vector<std::vector<Vec2>> w = {wing.points};
  auto f = std::make_shared<test::FnField>([w](Vec2 p) {
    Vec2 nrm{0, 1};
    const double best = test::nearest_wall(w, p, &nrm);
    const double ht = std::min(0.1, 0.01 + 0.5 * best);
    const double hn = std::min(ht, 1e-4 + 0.25 * best);
    const Vec2 t{-nrm.y, nrm.x};
    const double a = 1 / (hn * hn), b = 1 / (ht * ht);
    return Metric2::from_sym(Sym2{a * nrm.x * nrm.x + b * t.x * t.x,
                                  a * nrm.x * nrm.y + b * t.x * t.y,
                                  a * nrm.y * nrm.y + b * t.y * t.y});
  });
  for (bool flagged : {true, false}) {
    SCOPED_TRACE(flagged ? "every point a corner" : "no corner flags");
    Domain d = Domain::rectangle({-1, -1}, {2, 1});
    d.loops.push_back(wing);
    if (flagged) d.loops.back().corner.assign(n, true);
    AdaptResult res;
    if (flagged) {
      check_adapt("airfoil_layer", d, f, 75, {}, &res, 75);
    } else {
      auto r = adapt({d, f});
      ASSERT_TRUE(r.has_value()) << r.status().to_string();
      res = std::move(*r);
      EXPECT_TRUE(res.report.validity.ok) << res.report.validity.first_problem;
      for (Index e = 0; e < res.mesh.num_edges(); ++e) {
        for (Index v : res.mesh.edge[e])
          EXPECT_LE(boundary_distance(d, res.mesh.xy[v]), 1e-12) << "edge " << e;
      }
    }
    const QualityReport& q = res.report;
    const std::string p = flagged ? "airfoil_flagged_" : "airfoil_smooth_";
    ::testing::Test::RecordProperty(p + "nv", static_cast<int>(res.mesh.num_vertices()));
    ::testing::Test::RecordProperty(p + "gt120", std::to_string(q.angles.pct_gt120));
    ::testing::Test::RecordProperty(p + "gt160", std::to_string(q.angles.pct_gt160));
    ::testing::Test::RecordProperty(p + "max", std::to_string(q.edge_length.max));
    ::testing::Test::RecordProperty(p + "aligned", std::to_string(q.alignment.pct_within_10deg));
    EXPECT_LE(q.edge_length.max, 2.0);
    EXPECT_LE(q.angles.pct_gt120, 4.0);
    EXPECT_LE(q.angles.pct_gt160, 1.5);
    EXPECT_GE(q.alignment.pct_within_10deg, 80.0);
    // The trailing edge (a corner by its angle) is a vertex of the mesh.
    EXPECT_NE(std::find(res.mesh.xy.begin(), res.mesh.xy.end(), wing.points[0]), res.mesh.xy.end());
  }
}

// A boundary layer about a cylinder of radius 0.1 (a polygon of 2000 points, whose chords sag
// 1.2e-7 below the circle) in the box [-0.5, 0.5]^2: normal size 1e-5 at the wall growing by 0.2
// per unit distance, tangential 0.05 growing likewise, both capped at 0.1. The bend cap keeps
// the tangential size near 1.75 sqrt(R h), so it grows with the normal size and the rows drop
// columns on the way out; where two points of a row from neighbouring columns came too close,
// both went to their midpoint, over the middle of the row's edge below: the next row's
// triangles there were all flat (apexes over the middle of edges ~100 times longer than the
// triangles are tall). The row now ends the column, keeping the first point over its own
// source. Observed: 3.1% of the angles above 160 degrees before, 1.2% after.
TEST(Adapt, BoundaryLayerAboutACylinderDropsColumnsCleanly) {
  const double rc = 0.1;
  auto f = std::make_shared<test::FnField>([rc](Vec2 p) {
    const double r = std::max(1e-12, norm(p)), d = std::max(0.0, r - rc);
    const double hn = std::min(0.1, 1e-5 + 0.2 * d);
    const double ht = std::max(hn, std::min(0.1, 0.05 + 0.2 * d));
    const Vec2 n = p * (1 / r), t{-n.y, n.x};
    const double a = 1 / (hn * hn), b = 1 / (ht * ht);
    return Metric2::from_sym(Sym2{a * n.x * n.x + b * t.x * t.x, a * n.x * n.y + b * t.x * t.y,
                                  a * n.y * n.y + b * t.y * t.y});
  });
  Domain d = Domain::rectangle({-0.5, -0.5}, {0.5, 0.5});
  BoundaryLoop hole;
  hole.points = test::circle({0, 0}, rc, 2000, /*cw=*/true);
  d.loops.push_back(hole);
  auto r = adapt({d, f});
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  EXPECT_TRUE(r->report.validity.ok);
  EXPECT_LE(r->report.edge_length.max, 2.0);
  ::testing::Test::RecordProperty("cylinder_pct_gt160", std::to_string(r->report.angles.pct_gt160));
  EXPECT_LE(r->report.angles.pct_gt160, 1.8);
  EXPECT_GE(r->report.alignment.pct_within_10deg, 95.0);
  double dropped = 0;
  for (const auto& [k, v] : r->counters)
    if (k == "columns_dropped") dropped = v;
  EXPECT_GT(dropped, 0.0);
}

// Boundary layers on all four walls of the square, each point taking the layer of its nearest
// wall (normal size 1e-4 growing by 0.1 or 0.3, tangential 0.01 growing by 0.5): the metric is
// discontinuous across each corner's bisector, fine across the bottom wall on one side and
// across the left wall on the other, and coarse across the other wall on either side. The
// report's repair split the corners' long edges at points each too close to a wall in its own
// metric alone, and refused them all: edges of 5.14 and 4.23 stayed. It now also measures a
// wall's distance in the metric at the foot on it (the mean of the two, as for vertices).
// Observed: max 1.93 and 1.87.
TEST(Adapt, BoundaryLayersMeetingAtCornersKeepEdgesBelowTwo) {
  for (double g : {0.1, 0.3}) {
    auto f = std::make_shared<test::FnField>([g](Vec2 p) {
      const double dist[4] = {p.y, 1 - p.x, 1 - p.y, p.x};
      const Vec2 normal[4] = {{0, 1}, {1, 0}, {0, 1}, {1, 0}};
      const int k = static_cast<int>(std::min_element(dist, dist + 4) - dist);
      const double d = std::max(0.0, dist[k]);
      const double ht = std::min(0.1, 0.01 + 0.5 * d), hn = std::min(ht, 1e-4 + g * d);
      const Vec2 n = normal[k], t{-n.y, n.x};
      const double a = 1 / (hn * hn), b = 1 / (ht * ht);
      return Metric2::from_sym(Sym2{a * n.x * n.x + b * t.x * t.x, a * n.x * n.y + b * t.x * t.y,
                                    a * n.y * n.y + b * t.y * t.y});
    });
    AdaptResult res;
    check_adapt("corner_layers_" + std::to_string(g), Domain::unit_square(), f, 75, {}, &res, 75);
    EXPECT_LE(res.report.edge_length.max, 2.0) << g;
    EXPECT_TRUE(res.warnings.empty()) << g;
  }
}

// Acute corners: wedges of 5 and 1 degrees at a uniform size (the corner's own triangles are as
// thin as the corner; none may be inverted or flat, and the boundary is kept). Observed: 543
// and 222 vertices, max 1.69 and 1.70, smallest angle 5.0 and 1.0 degrees (the corners').
TEST(Adapt, AcuteWedges) {
  for (double deg : {5.0, 1.0}) {
    const double a = deg * kPi / 180;
    BoundaryLoop l;
    l.points = {{0, 0}, {1, 0}, {std::cos(a), std::sin(a)}};
    Domain d;
    d.loops.push_back(l);
    AdaptResult res;
    check_adapt("wedge_" + std::to_string(static_cast<int>(deg)), d,
                analytic("uniform", {{"h", 0.01}}), 75, {}, &res, 75);
    EXPECT_LE(res.report.edge_length.max, 2.0) << deg;
    EXPECT_NEAR(res.report.angles.min, deg, 0.5) << deg;
  }
}

// A straight tanh layer (diag): when every front advanced generation by generation, the fronts
// from both sides met in the layer's middle with their columns staggered, a seam of triangles
// near 180 degrees: 2.2% of the angles above 120. With the finest steps first one front
// crosses the layer and the others meet it where elements are coarse. Observed: 360 vertices,
// 0.21% above 120.
// Right triangles everywhere (equilateral_below off): the vertex bound is for their packing.
TEST(Adapt, FinestFrontsFirstLeaveNoSeamInALayer) {
  AdaptOptions right;
  right.equilateral_below = 0.0;
  auto r = adapt({Domain::unit_square(), analytic("diag")}, right);
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  EXPECT_TRUE(r->report.validity.ok);
  EXPECT_LE(r->report.angles.pct_gt120, 1.0);
  EXPECT_LE(r->mesh.num_vertices(), 365);
}

// A straight Gaussian shock (size 1e-4 across at its core, 0.1 elsewhere, width 0.005) crossed
// by the fronts from both sides of the square. By their own sizes alone, the front that crossed
// the core first stopped just past it (its steps grow there) and the other came all the way to
// the core: they met in it with their columns staggered, 4.7% of the angles above 120 degrees.
// A front edge is now queued no coarser than 3 octaves above the generation that made it, and
// the first front carries on out of the core. Observed: 2.4%, 1.5% above 160 (3.3% before), with
// right triangles everywhere; with the equilateral zones (the default) docs/metric.md has it.
TEST(Adapt, FrontsMeetOutsideAShocksCore) {
  AdaptOptions right;
  right.equilateral_below = 0.0;
  auto f = std::make_shared<test::FnField>([](Vec2 p) {
    const Vec2 n = normalized(Vec2{-0.4, 1.0});
    const double dd = p.y - 0.3 - 0.4 * p.x;
    const double hn = 1e-4 + (0.1 - 1e-4) * (1 - std::exp(-(dd / 0.005) * (dd / 0.005)));
    const Vec2 t{-n.y, n.x};
    const double a = 1 / (hn * hn), b = 1 / (0.1 * 0.1);
    return Metric2::from_sym(Sym2{a * n.x * n.x + b * t.x * t.x, a * n.x * n.y + b * t.x * t.y,
                                  a * n.y * n.y + b * t.y * t.y});
  });
  auto r = adapt({Domain::unit_square(), f}, right);
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  EXPECT_TRUE(r->report.validity.ok);
  ::testing::Test::RecordProperty("shock_pct_gt120", std::to_string(r->report.angles.pct_gt120));
  EXPECT_LE(r->report.angles.pct_gt120, 3.5);
  EXPECT_LE(r->report.angles.pct_gt160, 2.5);
  EXPECT_LE(r->report.edge_length.max, 2.0);
}

// The circle case's metric with other sizes and centre (amesh_stress --kind rings): radial size
// h1 at radius R about c (x5 per 0.1 away from R), tangential h2 (x2 per 0.1), both up to 0.1.
std::shared_ptr<const MetricField> ring_field(Vec2 c, double R, double h1, double h2) {
  return std::make_shared<test::FnField>([=](Vec2 p) {
    const Vec2 q = p - c;
    const double r = norm(q), a = 10 * std::abs(R - r);
    return Metric2::from_sizes(std::min(h1 * std::pow(5.0, a), 0.1),
                               std::min(h2 * std::pow(2.0, a), 0.1),
                               std::atan2(q.y, q.x));  // h1 along the radius
  });
}

// The circle case's layer four times thinner (radial size 5e-4 at r = 0.75, tangential 0.05):
// a straight edge of 0.05 along it turns 0.067 away from it, 6.7 radial sizes at its ends, so
// the metric asks for edges no straight-sided mesh has. Without the bend cap the rows of the
// fronts stopped where their edges grew too long and the fill split them into columns with no
// order: 8.6% of the angles above 160 degrees. With it (tangential size capped at
// 1.75 sqrt(R h1) = 0.034 at the core) the layer is meshed in rows and columns. Observed:
// 0.31% above 160 with the cap (0.36% before rows dropped columns), 8.6% without.
TEST(Adapt, BendCapKeepsRowsAlongAThinCurvedLayer) {
  const auto f = ring_field({0, 0}, 0.75, 5e-4, 0.05);
  auto r = adapt({Domain::unit_square(), f});
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  EXPECT_TRUE(r->report.validity.ok);
  EXPECT_LE(r->report.edge_length.max, 2.0);
  ::testing::Test::RecordProperty("bend_pct_gt160", std::to_string(r->report.angles.pct_gt160));
  EXPECT_LE(r->report.angles.pct_gt160, 1.0);
  EXPECT_GE(r->report.alignment.pct_within_10deg, 95.0);
  AdaptOptions off;
  off.bend_limit = false;
  auto r0 = adapt({Domain::unit_square(), f}, off);
  ASSERT_TRUE(r0.has_value()) << r0.status().to_string();
  EXPECT_TRUE(r0->report.validity.ok);
  EXPECT_GE(r0->report.angles.pct_gt160, 4.0);  // the contrast: the cap is what does it
}

// A ring layer as thin as the bend cap binds on (radial size 2e-4 at r = 0.31 about (0, 0.1))
// meets the square's walls near right angles: the wall's points are spaced by the radial size
// and the rows of the mesh come within 0.6 of the capped tangential size of the wall, a strip
// no point fits in, crossed by fans of long edges where the rows' columns are wider than the
// wall's. The repair splits them at points whose closeness it measures in their own capped
// metric, as the vertices around were placed. In the field's own metric (tangential size 0.1,
// no cap) every split point there was within 0.25 of the wall, and the fans stayed.
// Observed: max 1.70; 23.7 when the repair measured that closeness in the field's metric.
TEST(Adapt, RepairSplitsFansAtAWallInTheBendCappedMetric) {
  const auto f = ring_field({0.0, 0.1}, 0.31, 2e-4, 0.072);
  auto r = adapt({Domain::unit_square(), f});
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  EXPECT_TRUE(r->report.validity.ok);
  ::testing::Test::RecordProperty("wall_ring_max_length",
                                  std::to_string(r->report.edge_length.max));
  EXPECT_LE(r->report.edge_length.max, 2.0);
  EXPECT_TRUE(r->warnings.empty());
}

// A ring layer (radial size 1.5e-4 at r = 0.46 about (0, -0.06), long size 0.032) across a
// channel 0.05 high, narrower than the coarse size: no front crosses the layer there, and the
// placements from the walls inside it stepped along its fine direction, nearly along the
// walls in the metric, each refused as too close to them; the fill then made the whole layer,
// in no order. The walls' second pass (advance.cc, kAlongWall) steps along the layer from
// them. Observed: 0.54% of angles above 160 degrees (3437 vertices); 17.5% before.
TEST(Adapt, LayerAcrossANarrowChannelIsMeshedFromItsWalls) {
  const auto f = ring_field({0.0, -0.06}, 0.46, 1.5e-4, 0.032);
  auto r = adapt({Domain::rectangle({0, 0}, {1, 0.05}), f});
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  EXPECT_TRUE(r->report.validity.ok);
  EXPECT_LE(r->report.edge_length.max, 2.0);
  ::testing::Test::RecordProperty("channel_layer_pct_gt160",
                                  std::to_string(r->report.angles.pct_gt160));
  EXPECT_LE(r->report.angles.pct_gt160, 2.0);
  EXPECT_LE(r->report.angles.pct_gt120, 3.0);
}

// P1 interpolation error of chi's function on its mesh, as ../shared/eval/interp_error.py
// computes it (a level-8 barycentric lattice per triangle). The largest errors were in
// triangles with every edge near 1.7 where fronts met (the fill split only edges above 1.8:
// L-inf 0.0054), then in holes of the point set that the vertex metrics do not show: a front
// meeting the side, the two layers crossing (edges 1.5-1.8 in the centroid's metric, 0.0053).
// Observed: 0.0047 (target 0.005; 0.0045 before the bend cap; at scales 0.9-1.1 0.0044-0.0055,
// 0.0042-0.0055 without the cap).
TEST(Adapt, ChiInterpolationErrorStaysWithinTarget) {
  auto r = adapt({Domain::unit_square(), analytic("chi")});
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  auto fn = analytic_function("chi");
  ASSERT_TRUE(fn.has_value());
  const Mesh& m = r->mesh;
  std::vector<double> fv(m.xy.size());
  for (std::size_t i = 0; i < m.xy.size(); ++i) fv[i] = (*fn)(m.xy[i]);
  double linf = 0;
  for (const auto& t : m.tri) {
    for (int i = 0; i <= 8; ++i)
      for (int j = 0; j <= 8 - i; ++j) {
        const double b1 = i / 8.0, b2 = j / 8.0, b0 = 1 - b1 - b2;
        const Vec2 x = m.xy[t[0]] * b0 + m.xy[t[1]] * b1 + m.xy[t[2]] * b2;
        linf = std::max(linf, std::abs((*fn)(x) - (b0 * fv[t[0]] + b1 * fv[t[1]] + b2 * fv[t[2]])));
      }
  }
  ::testing::Test::RecordProperty("chi_linf", std::to_string(linf));
  EXPECT_LE(linf, 0.005);
}

// Candidates are checked against every vertex within reach in the metric, not only those a
// fixed number of triangles away: with the fine zones meshed first a point can fall into a
// long triangle not yet refined, and columns of near-duplicates 0.01 apart appeared (circle).
// Observed shortest edge: 0.59 (circle), 0.34 (chi).
TEST(Adapt, NoNearDuplicateVertices) {
  for (const char* name : {"circle", "chi"}) {
    auto r = adapt({Domain::unit_square(), analytic(name)});
    ASSERT_TRUE(r.has_value()) << r.status().to_string();
    EXPECT_GE(r->report.edge_length.min, 0.3) << name;
  }
}

// cross is symmetric about x = 0.5 and y = 0.5. Two candidates of one generation too close
// together used to be decided by which came first, i.e. by the vertex numbering, which a mirror
// reverses: 32% of the vertices had their mirror image in the mesh. Merged into their midpoint,
// 98% do (within 1e-9; the rest differ where three candidates met).
// The right-triangle fronts (equilateral_below off: an equilateral zone's smoothing visits the
// vertices in index order, which is not symmetric).
TEST(Adapt, CrossIsMirrorSymmetric) {
  AdaptOptions right;
  right.equilateral_below = 0.0;
  auto r = adapt({Domain::unit_square(), analytic("cross")}, right);
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  const auto& xy = r->mesh.xy;
  for (int axis = 0; axis < 2; ++axis) {
    int mirrored = 0;
    for (const Vec2& p : xy) {
      const Vec2 q = axis == 0 ? Vec2{1 - p.x, p.y} : Vec2{p.x, 1 - p.y};
      double best = 1e300;
      for (const Vec2& o : xy) best = std::min(best, norm(o - q));
      mirrored += best < 1e-9 ? 1 : 0;
    }
    ::testing::Test::RecordProperty("mirrored_axis" + std::to_string(axis), mirrored);
    EXPECT_GE(mirrored, 0.95 * static_cast<double>(xy.size())) << "axis " << axis;
  }
}

// A metric whose directions turn with the radius (20 rad per unit, 0.002 x 0.05): chains of
// points along the eigenvectors gave a triangle positive to the exact predicates but of zero
// area as a reader computes it from the written doubles (evaluate.py calls such a mesh
// invalid). The last pass flips such triangles away. Observed (a driver built outside CMake,
// whose cos/sin round the metric differently): one zero-area triangle in 24167 vertices before
// that pass, smallest area 8.9e-8 after; FlipFlat.* tests the pass itself.
TEST(Adapt, NoTriangleIsFlatToAFloatingPointReader) {
  auto f = std::make_shared<test::FnField>([](Vec2 p) {
    const double a = 20 * std::hypot(p.x - 0.5, p.y - 0.5);
    const Vec2 n{std::cos(a), std::sin(a)}, t{-n.y, n.x};
    const double hn = 0.002, ht = 0.05;
    return Metric2::from_sym(Sym2{n.x * n.x / (hn * hn) + t.x * t.x / (ht * ht),
                                  n.x * n.y / (hn * hn) + t.x * t.y / (ht * ht),
                                  n.y * n.y / (hn * hn) + t.y * t.y / (ht * ht)});
  });
  auto r = adapt({Domain::unit_square(), f});
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  EXPECT_TRUE(r->report.validity.ok);
  const auto& m = r->mesh;
  int flat = 0;
  for (const auto& t : m.tri) {
    const Vec2 a = m.xy[t[0]], b = m.xy[t[1]], c = m.xy[t[2]];
    flat += (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x) <= 0 ? 1 : 0;
  }
  EXPECT_EQ(flat, 0);
}

// Where the metric cannot be met the result says so: how many edges are longer than 2 and
// where the longest is. Here a band 1e-3 wide across the square with a normal size 2500x
// smaller than outside it (a jump, no gradation): observed 21 edges above 2, the longest 20.7
// where the band meets a side. A metric that can be met gives no warning.
TEST(Adapt, WarnsWhereEdgesStayLongerThanTwo) {
  auto jump = std::make_shared<test::FnField>([](Vec2 p) {
    const Vec2 n = normalized(Vec2{-0.4, 1.0});
    const double hn = std::abs(dot(p - Vec2{0, 0.3}, n)) < 5e-4 ? 2e-5 : 0.05;
    const Vec2 t{-n.y, n.x};
    return Metric2::from_sym(Sym2{n.x * n.x / (hn * hn) + t.x * t.x / 0.0025,
                                  n.x * n.y / (hn * hn) + t.x * t.y / 0.0025,
                                  n.y * n.y / (hn * hn) + t.y * t.y / 0.0025});
  });
  auto r = adapt({Domain::unit_square(), jump});
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  ASSERT_GT(r->report.edge_length.max, 2.0);
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_NE(r->warnings[0].find("longer than 2 in the metric"), std::string::npos)
      << r->warnings[0];
  EXPECT_NE(r->warnings[0].find("near ("), std::string::npos) << r->warnings[0];
  auto ok = adapt({Domain::unit_square(), analytic("uniform", {{"h", 0.05}})});
  ASSERT_TRUE(ok.has_value());
  EXPECT_LE(ok->report.edge_length.max, 2.0);
  EXPECT_TRUE(ok->warnings.empty());
}

TEST(Adapt, Deterministic) {
  const Domain d = square_with_round_hole();
  auto f = analytic("cross", {{"scale", 0.25}});
  auto a = adapt({d, f});
  auto b = adapt({d, f});
  ASSERT_TRUE(a.has_value() && b.has_value());
  ASSERT_EQ(a->mesh.xy.size(), b->mesh.xy.size());
  ASSERT_EQ(a->mesh.tri.size(), b->mesh.tri.size());
  EXPECT_EQ(std::memcmp(a->mesh.xy.data(), b->mesh.xy.data(), a->mesh.xy.size() * sizeof(Vec2)), 0);
  EXPECT_EQ(a->mesh.tri, b->mesh.tri);
  EXPECT_EQ(a->mesh.edge, b->mesh.edge);
  EXPECT_EQ(a->mesh.edge_ref, b->mesh.edge_ref);
  EXPECT_EQ(a->mesh.corners, b->mesh.corners);
}

TEST(Adapt, CancellationIsPrompt) {
  // A run that takes a while (uniform h = 0.004 on the square, 63k vertices, 392 polls in 0.7 s
  // when never cancelled): the predicate says stop on its k-th poll (k = 1: in the boundary
  // stage; 100, 300: while inserting); adapt must return CANCELLED soon after. Observed
  // latency: < 0.2 ms.
  const Domain d = Domain::unit_square();
  auto f = analytic("uniform", {{"h", 0.004}});
  for (int k : {1, 100, 300}) {
    SCOPED_TRACE("k = " + std::to_string(k));
    int polls = 0;
    double said_stop = 0;
    AdaptOptions opt;
    opt.compute_report = false;
    auto r = adapt({d, f}, opt, {}, [&] {
      if (++polls >= k) {
        if (polls == k) said_stop = thread_cpu_seconds();
        return true;
      }
      return false;
    });
    const double now = thread_cpu_seconds();
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.status().code(), StatusCode::kCancelled) << r.status().to_string();
    ASSERT_GE(polls, k);
    const double latency = now - said_stop;  // CPU seconds
    ::testing::Test::RecordProperty("cancel_latency_k" + std::to_string(k),
                                    std::to_string(latency));
    EXPECT_LT(latency, 0.25) << "adapt ran " << latency << " s after being told to stop";
  }
}

TEST(Adapt, PollsTheCancelPredicateOften) {
  // The longest stretch of generator work (CPU time of this thread) without a poll, and from
  // the last poll to the return, without the report (compute_quality, run after the last poll
  // and on worker threads, is not cancellable). Observed on 63k vertices: 120-210 ms CPU between
  // polls while the final passes (reconnect_all, flip_long_edges, the fill's and the repair's
  // scans) did not poll; 28-37 ms since they do, 3-4 ms of tail.
  const Domain d = Domain::unit_square();
  auto f = analytic("uniform", {{"h", 0.004}});
  AdaptOptions opt;
  opt.compute_report = false;
  double last = thread_cpu_seconds(), gap = 0;
  int polls = 0;
  auto r = adapt({d, f}, opt, {}, [&] {
    const double now = thread_cpu_seconds();
    gap = std::max(gap, now - last);
    last = now;
    ++polls;
    return false;
  });
  const double tail = thread_cpu_seconds() - last;
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  ::testing::Test::RecordProperty("poll_max_gap_cpu", std::to_string(gap));
  ::testing::Test::RecordProperty("poll_tail_cpu", std::to_string(tail));
  ::testing::Test::RecordProperty("polls", polls);
  EXPECT_GT(polls, 50);
  EXPECT_LT(gap, 0.2);
  EXPECT_LT(tail, 0.2);
}

TEST(Adapt, MaxVerticesGivesResourceExhausted) {
  auto f = analytic("uniform", {{"h", 0.05}});
  for (std::int64_t cap : {50, 100, 300}) {  // 80 boundary points, ~ 460 in all
    AdaptOptions opt;
    opt.max_vertices = cap;
    auto r = adapt({Domain::unit_square(), f}, opt);
    ASSERT_FALSE(r.has_value()) << "cap " << cap;
    EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted) << r.status().to_string();
  }
}

// A metric far finer than max_vertices allows is refused from its integral before the front
// starts (no "insert" progress), with the estimate in the message; one within twice the limit
// is generated until the limit is reached, as before; and a thin intense stripe, which the
// estimate's samples hit or miss at random, is never refused by it.
TEST(Adapt, MetricFarFinerThanMaxVerticesIsRefusedBeforeTheFront) {
  struct Run {
    double h;
    std::int64_t cap;
    bool refused_early;
  };
  for (const Run& run : {Run{1e-4, 1'000'000, true}, Run{1e-3, 200'000, true},
                         Run{0.02, 1'000, true}, Run{0.02, 2'000'000, false}}) {
    SCOPED_TRACE("h " + std::to_string(run.h) + " cap " + std::to_string(run.cap));
    AdaptOptions opt;
    opt.max_vertices = run.cap;
    bool inserting = false;
    auto r = adapt({Domain::unit_square(), analytic("uniform", {{"h", run.h}})}, opt,
                   [&](const Progress& p) { inserting = inserting || p.stage == "insert"; });
    if (run.refused_early) {
      ASSERT_FALSE(r.has_value());
      EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted);
      EXPECT_NE(r.status().message().find("asks for about"), std::string::npos)
          << r.status().to_string();
      EXPECT_FALSE(inserting);
    } else {
      ASSERT_TRUE(r.has_value()) << r.status().to_string();
      EXPECT_TRUE(inserting);
    }
  }
  // About 1.15 / h^2 = 2875 vertices for h = 0.02 (its integral: 2500): a cap of 2000 is within
  // the factor 2, so the front runs and stops at the cap.
  AdaptOptions opt;
  opt.max_vertices = 2000;
  auto r = adapt({Domain::unit_square(), analytic("uniform", {{"h", 0.02}})}, opt);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(r.status().message().find("reached max_vertices"), std::string::npos)
      << r.status().to_string();
  // A stripe of width 1e-3 asking for 1e-5 across it (its integral: 1000) on a 0.1 background
  // (100), with a cap of 1500: one of the first estimate's 256 samples in it weighs 3900, above
  // the limit 3000, while the second estimate's 2048 samples resolve it. At least one of these
  // positions is hit by the first estimate; none is refused by it.
  int hit = 0;
  for (int k = 0; k < 40; ++k) {
    const double y0 = 0.0123 + 0.0243 * k;
    SCOPED_TRACE("stripe at " + std::to_string(y0));
    auto f = std::make_shared<test::FnField>([y0](Vec2 p) {
      return std::abs(p.y - y0) < 5e-4 ? Metric2::from_sizes(0.1, 1e-5, 0.0)
                                       : Metric2::isotropic(0.1);
    });
    AdaptOptions o;
    o.max_vertices = 1500;
    test::Ctx c(f, o);
    auto bp = gen::discretize_boundary(Domain::unit_square(), c.ctx);
    ASSERT_TRUE(bp.has_value());
    auto tri = gen::initial_triangulation(*bp, c.ctx);
    ASSERT_TRUE(tri.has_value());
    if (gen::metric_complexity(*tri, c.ctx, 256, 0) > 3000) ++hit;
    auto rs = adapt({Domain::unit_square(), f}, o);
    if (!rs.has_value()) {
      EXPECT_EQ(rs.status().message().find("asks for about"), std::string::npos)
          << rs.status().to_string();
    }
  }
  EXPECT_GE(hit, 1);
}

TEST(Adapt, BoundaryFarFinerThanMaxVerticesIsRefusedBeforeItIsMeasured) {
  // A uniform size of 1e-9 or 1e-7 with the default 50M cap: the boundary alone asks for 4e9 or
  // 4e7 points, the interior for 1e18 or 1e14. Measuring the boundary piece by piece first took
  // 51 s and 7 GB (1e-9) before the pieces' budget refused it; at 1e-7 it was measured, and the
  // triangulation of its 4e7 points failed after 174 s and 11 GB (INTERNAL: point location
  // failed). The estimates refuse both before any boundary point is made, naming the size.
  for (double h : {1e-9, 1e-7}) {
    SCOPED_TRACE("h " + std::to_string(h));
    bool triangulated = false;
    auto r = adapt({Domain::unit_square(), analytic("uniform", {{"h", h}})}, AdaptOptions{},
                   [&](const Progress& p) { triangulated |= p.stage == "triangulate"; });
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted);
    EXPECT_NE(r.status().message().find("asks for about"), std::string::npos)
        << r.status().to_string();
    EXPECT_FALSE(triangulated);
  }
  // A boundary long in the metric inside a coarse domain: a thin fine band along the bottom
  // wall only (2e4 points along it, about 1e3 vertices inside it) with a cap of 5000: the
  // boundary's estimate refuses it.
  auto band = std::make_shared<test::FnField>(
      [](Vec2 p) { return p.y < 1e-6 ? Metric2::isotropic(5e-5) : Metric2::isotropic(0.05); });
  AdaptOptions small;
  small.max_vertices = 5000;
  auto b = adapt({Domain::unit_square(), band}, small);
  ASSERT_FALSE(b.has_value());
  EXPECT_EQ(b.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(b.status().message().find("the boundary alone asks for about"), std::string::npos)
      << b.status().to_string();
}

TEST(Adapt, InvalidInput) {
  auto f = analytic("uniform", {{"h", 0.05}});
  {
    auto r = adapt({Domain::unit_square(), nullptr});
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  }
  {
    Domain bow;  // self-crossing: (0,0) (1,1) (1,0) (0,1)
    bow.loops.push_back(test::make_loop({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, 1));
    auto r = adapt({bow, f});
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().to_string();
  }
  {
    Domain none;
    auto r = adapt({none, f});
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().to_string();
  }
  for (double g : {0.5, 1.0, -2.0, std::nan("")}) {
    AdaptOptions opt;
    opt.gradation = g;
    auto r = adapt({Domain::unit_square(), f}, opt);
    ASSERT_FALSE(r.has_value()) << "gradation " << g;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().to_string();
  }
  {
    AdaptOptions opt;
    opt.hmin = 0.1;
    opt.hmax = 0.01;
    auto r = adapt({Domain::unit_square(), f}, opt);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().to_string();
  }
}

// A field that gives NaN in a corner, or an indefinite tensor on a half, is a caller's error:
// INVALID_ARGUMENT naming a point where it happened (the NaN corner crashed the front's level
// queue before: an index from NaN), with and without gradation, never a crash or a mesh.
TEST(Adapt, MetricThatIsNotPositiveDefiniteIsAnError) {
  const auto nan_corner = std::make_shared<test::FnField>([](Vec2 p) {
    return p.x > 0.7 && p.y > 0.7 ? Metric2::from_sym(Sym2{std::nan(""), 0, std::nan("")})
                                  : Metric2::isotropic(0.05);
  });
  const auto indefinite = std::make_shared<test::FnField>([](Vec2 p) {
    return p.x > 0.5 ? Metric2::from_sym(Sym2{100, 0, -100}) : Metric2::isotropic(0.05);
  });
  const auto infinite = std::make_shared<test::FnField>([](Vec2 p) {
    return p.y < 0.3 ? Metric2::from_sym(Sym2{INFINITY, 0, 400}) : Metric2::isotropic(0.05);
  });
  for (const auto& [name, field] :
       {std::pair<const char*, std::shared_ptr<const MetricField>>{"nan corner", nan_corner},
        {"indefinite half", indefinite},
        {"infinite band", infinite}}) {
    for (const double g : {0.0, 1.5}) {
      SCOPED_TRACE(std::string(name) + " gradation " + std::to_string(g));
      AdaptOptions opt;
      opt.gradation = g;
      auto r = adapt({Domain::unit_square(), field}, opt);
      ASSERT_FALSE(r.has_value());
      EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().to_string();
      EXPECT_NE(r.status().to_string().find("positive definite at ("), std::string::npos)
          << r.status().to_string();
    }
  }
}

TEST(Adapt, ProgressReportsIncreasingVertexCounts) {
  struct Call {
    std::string stage;
    std::int64_t vertices;
  };
  std::vector<Call> calls;
  AdaptOptions opt;
  auto r = adapt({Domain::unit_square(), analytic("uniform", {{"h", 0.02}})}, opt,
                 [&](const Progress& p) {
                   calls.push_back({std::string(p.stage), p.vertices});
                 });
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  ASSERT_GE(calls.size(), 4u);
  EXPECT_EQ(calls.front().stage, "boundary");
  int inserts = 0;
  for (std::size_t i = 1; i < calls.size(); ++i) {
    EXPECT_GE(calls[i].vertices, calls[i - 1].vertices)
        << calls[i - 1].stage << " -> " << calls[i].stage << " at call " << i;
    if (calls[i].stage == "insert") {
      ++inserts;
      if (calls[i - 1].stage == "insert") {
        EXPECT_GT(calls[i].vertices, calls[i - 1].vertices);
      }
    }
  }
  EXPECT_GE(inserts, 3);  // one per front generation
  EXPECT_EQ(calls.back().vertices, r->mesh.num_vertices());
  EXPECT_EQ(calls[1].stage, "triangulate");
  EXPECT_EQ(calls[1].vertices, 200);  // the boundary points: 4 sides of 50
}

TEST(Adapt, QuadDominantCross) {
  const Domain d = Domain::unit_square();
  auto f = analytic("cross", {{"scale", 0.25}});
  AdaptOptions opt;
  opt.quad_dominant = true;
  AdaptResult q;
  // Observed: 242 quads and 152 triangles (76% of the triangles paired), median 0.97, 89.8%.
  check_adapt("square_cross_quads", d, f, 85, opt, &q);
  const Mesh& m = q.mesh;
  ASSERT_GT(m.num_quads(), 0);
  for (Index i = 0; i < m.num_quads(); ++i) {
    const auto& v = m.quad[i];
    for (int k = 0; k < 4; ++k) {
      EXPECT_GT(geometry::orient2d(m.xy[v[(k + 3) % 4]], m.xy[v[k]], m.xy[v[(k + 1) % 4]]), 0)
          << "quad " << i << " not strictly convex at corner " << k;
    }
  }
  // Merging only pairs triangles: same vertices as the triangle run with right triangles
  // everywhere (quad_dominant turns equilateral_below off), 2 quads + tris = its tris.
  AdaptOptions right;
  right.equilateral_below = 0.0;
  auto t = adapt({d, f}, right);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->mesh.xy, m.xy);
  EXPECT_EQ(t->mesh.num_triangles(), m.num_triangles() + 2 * m.num_quads());
  const double frac = 2.0 * m.num_quads() / t->mesh.num_triangles();
  ::testing::Test::RecordProperty("quad_triangle_fraction", std::to_string(frac));
  EXPECT_GT(frac, 0.3);
}

// Issue 3: quad-dominant chi with >= 70% of the area in quads, every quad convex. Observed:
// 78.5% with metric corners within 45 degrees of right (67.3% within 35; 61.0% when only pairs
// across the longest edge of both triangles were merged).
TEST(Adapt, QuadDominantChiCoversMostOfTheArea) {
  AdaptOptions opt;
  opt.quad_dominant = true;
  opt.compute_report = false;
  auto r = adapt({Domain::unit_square(), analytic("chi")}, opt);
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  const Mesh& m = r->mesh;
  EXPECT_TRUE(check_valid(m).ok());
  const auto area = [&](const Index* v, int n) {
    double a = 0;
    for (int k = 0; k < n; ++k) {
      const Vec2 p = m.xy[v[k]], q = m.xy[v[(k + 1) % n]];
      a += p.x * q.y - p.y * q.x;
    }
    return 0.5 * a;
  };
  double quads = 0, tris = 0;
  for (const auto& q : m.quad) {
    quads += area(q.data(), 4);
    for (int k = 0; k < 4; ++k)
      EXPECT_GT(geometry::orient2d(m.xy[q[(k + 3) % 4]], m.xy[q[k]], m.xy[q[(k + 1) % 4]]), 0);
  }
  for (const auto& t : m.tri) tris += area(t.data(), 3);
  EXPECT_NEAR(quads + tris, 1.0, 1e-10);
  ::testing::Test::RecordProperty("chi_quad_area_pct", std::to_string(100 * quads));
  EXPECT_GE(quads / (quads + tris), 0.70);
}

}  // namespace
}  // namespace amesh
