// Metric-aware smoothing (gen::smooth; DESIGN.md §2 step 8): valid, boundary fixed, the worst
// triangle never worse, and the same result as the plain algorithm without smooth()'s cache of
// triangle qualities.
#include "amesh/generate/smooth.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "amesh/geometry/predicates.h"
#include "fixtures/fixtures.h"
#include "gen_test_util.h"

namespace amesh {
namespace {

using gen::Tri;

// Quality with the log-mean metric of the vertices, in the triangle's vertex order (as smooth()).
double quality(const Tri& tri, Index t) {
  const auto& v = tri.v[t];
  const Vec2 pa = tri.xy[v[0]], pb = tri.xy[v[1]], pc = tri.xy[v[2]];
  const Metric2 m = Metric2::exp((tri.lm[v[0]] + tri.lm[v[1]] + tri.lm[v[2]]) * (1.0 / 3.0));
  const double area = 0.5 * cross(pb - pa, pc - pa) * m.sqrt_det();
  const double s = m.length2(pb - pa) + m.length2(pc - pb) + m.length2(pa - pc);
  return s > 0 ? 4.0 * std::sqrt(3.0) * area / s : 0.0;
}

// The algorithm of smooth() written plainly: every quality recomputed when needed.
void reference_smooth(Tri& tri, gen::Context& ctx, int passes) {
  std::vector<Index> ring;
  for (int pass = 0; pass < passes; ++pass) {
    for (Index x = 0; x < tri.num_vertices(); ++x) {
      if (tri.vflag[x] & (gen::kVBoundary | gen::kVCorner | gen::kVBox)) continue;
      ring.clear();
      tri.ring(x, ring);
      if (ring.size() < 3) continue;
      Vec2 target{0, 0};
      double wsum = 0, qmin_old = 1e300;
      for (Index t : ring) {
        const Index y = tri.v[t][gen::next3(tri.vertex_index(t, x))];
        const Vec2 e = tri.xy[x] - tri.xy[y];
        const double l = edge_length_geometric(e, tri.met[x], tri.met[y]);
        if (l > 0) {
          target += tri.xy[y] + e * (1.0 / l);
          wsum += 1.0;
        }
        qmin_old = std::min(qmin_old, quality(tri, t));
      }
      if (wsum == 0) continue;
      const Vec2 old = tri.xy[x];
      const Vec2 p = old + (target * (1.0 / wsum) - old) * 0.5;
      bool ok = true;
      for (Index t : ring) {
        const int i = tri.vertex_index(t, x);
        ok = ok && geometry::orient2d(p, tri.xy[tri.v[t][gen::next3(i)]],
                                      tri.xy[tri.v[t][gen::prev3(i)]]) > 0;
      }
      if (!ok) continue;
      LocateHint h = tri.hint[x];
      const Metric2 mp = ctx.metric(p, h);
      const Metric2 mold = tri.met[x];
      const Sym2 lold = tri.lm[x];
      tri.xy[x] = p;
      tri.met[x] = mp;
      tri.lm[x] = mp.log();
      double qmin_new = 1e300;
      for (Index t : ring) qmin_new = std::min(qmin_new, quality(tri, t));
      if (qmin_new < qmin_old) {
        tri.xy[x] = old;
        tri.met[x] = mold;
        tri.lm[x] = lold;
      } else {
        tri.hint[x] = h;
      }
    }
  }
}

double min_quality(const Tri& t) {
  double q = 1e300;
  for (Index i = 0; i < t.num_tri_slots(); ++i)
    if (t.alive[i]) q = std::min(q, quality(t, i));
  return q;
}

double mean_quality(const Tri& t) {
  double s = 0;
  int n = 0;
  for (Index i = 0; i < t.num_tri_slots(); ++i)
    if (t.alive[i]) s += quality(t, i), ++n;
  return s / n;
}

TEST(Smooth, ValidBoundaryFixedWorstNeverWorseSameAsPlainAlgorithm) {
  // A rotating anisotropic metric (sizes 0.08 x 0.02) on a strongly jittered 20 x 20 grid.
  const auto f = [](Vec2 p) { return Metric2::from_sizes(0.08, 0.02, 2.0 * p.x + p.y); };
  auto field = std::make_shared<test::FnField>(f);
  const Mesh mesh = fixtures::jittered_grid(20, 0.25, 5);
  Tri a = test::grid_tri(mesh, f);
  Tri b = a;
  ASSERT_EQ(gen::check_tri(a), "");
  const double area = test::tri_area(a);
  const double qmin0 = min_quality(a), qmean0 = mean_quality(a);
  test::Ctx ca(field), cb(field);
  ASSERT_TRUE(gen::smooth(a, ca.ctx, 3).ok());
  reference_smooth(b, cb.ctx, 3);

  EXPECT_EQ(gen::check_tri(a), "");
  EXPECT_NEAR(test::tri_area(a), area, 1e-12);
  for (Index t = 0; t < a.num_tri_slots(); ++t) {
    const auto& v = a.v[t];
    EXPECT_GT(geometry::orient2d(a.xy[v[0]], a.xy[v[1]], a.xy[v[2]]), 0) << "triangle " << t;
  }
  int moved = 0;
  for (Index x = 0; x < a.num_vertices(); ++x) {
    if (a.vflag[x] & gen::kVBoundary) {
      EXPECT_EQ(a.xy[x].x, mesh.xy[x].x);
      EXPECT_EQ(a.xy[x].y, mesh.xy[x].y);
    }
    if (a.xy[x].x != mesh.xy[x].x || a.xy[x].y != mesh.xy[x].y) ++moved;
    // Bit for bit the plain algorithm's positions: a stale cached quality would accept or refuse
    // another move somewhere.
    EXPECT_EQ(a.xy[x].x, b.xy[x].x) << "vertex " << x;
    EXPECT_EQ(a.xy[x].y, b.xy[x].y) << "vertex " << x;
  }
  EXPECT_GT(moved, 100);
  EXPECT_GE(min_quality(a), qmin0);
  // (The mean may drop here: without reconnection this grid's edges cannot follow the rotation.)
  RecordProperty("mean_quality_before_after",
                 std::to_string(qmean0) + " " + std::to_string(mean_quality(a)));
}

TEST(Smooth, ImprovesAJitteredGridInAnIsotropicMetric) {
  // Unit size 1/20 on the 20 x 20 grid: smoothing undoes the jitter.
  const auto f = [](Vec2) { return Metric2::isotropic(0.05); };
  auto field = std::make_shared<test::FnField>(f);
  Tri t = test::grid_tri(fixtures::jittered_grid(20, 0.25, 5), f);
  const double qmin0 = min_quality(t), qmean0 = mean_quality(t);
  test::Ctx c(field);
  ASSERT_TRUE(gen::smooth(t, c.ctx, 2).ok());
  EXPECT_EQ(gen::check_tri(t), "");
  EXPECT_GE(min_quality(t), qmin0);
  EXPECT_GT(mean_quality(t), qmean0 + 0.01);
}

}  // namespace
}  // namespace amesh
