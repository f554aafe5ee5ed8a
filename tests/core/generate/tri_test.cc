// Tri (triangulation.h), the generator's triangulation: its vertex and triangle arrays, the
// local numbering, the adjacency invariants every operation keeps, and the operations.
#include "amesh/generate/triangulation.h"

#include <algorithm>
#include <array>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "amesh/generate/reconnect.h"
#include "amesh/geometry/predicates.h"
#include "fixtures/fixtures.h"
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

// Every invariant the header states, checked without check_tri(): positive triangles; across
// edge j the neighbour has the same two vertices, links back and carries the same ref; a
// neighbour of none only on a constrained edge (the test meshes have no unconstrained hull);
// vt[x] a live triangle of x; ring(x) exactly the live triangles of x.
std::string invariants(const Tri& t) {
  std::vector<std::set<Index>> around(static_cast<std::size_t>(t.num_vertices()));
  for (Index i = 0; i < t.num_tri_slots(); ++i) {
    if (!t.alive[i]) continue;
    const auto& v = t.v[i];
    if (geometry::orient2d(t.xy[v[0]], t.xy[v[1]], t.xy[v[2]]) <= 0)
      return "not positive " + std::to_string(i);
    for (int j = 0; j < 3; ++j) {
      around[static_cast<std::size_t>(v[j])].insert(i);
      const Index u = t.nbr[i][j];
      if (u == kNone) {
        if (!t.constrained(i, j)) return "open unconstrained edge " + std::to_string(i);
        continue;
      }
      if (!t.alive[u]) return "dead neighbour " + std::to_string(i);
      const int k = t.nbr_index(u, i);
      if (k < 0 || t.nbr[u][k] != i) return "no link back " + std::to_string(i);
      const std::set<Index> e{v[gen::next3(j)], v[gen::prev3(j)]};
      const std::set<Index> f{t.v[u][gen::next3(k)], t.v[u][gen::prev3(k)]};
      if (e != f) return "edges differ " + std::to_string(i);
      if (t.ref[i][j] != t.ref[u][k]) return "refs differ " + std::to_string(i);
    }
  }
  for (Index x = 0; x < t.num_vertices(); ++x) {
    const auto& want = around[static_cast<std::size_t>(x)];
    if (want.empty()) continue;
    const Index vt = t.vt[x];
    if (vt == kNone || !t.alive[vt] || t.vertex_index(vt, x) < 0)
      return "vt wrong " + std::to_string(x);
    std::vector<Index> ring;
    t.ring(x, ring);
    if (std::set<Index>(ring.begin(), ring.end()) != want || ring.size() != want.size())
      return "ring wrong " + std::to_string(x);
  }
  return "";
}

TEST(Tri, AddVertexFillsEveryVertexArray) {
  Tri t;
  const Metric2 m = Metric2::from_sizes(0.1, 0.02, 0.3);
  LocateHint h;
  h.triangle = 7;
  const Index x = t.add_vertex({0.25, 0.5}, m, h, gen::kVBoundary);
  EXPECT_EQ(x, 0);
  EXPECT_EQ(t.num_vertices(), 1);
  EXPECT_EQ(t.xy[x], (Vec2{0.25, 0.5}));
  EXPECT_EQ(t.met[x].sym(), m.sym());
  EXPECT_EQ(t.lm[x], m.log());  // the log-Euclidean averages' input, computed once
  EXPECT_EQ(t.hint[x].triangle, 7);
  EXPECT_EQ(t.vflag[x], gen::kVBoundary);
  EXPECT_EQ(t.vt[x], kNone);  // no triangle yet
  EXPECT_EQ(t.add_vertex({1, 0}, m, {}, 0), 1);
}

TEST(Tri, AddTriangleHasNoNeighboursNorRefsAndBecomesItsVerticesTriangle) {
  Tri t = unit_square_tri();
  const Index n = t.num_tri_slots();
  const Index x = t.add_vertex({2, 0}, Metric2(), {}, 0);
  const Index k = t.add_triangle(1, x, 2);
  EXPECT_EQ(k, n);
  EXPECT_EQ(t.num_tri_slots(), n + 1);
  EXPECT_EQ(t.v[k], (std::array<Index, 3>{1, x, 2}));
  EXPECT_EQ(t.nbr[k], (std::array<Index, 3>{kNone, kNone, kNone}));
  for (int j = 0; j < 3; ++j) EXPECT_FALSE(t.constrained(k, j));
  EXPECT_TRUE(t.alive[k]);
  EXPECT_EQ(t.vt[1], k);
  EXPECT_EQ(t.vt[x], k);
  t.kill_triangle(k);
  EXPECT_FALSE(t.alive[k]);
}

// Edge j of t is (v[j+1], v[j+2]), opposite v[j]; the lookups find it from either end and
// answer -1 for what t does not have.
TEST(Tri, LocalNumberingEdgeJIsOppositeVertexJ) {
  const Tri t = unit_square_tri();
  for (Index i = 0; i < t.num_tri_slots(); ++i) {
    const auto& v = t.v[i];
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(t.vertex_index(i, v[j]), j);
      EXPECT_EQ(t.edge_index(i, v[gen::next3(j)], v[gen::prev3(j)]), j);
      EXPECT_EQ(t.edge_index(i, v[gen::prev3(j)], v[gen::next3(j)]), j);
      EXPECT_EQ(gen::prev3(gen::next3(j)), j);
    }
  }
  EXPECT_EQ(t.vertex_index(0, 3), -1);
  EXPECT_EQ(t.edge_index(0, 1, 3), -1);
  EXPECT_EQ(t.nbr_index(0, 1), 1);  // the diagonal: edge 1 of (0, 1, 2)
  EXPECT_EQ(t.nbr_index(1, 0), 2);  // edge 2 of (0, 2, 3)
  EXPECT_EQ(t.nbr_index(0, 5), -1);
  EXPECT_EQ(invariants(t), "");
}

// The three kinds of point a walk finds, and the boundary it stops at.
TEST(Tri, WalkFindsTheTriangleTheEdgeOrTheVertexOfAPoint) {
  const Tri t = unit_square_tri();
  gen::WalkResult w = t.walk(1, {0.9, 0.1});
  EXPECT_EQ(w.kind, gen::WalkResult::kInside);
  EXPECT_EQ(w.tri, 0);  // (0, 1, 2), below the diagonal
  w = t.walk(0, {0.1, 0.9});
  EXPECT_EQ(w.kind, gen::WalkResult::kInside);
  EXPECT_EQ(w.tri, 1);
  w = t.walk(0, {0.5, 0.5});
  ASSERT_EQ(w.kind, gen::WalkResult::kOnEdge);
  EXPECT_FALSE(t.constrained(w.tri, w.local));  // the diagonal
  EXPECT_EQ(t.edge_index(w.tri, 0, 2), w.local);
  w = t.walk(1, {1, 1});
  ASSERT_EQ(w.kind, gen::WalkResult::kOnVertex);
  EXPECT_EQ(t.v[w.tri][w.local], 2);
  w = t.walk(0, {1.5, 0.5});
  ASSERT_EQ(w.kind, gen::WalkResult::kBlocked);
  EXPECT_TRUE(t.constrained(w.tri, w.local));
}

// Points inserted by split_at in a square and in a jittered grid, with and without the
// reconnection after each: every invariant holds after every insertion, and the stack holds
// the new triangles' edges opposite the new vertex (3 in a triangle, 4 on an edge).
TEST(Tri, SplitsKeepEveryInvariant) {
  for (int which = 0; which < 2; ++which) {
    for (bool reconnect : {false, true}) {
      SCOPED_TRACE(std::to_string(which) + (reconnect ? " reconnected" : " plain"));
      Tri t = which == 0 ? unit_square_tri()
                         : test::grid_tri(fixtures::jittered_grid(6, 0.2, 3),
                                          [](Vec2) { return Metric2::isotropic(0.1); });
      std::mt19937 rng(5);
      std::uniform_real_distribution<double> u(0.02, 0.98);
      int on_edge = 0;
      for (int k = 0; k < 200; ++k) {
        // Every fourth point on the square's diagonal, which the plain splits keep as edges.
        Vec2 p{u(rng), u(rng)};
        if (k % 4 == 3) p.y = p.x;
        Index start = 0;
        while (!t.alive[start]) ++start;
        const gen::WalkResult w = t.walk(start, p);
        if (w.kind != gen::WalkResult::kInside && w.kind != gen::WalkResult::kOnEdge) continue;
        if (w.kind == gen::WalkResult::kOnEdge && t.constrained(w.tri, w.local)) continue;
        const Index x = t.add_vertex(p, Metric2::isotropic(0.1), {}, 0);
        std::vector<std::pair<Index, int>> stack;
        t.split_at(w, x, stack);
        EXPECT_EQ(stack.size(), w.kind == gen::WalkResult::kInside ? 3u : 4u);
        on_edge += w.kind == gen::WalkResult::kOnEdge;
        for (const auto& [s, j] : stack) ASSERT_EQ(t.v[s][j], x) << "edge not opposite x";
        if (reconnect) gen::reconnect_from(t, stack, 1 << 20);
        ASSERT_EQ(invariants(t), "") << "after inserting " << x;
        ASSERT_EQ(gen::check_tri(t), "");
      }
      if (which == 0 && !reconnect) {
        EXPECT_GT(on_edge, 10);
      }
    }
  }
}

// flip() makes the quad's other diagonal, as documented: t = (a, b, d), u = (d, c, a).
TEST(Tri, FlipMakesTheOtherDiagonal) {
  Tri t = unit_square_tri();
  // t0 = (0, 1, 2), diagonal (2, 0) is its edge 1: a = 1, b = 2, c = 0; d = 3 across it.
  ASSERT_TRUE(t.flippable(0, 1));
  t.flip(0, 1);
  EXPECT_EQ(std::set<Index>(t.v[0].begin(), t.v[0].end()), (std::set<Index>{1, 2, 3}));
  EXPECT_EQ(std::set<Index>(t.v[1].begin(), t.v[1].end()), (std::set<Index>{3, 0, 1}));
  EXPECT_GE(t.edge_index(0, 1, 3), 0);  // the new diagonal
  EXPECT_EQ(invariants(t), "");
  // A constrained side is never flippable; nor a diagonal of a quad that is not convex.
  EXPECT_FALSE(t.flippable(0, t.edge_index(0, 1, 2)));
  Tri dart;
  for (Vec2 p : {Vec2{0, 0}, Vec2{1, 0}, Vec2{0.3, 0.3}, Vec2{0, 1}}) dart.add_vertex(p, {}, {}, 0);
  const Index a = dart.add_triangle(0, 1, 2), b = dart.add_triangle(0, 2, 3);
  dart.nbr[a][1] = b;  // across (2, 0)
  dart.nbr[b][2] = a;  // across (0, 2)
  EXPECT_FALSE(dart.flippable(a, 1));
}

TEST(Tri, TriangleWithEdgeFindsALiveTriangleOrNone) {
  Tri t = unit_square_tri();
  std::vector<Index> ring;
  const Index d = gen::triangle_with_edge(t, 0, 2, ring);
  ASSERT_NE(d, kNone);
  EXPECT_GE(t.edge_index(d, 0, 2), 0);
  EXPECT_EQ(ring.size(), 2u);  // the ring of 0 it searched
  EXPECT_GE(t.edge_index(gen::triangle_with_edge(t, 3, 0, ring), 3, 0), 0);
  EXPECT_EQ(gen::triangle_with_edge(t, 1, 3, ring), kNone);  // the other diagonal
  t.flip(0, 1);
  EXPECT_EQ(gen::triangle_with_edge(t, 0, 2, ring), kNone);  // flipped away
  EXPECT_NE(gen::triangle_with_edge(t, 1, 3, ring), kNone);
}

// The bend rates grow only on the first nonzero one, and read 0 beyond their size.
TEST(Tri, BendGrowsOnlyForANonzeroRate) {
  Tri t = unit_square_tri();
  t.set_bend(2, 0.0f);
  EXPECT_TRUE(t.bend.empty());
  EXPECT_EQ(t.bend_at(2), 0.0f);
  EXPECT_EQ(t.bend_at(1000), 0.0f);
  t.set_bend(2, 0.5f);
  EXPECT_EQ(t.bend_at(2), 0.5f);
  EXPECT_EQ(t.bend_at(1), 0.0f);
  EXPECT_GE(t.bend.size(), 3u);
}

// compact() drops the dead slots and the kVBox vertices, renumbering the rest in order with
// their arrays (coordinates, metrics, flags, bend rates) and adjacency.
TEST(Tri, CompactRenumbersTheLiveTrianglesAndTheKeptVertices) {
  Tri t = unit_square_tri();
  const Index x = insert(t, {0.4, 0.3});
  const Index y = insert(t, {0.7, 0.6});
  ASSERT_NE(x, kNone);
  ASSERT_NE(y, kNone);
  t.set_bend(y, 0.25f);
  std::vector<Index> changed;
  ASSERT_TRUE(t.remove_vertex(x, changed));
  const Vec2 py = t.xy[y];
  t.compact();
  EXPECT_EQ(t.num_vertices(), 5);
  EXPECT_EQ(t.num_tri_slots(), live_triangles(t));
  EXPECT_EQ(t.num_tri_slots(), 4);
  EXPECT_EQ(t.xy[y - 1], py);  // y moved down by one, over x
  EXPECT_EQ(t.bend_at(y - 1), 0.25f);
  EXPECT_EQ(t.vflag[y - 1] & gen::kVBox, 0);
  EXPECT_EQ(invariants(t), "");
  EXPECT_EQ(gen::check_tri(t), "");
}

// reserve() leaves room: no array moves while the mesh stays within it.
TEST(Tri, ReserveKeepsTheArraysInPlace) {
  Tri t;
  t.reserve(64, 128);
  const Vec2* xy = t.xy.data();
  const auto* v = t.v.data();
  for (int i = 0; i < 64; ++i) t.add_vertex({i * 1.0, 0.0}, Metric2(), {}, 0);
  for (int i = 0; i < 128; ++i) t.add_triangle(0, 1, 2);
  EXPECT_EQ(t.xy.data(), xy);
  EXPECT_EQ(t.v.data(), v);
}

// check_tri() names the first broken invariant.
TEST(Tri, CheckTriNamesABrokenLink) {
  Tri t = unit_square_tri();
  ASSERT_EQ(gen::check_tri(t), "");
  Tri asym = t;
  asym.nbr[1][2] = kNone;  // 0 still links to 1
  EXPECT_NE(gen::check_tri(asym).find("asymmetric"), std::string::npos);
  Tri ref = t;
  ref.ref[0][1] = 7;  // one side of the diagonal constrained
  EXPECT_NE(gen::check_tri(ref).find("ref mismatch"), std::string::npos);
  Tri vt = t;
  vt.vt[3] = 0;  // (0, 1, 2) has no vertex 3
  EXPECT_NE(gen::check_tri(vt).find("vt wrong"), std::string::npos);
  Tri neg = t;
  std::swap(neg.v[0][1], neg.v[0][2]);
  EXPECT_NE(gen::check_tri(neg).find("not positive"), std::string::npos);
}

}  // namespace
}  // namespace amesh
