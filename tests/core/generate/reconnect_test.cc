// Local reconnection in the metric (gen::should_flip, reconnect_all, max_metric_angle;
// DESIGN.md §2 step 7).
#include "amesh/generate/reconnect.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "amesh/geometry/predicates.h"
#include "fixtures/fixtures.h"
#include "gen_test_util.h"

namespace amesh {
namespace {

using gen::Tri;
constexpr double kPi = std::numbers::pi;

// Two triangles t0 = (q1, q2, q0) and t1 = (q3, q0, q2) sharing the diagonal (q0, q2) of the
// counter-clockwise quad q0 q1 q2 q3; the diagonal is local edge 0 of both.
Tri quad_tri(const std::array<Vec2, 4>& q, const std::array<Metric2, 4>& m) {
  Tri t;
  for (int i = 0; i < 4; ++i) t.add_vertex(q[i], m[i], {}, 0);
  const Index t0 = t.add_triangle(1, 2, 0);
  const Index t1 = t.add_triangle(3, 0, 2);
  t.nbr[t0][0] = t1;
  t.nbr[t1][0] = t0;
  return t;
}

Metric2 random_metric(std::mt19937& rng) {
  std::uniform_real_distribution<double> lh(std::log(0.2), std::log(2.0)), th(0, kPi);
  return Metric2::from_sizes(std::exp(lh(rng)), std::exp(lh(rng)), th(rng));
}

bool strictly_convex(const std::array<Vec2, 4>& q) {
  for (int i = 0; i < 4; ++i)
    if (geometry::orient2d(q[(i + 3) % 4], q[i], q[(i + 1) % 4]) <= 0) return false;
  return true;
}

// A random quad around the origin, counter-clockwise by construction of its angles, whose two
// triangles (q0, q1, q2) and (q0, q2, q3) are positive; convex or not as it falls.
std::array<Vec2, 4> random_quad(std::mt19937& rng) {
  std::uniform_real_distribution<double> ang(0, 2 * kPi), rad(0.2, 1.5);
  for (;;) {
    std::array<double, 4> a{ang(rng), ang(rng), ang(rng), ang(rng)};
    std::sort(a.begin(), a.end());
    std::array<Vec2, 4> q;
    for (int i = 0; i < 4; ++i) {
      const double r = rad(rng);
      q[i] = {r * std::cos(a[i]), r * std::sin(a[i])};
    }
    if (geometry::orient2d(q[0], q[1], q[2]) > 0 && geometry::orient2d(q[0], q[2], q[3]) > 0)
      return q;
  }
}

TEST(Reconnect, MaxMetricAngleHandComputed) {
  const Metric2 id;
  EXPECT_NEAR(gen::max_metric_angle(id, {0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2}), kPi / 3, 1e-12);
  EXPECT_NEAR(gen::max_metric_angle(id, {0, 0}, {1, 0}, {0, 1}), kPi / 2, 1e-12);
  // diag(1, 1/4) halves y: (0,0), (1,0), (0.5, sqrt 3) becomes equilateral; (0,0), (1,0), (0,2)
  // a right isosceles triangle.
  const Metric2 m(1, 0, 0.25);
  EXPECT_NEAR(gen::max_metric_angle(m, {0, 0}, {1, 0}, {0.5, std::sqrt(3.0)}), kPi / 3, 1e-12);
  EXPECT_NEAR(gen::max_metric_angle(m, {0, 0}, {1, 0}, {0, 2}), kPi / 2, 1e-12);
  // Obtuse: (0,0), (2,0), (1, 0.2): the angle at (1, 0.2) is 2 atan(1 / 0.2).
  EXPECT_NEAR(gen::max_metric_angle(id, {0, 0}, {2, 0}, {1, 0.2}), 2 * std::atan(5.0), 1e-12);
}

TEST(Reconnect, DelaunayInTheMetricHandComputed) {
  // Diamond (-1,0), (0,-0.3), (1,0), (0,0.3) split along the short vertical diagonal: Delaunay in
  // the Euclidean metric (the circle through (0,+-0.3), (-1,0) has centre (-0.455, 0), radius
  // 0.545 and leaves (1,0) outside). Under M = diag(1, 100) (y scaled by 10) the points become
  // (+-1, 0), (0, +-3): the horizontal diagonal is Delaunay.
  const std::array<Vec2, 4> q{Vec2{0, -0.3}, Vec2{1, 0}, Vec2{0, 0.3}, Vec2{-1, 0}};
  {
    const Metric2 id;
    Tri t = quad_tri(q, {id, id, id, id});
    EXPECT_FALSE(gen::should_flip(t, 0, 0));
    EXPECT_FALSE(gen::should_flip(t, 1, 0));
  }
  {
    const Metric2 m(1, 0, 100);
    Tri t = quad_tri(q, {m, m, m, m});
    EXPECT_TRUE(gen::should_flip(t, 0, 0));
    EXPECT_TRUE(gen::should_flip(t, 1, 0));
    t.flip(0, 0);
    EXPECT_EQ(gen::check_tri(t), "");
    // t0 = (a, b, d) = (q1, q2, q3), the new diagonal (q3, q1) is its edge 1.
    EXPECT_EQ(t.v[0], (std::array<Index, 3>{1, 2, 3}));
    EXPECT_FALSE(gen::should_flip(t, 0, 1));
    EXPECT_FALSE(gen::should_flip(t, 1, 1));
    // Constrained: never flipped.
    Tri c = quad_tri(q, {m, m, m, m});
    c.ref[0][0] = c.ref[1][0] = 7;
    EXPECT_FALSE(gen::should_flip(c, 0, 0));
    EXPECT_FALSE(gen::should_flip(c, 1, 0));
  }
  // An edge on the hull (no neighbour) is never flipped.
  {
    const Metric2 id;
    Tri t = quad_tri(q, {id, id, id, id});
    for (int j = 1; j < 3; ++j) EXPECT_FALSE(gen::should_flip(t, 0, j));
  }
}

TEST(Reconnect, NeverFlipsBackOnRandomQuads) {
  std::mt19937 rng(12345);
  int convex = 0, flipped = 0, flip_back = 0, nonconvex = 0;
  std::string first_back;
  while (convex < 1000 || nonconvex < 300) {
    const auto q = random_quad(rng);
    const std::array<Metric2, 4> m{random_metric(rng), random_metric(rng), random_metric(rng),
                                   random_metric(rng)};
    Tri t = quad_tri(q, m);
    if (!strictly_convex(q)) {
      ++nonconvex;
      EXPECT_FALSE(gen::should_flip(t, 0, 0)) << "flip asked on a non-convex quad";
      EXPECT_FALSE(gen::should_flip(t, 1, 0)) << "flip asked on a non-convex quad";
      continue;
    }
    if (convex >= 1000) continue;
    ++convex;
    // Both sides of the edge agree.
    const bool f0 = gen::should_flip(t, 0, 0), f1 = gen::should_flip(t, 1, 0);
    EXPECT_EQ(f0, f1) << "quad " << convex;
    {
      Tri c = t;
      c.ref[0][0] = c.ref[1][0] = 1;
      EXPECT_FALSE(gen::should_flip(c, 0, 0));
    }
    if (!f0) continue;
    ++flipped;
    t.flip(0, 0);
    ASSERT_EQ(gen::check_tri(t), "");
    if (gen::should_flip(t, 0, 1) || gen::should_flip(t, 1, 1)) {
      if (flip_back++ == 0) {
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      "q = (%.17g,%.17g) (%.17g,%.17g) (%.17g,%.17g) (%.17g,%.17g), m0 = (%.17g, "
                      "%.17g, %.17g)",
                      q[0].x, q[0].y, q[1].x, q[1].y, q[2].x, q[2].y, q[3].x, q[3].y, m[0].m11(),
                      m[0].m12(), m[0].m22());
        first_back = buf;
      }
    }
  }
  RecordProperty("flipped_of_1000", flipped);
  EXPECT_GT(flipped, 100);  // the test means something: many quads were flipped
  EXPECT_EQ(flip_back, 0) << "flip-back after a flip in " << flip_back << " of " << flipped
                          << " flipped quads; first: " << first_back;
}

// Quads nearly co-circular in their metric: 4 points on the metric unit circle (the image of
// the unit circle under M^-1/2), radii perturbed by up to 1e-6 — the band where the Delaunay
// test is close to a tie and the min-max angle rule takes over.
//
// Once a bug (core/amesh/generate/reconnect.cc, should_flip / incircle_metric): the in-circle
// value was normalised by the largest squared metric distance from the quad's vertex `a`, and
// `a` is a different vertex for each side of the edge and after the flip. So near a tie (|ic| ~
// kTie = 1e-6) the two triangles of one edge disagreed (should_flip(t, j) != should_flip(u, k))
// and an edge just flipped was flipped back by the min-max rule: 46 of 2000 quads disagreed, 59
// of 1016 flipped quads flipped back. Example (one metric at all 4 vertices):
// q = (-1.869989429151957, -0.95870865136354666) (-0.4407579705203758, -1.0775527289658129)
// (-0.3130514638036398, -1.0309615399227863) (1.1848825667570693, -0.14951137670862419),
// M = (0.54796807277012582, -0.572996127526754, 1.2383027213338473): ic = 4.9e-6 from t0 but
// 9.0e-7 (a tie) from t1; after the flip -4.0e-6 and -9.0e-7 (a tie: min-max flipped back).
// Fixed: the scale is the product of the two squared diagonals, |c - b|^2 |d - a|^2 in the
// metric, which does not depend on the labelling, so the value is exactly antisymmetric under
// the flip (incircle_metric() now compares its square with the tie's, the same decision).
TEST(Reconnect, NeverFlipsBackOnNearlyCocircularQuads) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u01(0, 1);
  int quads = 0, flipped = 0, flip_back = 0, disagree = 0;
  while (quads < 2000) {
    std::array<double, 4> a{};
    for (double& x : a) x = 2 * kPi * u01(rng);
    std::sort(a.begin(), a.end());
    const Metric2 m = random_metric(rng);
    const SymEigen e = m.eigen();
    std::array<Vec2, 4> q;
    for (int i = 0; i < 4; ++i) {
      const double r = 1 + 1e-6 * (2 * u01(rng) - 1);
      const Vec2 c{r * std::cos(a[i]), r * std::sin(a[i])};
      q[i] = e.v1 * (dot(e.v1, c) / std::sqrt(e.lambda1)) +
             e.v2 * (dot(e.v2, c) / std::sqrt(e.lambda2));
    }
    if (!strictly_convex(q)) continue;
    ++quads;
    Tri t = quad_tri(q, {m, m, m, m});
    const bool f0 = gen::should_flip(t, 0, 0), f1 = gen::should_flip(t, 1, 0);
    if (f0 != f1) ++disagree;
    if (!f0) continue;
    ++flipped;
    t.flip(0, 0);
    if (gen::should_flip(t, 0, 1) || gen::should_flip(t, 1, 1)) ++flip_back;
  }
  EXPECT_GT(flipped, 200);
  EXPECT_EQ(disagree, 0) << "the two sides of an edge disagree in " << disagree << " of " << quads
                         << " quads";
  EXPECT_EQ(flip_back, 0) << "flip-back in " << flip_back << " of " << flipped << " flipped quads";
}

std::set<std::pair<Index, Index>> constrained_edges(const Tri& t) {
  std::set<std::pair<Index, Index>> s;
  for (Index i = 0; i < t.num_tri_slots(); ++i)
    for (int j = 0; j < 3; ++j)
      if (t.constrained(i, j)) s.insert({t.v[i][gen::next3(j)], t.v[i][gen::prev3(j)]});
  return s;
}

int flippable_left(const Tri& t) {
  int n = 0;
  for (Index i = 0; i < t.num_tri_slots(); ++i)
    for (int j = 0; j < 3; ++j)
      if (t.alive[i] && gen::should_flip(t, i, j)) ++n;
  return n;
}

void check_reconnect_all(const std::function<Metric2(Vec2)>& f, const std::string& name,
                         int min_flips) {
  SCOPED_TRACE(name);
  const Mesh mesh = fixtures::jittered_grid(16, 0.2, 7);
  Tri t = test::grid_tri(mesh, f);
  ASSERT_EQ(gen::check_tri(t), "");
  const auto before = constrained_edges(t);
  const double area = test::tri_area(t);
  const int flips = gen::reconnect_all(t, 1000);
  ::testing::Test::RecordProperty(name + "_flips", flips);
  EXPECT_GE(flips, min_flips);
  EXPECT_LT(flips, 20000) << "reconnection cycles";
  EXPECT_EQ(gen::check_tri(t), "");
  EXPECT_EQ(constrained_edges(t), before);
  EXPECT_NEAR(test::tri_area(t), area, 1e-12);
  EXPECT_EQ(flippable_left(t), 0) << "reconnect_all stopped with edges still to flip";
  // A second call has nothing to do.
  EXPECT_EQ(gen::reconnect_all(t, 1000), 0);
}

TEST(Reconnect, ReconnectAllReachesAFixedPoint) {
  // Constant anisotropic metric: the result is the Delaunay triangulation of the points mapped
  // by M^1/2 (unique up to ties), reached by Lawson flips; the grid is far from it.
  const Metric2 aniso = Metric2::from_sizes(1.0, 0.1, kPi / 6);
  check_reconnect_all([&](Vec2) { return aniso; }, "constant_aniso", 50);
  // Identity: the jittered grid gets Delaunay-ised (some flips).
  check_reconnect_all([](Vec2) { return Metric2(); }, "identity", 1);
  // A smoothly rotating, strongly anisotropic metric.
  check_reconnect_all([](Vec2 p) { return Metric2::from_sizes(0.2, 0.01, 2 * kPi * p.x * p.y); },
                      "rotating", 50);
  // Random per-vertex metrics: the quad metric (the log-mean of its 4 vertices) changes with
  // the quad, the hardest case for termination.
  auto rng = std::make_shared<std::mt19937>(99);
  std::map<std::pair<double, double>, Metric2> memo;
  check_reconnect_all(
      [&](Vec2 p) {
        auto it = memo.find({p.x, p.y});
        if (it == memo.end())
          it = memo.emplace(std::make_pair(p.x, p.y), random_metric(*rng)).first;
        return it->second;
      },
      "random", 10);
}

// reconnect_all as it was before it skipped unchanged triangles in later sweeps: every sweep
// tests every interior edge.
int reconnect_all_every_edge(Tri& tri, int max_sweeps) {
  int total = 0;
  std::vector<std::pair<Index, int>> stack;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    int flips = 0;
    for (Index t = 0; t < tri.num_tri_slots(); ++t) {
      if (!tri.alive[t]) continue;
      for (int j = 0; j < 3; ++j) {
        const Index u = tri.nbr[t][j];
        if (u == kNone || u < t) continue;
        if (gen::should_flip(tri, t, j)) {
          stack.push_back({t, j});
          flips += gen::reconnect_from(tri, stack, 64);
          break;
        }
      }
    }
    total += flips;
    if (flips == 0) break;
  }
  return total;
}

TEST(Reconnect, ReconnectAllSkipsOnlyWhatCannotFlip) {
  // The same flips in the same order as testing every edge in every sweep: the same
  // triangulation, slot for slot, for any sweep limit.
  auto rng = std::make_shared<std::mt19937>(17);
  std::map<std::pair<double, double>, Metric2> memo;
  const auto random_field = [&](Vec2 p) {
    auto it = memo.find({p.x, p.y});
    if (it == memo.end()) it = memo.emplace(std::make_pair(p.x, p.y), random_metric(*rng)).first;
    return it->second;
  };
  const auto rotating = [](Vec2 p) { return Metric2::from_sizes(0.2, 0.01, 2 * kPi * p.x * p.y); };
  // Strong constant anisotropy: long flip cascades that exhaust their budget, so later sweeps
  // meet triangles whose neighbours changed after they were tested.
  const Metric2 aniso = Metric2::from_sizes(1.0, 0.004, 0.4);
  const auto constant = [&](Vec2) { return aniso; };
  for (const int sweeps : {1, 2, 3, 1000}) {
    for (int which = 0; which < 3; ++which) {
      SCOPED_TRACE(std::to_string(sweeps) + " field " + std::to_string(which));
      const Mesh mesh = fixtures::jittered_grid(24, 0.25, 5);
      Tri a = which == 0   ? test::grid_tri(mesh, rotating)
              : which == 1 ? test::grid_tri(mesh, random_field)
                           : test::grid_tri(mesh, constant);
      Tri b = a;
      const int fa = gen::reconnect_all(a, sweeps);
      const int fb = reconnect_all_every_edge(b, sweeps);
      EXPECT_EQ(fa, fb);
      EXPECT_GT(fa, 20);
      EXPECT_EQ(a.v, b.v);
      EXPECT_EQ(a.nbr, b.nbr);
      EXPECT_EQ(a.vt, b.vt);
    }
  }
}

TEST(Reconnect, ReconnectFromRespectsItsBudget) {
  const Metric2 aniso = Metric2::from_sizes(1.0, 0.05, 0.3);
  const Mesh mesh = fixtures::jittered_grid(10, 0.2, 3);
  Tri t = test::grid_tri(mesh, [&](Vec2) { return aniso; });
  std::vector<std::pair<Index, int>> stack;
  for (Index i = 0; i < t.num_tri_slots(); ++i)
    for (int j = 0; j < 3; ++j) stack.push_back({i, j});
  const int flips = gen::reconnect_from(t, stack, 5);
  EXPECT_EQ(flips, 5);
  EXPECT_TRUE(stack.empty());
  EXPECT_EQ(gen::check_tri(t), "");
}

}  // namespace
}  // namespace amesh
