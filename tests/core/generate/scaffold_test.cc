// The scaffold that keeps the front's insertions local (gen::insert_scaffold / remove_scaffold,
// and adapt() from 10k vertices on).
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "amesh/generate/adapt.h"
#include "amesh/generate/boundary.h"
#include "amesh/generate/front.h"
#include "amesh/generate/initial.h"
#include "amesh/generate/reconnect.h"
#include "amesh/generate/scaffold.h"
#include "amesh/generate/triangulation.h"
#include "amesh/mesh/mesh.h"
#include "amesh/metric/analytic_field.h"
#include "gen_test_util.h"

namespace amesh {
namespace {

using gen::Tri;

bool referenced(const Tri& t, Index x) {
  for (Index i = 0; i < t.num_tri_slots(); ++i)
    if (t.alive[i] && t.vertex_index(i, x) >= 0) return true;
  return false;
}

// The front on a fine uniform metric, from the boundary alone and with a scaffold (the interior
// vertices of a mesh 6 times coarser): the same number of points within a few percent, far
// fewer flips per point (without, each new point of a row takes over its neighbour's fan of
// edges to the far side: 11 flips per point here, 3-4 with the scaffold), and no scaffold
// vertex left in the triangulation. On the square and on a square with two holes, where each
// point must be found around the holes: every interior point of the coarse mesh is inserted.
TEST(Scaffold, KeepsTheFrontsInsertionsLocalAndLeavesNothingBehind) {
  const double h = 0.005;
  auto field = test::constant_field(Metric2::isotropic(h));
  Domain holes = Domain::unit_square();
  for (const Vec2 c : {Vec2{0.3, 0.5}, Vec2{0.7, 0.5}}) {
    BoundaryLoop l = test::make_loop(test::circle(c, 0.12, 48, /*cw=*/true), 5);
    l.corner.assign(48, true);
    holes.loops.push_back(l);
  }
  for (const Domain& d : {Domain::unit_square(), holes}) {
    SCOPED_TRACE(d.loops.size() == 1 ? "square" : "square with two holes");
    const auto front = [&](const Mesh* scaffold, gen::AdvanceStats& stats) {
      test::Ctx c(field);
      auto bp = gen::discretize_boundary(d, c.ctx);
      EXPECT_TRUE(bp.has_value());
      auto tri = gen::initial_triangulation(*bp, c.ctx);
      EXPECT_TRUE(tri.has_value());
      if (scaffold) {
        EXPECT_TRUE(gen::insert_scaffold(*tri, c.ctx, stats, *scaffold).ok());
        EXPECT_GT(tri->scaffold_alive, 0);
      }
      const std::int64_t flips_before = stats.flips;
      EXPECT_TRUE(gen::advance_front(*tri, c.ctx, stats).ok());
      stats.flips -= flips_before;  // the front's own (and the removals' it triggered)
      EXPECT_EQ(gen::remove_scaffold(*tri, c.ctx, stats), 0);
      EXPECT_EQ(tri->scaffold_alive, 0);
      EXPECT_EQ(gen::check_tri(*tri), "");
      Index isolated = 0;
      for (Index x = 0; x < tri->num_vertices(); ++x) {
        EXPECT_FALSE(tri->vflag[x] & gen::kVScaffold);
        if (tri->vt[x] == kNone) {
          ++isolated;
          EXPECT_TRUE(tri->vflag[x] & gen::kVBox);
          EXPECT_FALSE(referenced(*tri, x));
        }
      }
      EXPECT_EQ(isolated, stats.scaffold_removed);
      return tri->num_vertices() - isolated;
    };
    gen::AdvanceStats plain;
    const Index n_plain = front(nullptr, plain);

    auto coarse = adapt({d, test::constant_field(Metric2::isotropic(6 * h))});
    ASSERT_TRUE(coarse.has_value());
    ASSERT_TRUE(build_adjacency(coarse->mesh).ok());
    std::vector<char> on_boundary(coarse->mesh.xy.size(), 0);
    for (const auto& e : coarse->mesh.edge) on_boundary[e[0]] = on_boundary[e[1]] = 1;
    const auto interior =
        static_cast<std::int64_t>(std::count(on_boundary.begin(), on_boundary.end(), 0));
    gen::AdvanceStats with;
    const Index n_with = front(&coarse->mesh, with);

    // Interior coarse points are at least 6 fine lengths from the boundary: none is refused.
    EXPECT_EQ(with.scaffold_inserted, interior);
    EXPECT_EQ(with.scaffold_removed, with.scaffold_inserted);
    EXPECT_NEAR(static_cast<double>(n_with), static_cast<double>(n_plain), 0.03 * n_plain);
    const double fpv_plain = static_cast<double>(plain.flips) / static_cast<double>(n_plain);
    const double fpv_with = static_cast<double>(with.flips) / static_cast<double>(n_with);
    RecordProperty("flips_per_vertex_plain", std::to_string(fpv_plain));
    RecordProperty("flips_per_vertex_scaffold", std::to_string(fpv_with));
    EXPECT_LT(fpv_with, 0.6 * fpv_plain) << fpv_plain << " -> " << fpv_with;
  }
}

// adapt() builds the scaffold from 10k vertices on (this mesh has over 20k): on a square with a
// hole and a boundary layer around it, every scaffold vertex is gone from the mesh, which is
// valid, keeps its boundary and has every vertex in a triangle.
TEST(Scaffold, LargeMeshesThroughAdaptKeepNoScaffoldVertex) {
  Domain d = Domain::unit_square();
  BoundaryLoop hole = test::make_loop(test::circle({0.5, 0.5}, 0.2, 64, /*cw=*/true), 5);
  hole.corner.assign(64, true);  // the 64-gon itself (not resampled as a curve)
  d.loops.push_back(hole);
  auto field = std::make_shared<test::FnField>([](Vec2 p) {
    const double r = std::hypot(p.x - 0.5, p.y - 0.5);
    const double hn = std::min(0.02, 0.0005 + 0.1 * std::abs(r - 0.2));
    const double th = std::atan2(p.y - 0.5, p.x - 0.5);
    return Metric2::from_sizes(hn, 0.003, th);  // fine across the radius near the hole
  });
  auto r = adapt({d, field});
  ASSERT_TRUE(r.has_value()) << r.status().to_string();
  double inserted = 0, removed = 0;
  for (const auto& [k, v] : r->counters) {
    if (k == "scaffold_inserted") inserted = v;
    if (k == "scaffold_removed") removed = v;
  }
  EXPECT_GT(inserted, 100);
  EXPECT_EQ(removed, inserted);
  const Mesh& m = r->mesh;
  EXPECT_GT(m.num_vertices(), 20000);
  EXPECT_TRUE(r->report.validity.ok) << r->report.validity.first_problem;
  EXPECT_LE(r->report.edge_length.max, 2.0);
  std::vector<char> used(m.xy.size(), 0);
  for (const auto& t : m.tri)
    for (Index x : t) used[static_cast<std::size_t>(x)] = 1;
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
  const double area = test::domain_area(d);
  double a = 0;
  for (const auto& t : m.tri) a += 0.5 * cross(m.xy[t[1]] - m.xy[t[0]], m.xy[t[2]] - m.xy[t[0]]);
  EXPECT_NEAR(a, area, 1e-10 * area);
}

}  // namespace
}  // namespace amesh
