// Vertex removal (gen::Tri::remove_vertex) and the scaffold that keeps the front's insertions
// local (gen::insert_scaffold / remove_scaffold, and adapt() from 10k vertices on).
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "amesh/generate/adapt.h"
#include "amesh/generate/advance.h"
#include "amesh/generate/boundary.h"
#include "amesh/generate/initial.h"
#include "amesh/generate/reconnect.h"
#include "amesh/generate/triangulation.h"
#include "amesh/mesh/mesh.h"
#include "amesh/metric/analytic_field.h"
#include "gen_test_util.h"

namespace amesh {
namespace {

using gen::Tri;

Index live_triangles(const Tri& t) {
  Index n = 0;
  for (Index i = 0; i < t.num_tri_slots(); ++i) n += t.alive[i] ? 1 : 0;
  return n;
}

bool referenced(const Tri& t, Index x) {
  for (Index i = 0; i < t.num_tri_slots(); ++i)
    if (t.alive[i] && t.vertex_index(i, x) >= 0) return true;
  return false;
}

// Inserts p (strictly inside some triangle or on an interior edge) by a walk from triangle 0's
// first live successor, then restores the local Delaunay property. Returns the vertex.
Index insert(Tri& t, Vec2 p) {
  Index start = 0;
  while (!t.alive[start]) ++start;
  const gen::WalkResult w = t.walk(start, p);
  if (w.kind != gen::WalkResult::kInside && w.kind != gen::WalkResult::kOnEdge) return kNone;
  if (w.kind == gen::WalkResult::kOnEdge && t.constrained(w.tri, w.local)) return kNone;
  const Index x = t.add_vertex(p, Metric2(), {}, 0);
  std::vector<std::pair<Index, int>> stack;
  t.split_at(w, x, stack);
  gen::reconnect_from(t, stack, 1 << 20);
  return x;
}

// The unit square as two triangles with constrained sides (refs 1..4).
Tri unit_square_tri() {
  Tri t;
  t.add_vertex({0, 0}, Metric2(), {}, gen::kVBoundary | gen::kVCorner);
  t.add_vertex({1, 0}, Metric2(), {}, gen::kVBoundary | gen::kVCorner);
  t.add_vertex({1, 1}, Metric2(), {}, gen::kVBoundary | gen::kVCorner);
  t.add_vertex({0, 1}, Metric2(), {}, gen::kVBoundary | gen::kVCorner);
  const Index a = t.add_triangle(0, 1, 2), b = t.add_triangle(0, 2, 3);
  // a = (0, 1, 2): edge 0 (1, 2) side 2, edge 1 (2, 0) diagonal, edge 2 (0, 1) side 1.
  t.nbr[a][1] = b;
  t.ref[a][0] = 2;
  t.ref[a][2] = 1;
  // b = (0, 2, 3): edge 0 (2, 3) side 3, edge 1 (3, 0) side 4, edge 2 (0, 2) diagonal.
  t.nbr[b][2] = a;
  t.ref[b][0] = 3;
  t.ref[b][1] = 4;
  return t;
}

TEST(RemoveVertex, OnBothDiagonalsOfItsLinkTheFourTrianglesBecomeTwo) {
  // The centre of the square: every edge at it has the centre on the quad's other diagonal, so
  // no flip is possible; the four triangles become two on a diagonal.
  Tri t = unit_square_tri();
  const Index x = insert(t, {0.5, 0.5});
  ASSERT_NE(x, kNone);
  ASSERT_EQ(live_triangles(t), 4);
  std::vector<Index> changed;
  ASSERT_TRUE(t.remove_vertex(x, changed));
  EXPECT_EQ(gen::check_tri(t), "");
  EXPECT_EQ(live_triangles(t), 2);
  EXPECT_FALSE(referenced(t, x));
  EXPECT_EQ(t.vt[x], kNone);
  EXPECT_TRUE(t.vflag[x] & gen::kVBox);
  // The sides keep their refs.
  int sides = 0;
  for (Index i = 0; i < t.num_tri_slots(); ++i)
    for (int j = 0; j < 3; ++j)
      if (t.alive[i] && t.constrained(i, j)) ++sides;
  EXPECT_EQ(sides, 4);
  t.compact();
  EXPECT_EQ(t.num_vertices(), 4);
  EXPECT_EQ(gen::check_tri(t), "");
}

TEST(RemoveVertex, BoundaryVerticesAreRefused) {
  Tri t = unit_square_tri();
  std::vector<Index> changed;
  EXPECT_FALSE(t.remove_vertex(0, changed));
  EXPECT_EQ(gen::check_tri(t), "");
  EXPECT_EQ(live_triangles(t), 2);
}

// Random points and points of a grid (collinear rows and columns, points on the diagonals of
// their links), removed in random order down to the square's two triangles: the triangulation
// stays valid after every removal, each removal takes two triangles away, and no live triangle
// keeps the removed vertex.
TEST(RemoveVertex, EveryInteriorVertexCanBeRemovedInAnyOrder) {
  for (int seed = 0; seed < 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> u(0.01, 0.99);
    Tri t = unit_square_tri();
    std::vector<Index> inner;
    if (seed % 2 == 0) {
      for (int i = 1; i < 10; ++i)
        for (int j = 1; j < 10; ++j) {
          const Index x = insert(t, {i / 10.0, j / 10.0});
          if (x != kNone) inner.push_back(x);
        }
    }
    for (int k = 0; k < 150; ++k) {
      const Index x = insert(t, {u(rng), u(rng)});
      if (x != kNone) inner.push_back(x);
    }
    ASSERT_EQ(gen::check_tri(t), "");
    ASSERT_EQ(live_triangles(t), 2 + 2 * static_cast<Index>(inner.size()));
    std::shuffle(inner.begin(), inner.end(), rng);
    Index left = static_cast<Index>(inner.size());
    for (Index x : inner) {
      std::vector<Index> changed;
      ASSERT_TRUE(t.remove_vertex(x, changed)) << "vertex " << x;
      --left;
      ASSERT_EQ(gen::check_tri(t), "") << "after removing " << x;
      ASSERT_EQ(live_triangles(t), 2 + 2 * left);
      ASSERT_FALSE(referenced(t, x));
      ASSERT_FALSE(changed.empty());
      for (Index c : changed) ASSERT_LT(c, t.num_tri_slots());
      // Delaunay again around the hole (what the scaffold's removal does).
      std::vector<std::pair<Index, int>> stack;
      for (Index c : changed)
        if (t.alive[c])
          for (int j = 0; j < 3; ++j) stack.push_back({c, j});
      gen::reconnect_from(t, stack, 1 << 20);
      ASSERT_EQ(gen::check_tri(t), "");
    }
    t.compact();
    EXPECT_EQ(t.num_vertices(), 4);
    EXPECT_EQ(live_triangles(t), 2);
  }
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
