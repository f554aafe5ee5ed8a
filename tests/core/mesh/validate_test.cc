#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "amesh/mesh/mesh.h"
#include "fixtures/fixtures.h"

namespace amesh {
namespace {

using ::testing::HasSubstr;

// True when some problem contains `text`.
bool has_problem(const MeshCheck& c, const std::string& text) {
  for (const MeshProblem& p : c.problems) {
    if (p.what.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string all(const MeshCheck& c) {
  std::string s;
  for (const MeshProblem& p : c.problems) s += p.what + "\n";
  return s;
}

TEST(CheckValid, EveryFixtureIsValid) {
  for (const bool adj : {false, true}) {
    for (const auto& [name, m] : fixtures::corpus(adj)) {
      const MeshCheck c = check_valid(m);
      EXPECT_TRUE(c.ok()) << name << ":\n" << all(c);
      EXPECT_EQ(c.total_problems, 0);
      EXPECT_TRUE(c.status().ok());
    }
  }
  EXPECT_TRUE(check_valid(fixtures::quad_mesh(3, true)).ok());
  EXPECT_TRUE(check_valid(Mesh{}).ok());
}

TEST(CheckValid, LargeMeshIsCheckedQuickly) {
  const Mesh m = fixtures::unit_square_grid(200);
  const auto t0 = std::chrono::steady_clock::now();
  const MeshCheck c = check_valid(m);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("check_valid on 80k triangles with adjacency: %.1f ms\n", ms);
  EXPECT_TRUE(c.ok());
}

TEST(CheckValid, SignedAreaOfFixtures) {
  EXPECT_DOUBLE_EQ(signed_area(fixtures::single_triangle()), 0.5);
  EXPECT_NEAR(signed_area(fixtures::unit_square_grid(7)), 1.0, 1e-14);
  EXPECT_NEAR(signed_area(fixtures::l_shape(3)), 3.0, 1e-14);
  EXPECT_NEAR(signed_area(fixtures::square_with_hole(2)), 8.0, 1e-13);
  EXPECT_NEAR(signed_area(fixtures::quad_mesh(4)), 1.0, 1e-14);
  EXPECT_NEAR(signed_area(fixtures::quad_mesh(4, true)), 1.0, 1e-14);
  Mesh m = fixtures::two_triangles(false);
  std::swap(m.tri[0][1], m.tri[0][2]);
  EXPECT_DOUBLE_EQ(signed_area(m), 0.0);
  m.tri[1][0] = 99;  // guarded: skipped
  EXPECT_DOUBLE_EQ(signed_area(m), -0.5);
}

TEST(CheckValid, InvertedTriangle) {
  Mesh m = fixtures::unit_square_grid(2, false);
  std::swap(m.tri[3][1], m.tri[3][2]);
  const MeshCheck c = check_valid(m);
  EXPECT_FALSE(c.ok());
  EXPECT_TRUE(has_problem(c, "triangle 3 is inverted (signed area -0.125)")) << all(c);
  EXPECT_EQ(c.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(c.status().message(), HasSubstr("triangle 3 is inverted"));
}

TEST(CheckValid, ZeroAreaTriangle) {
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {2, 0}, {1, 1}};
  m.tri = {{0, 1, 3}, {1, 2, 3}, {0, 2, 1}};  // the last is flat
  const MeshCheck c = check_valid(m, {.require_boundary_edges = false});
  EXPECT_TRUE(has_problem(c, "triangle 2 has zero area")) << all(c);
}

TEST(CheckValid, NonManifoldEdge) {
  Mesh m = fixtures::two_triangles(false);
  m.xy.push_back({2, 0.5});
  m.tri.push_back({2, 0, 4});
  const MeshCheck c = check_valid(m);
  EXPECT_TRUE(has_problem(c, "edge (0, 2) is shared by 3 elements")) << all(c);
  EXPECT_TRUE(has_problem(c, "non-manifold"));
}

TEST(CheckValid, SameOrientationOnASharedEdgeAndOpenBoundary) {
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {0.5, 1}, {0.6, 2}};
  m.tri = {{0, 1, 2}, {0, 1, 3}};  // both counter-clockwise, overlapping
  const MeshCheck c = check_valid(m, {.require_boundary_edges = false});
  EXPECT_TRUE(has_problem(c,
                          "edge (0, 1) is shared by triangle 0 and triangle 1 with the same "
                          "orientation"))
      << all(c);
  EXPECT_TRUE(has_problem(c, "boundary is open at vertex 0")) << all(c);
}

TEST(CheckValid, HoleInTheMeshIsAFreeEdgeNotInEdge) {
  // Removing an interior triangle leaves a closed but unlisted boundary loop.
  Mesh m = fixtures::unit_square_grid(3, false);
  m.tri.erase(m.tri.begin() + 8);  // cell (1,1), the centre
  const MeshCheck c = check_valid(m);
  EXPECT_FALSE(c.ok());
  EXPECT_EQ(c.total_problems, 3) << all(c);
  EXPECT_TRUE(has_problem(c, "is not in mesh.edge")) << all(c);
  // Not requiring the boundary edges: the mesh (with its hole) is valid.
  EXPECT_TRUE(check_valid(m, {.require_boundary_edges = false}).ok());
}

TEST(CheckValid, MissingAndExtraBoundaryEdges) {
  Mesh m = fixtures::unit_square_grid(2, false);
  ASSERT_EQ(m.edge[0], (std::array<Index, 2>{0, 1}));
  m.edge.erase(m.edge.begin());
  m.edge_ref.erase(m.edge_ref.begin());
  MeshCheck c = check_valid(m);
  EXPECT_TRUE(has_problem(c, "free edge (0, 1) of triangle 0 is not in mesh.edge")) << all(c);
  EXPECT_EQ(c.total_problems, 1);
  // An edge that is not an edge of the mesh, and a duplicate.
  m = fixtures::unit_square_grid(2, false);
  m.edge.push_back({0, 8});
  m.edge.push_back({1, 0});
  m.edge_ref.push_back(7);
  m.edge_ref.push_back(7);
  c = check_valid(m);
  EXPECT_TRUE(has_problem(c, "edge 8 (0, 8) is not an edge of any element")) << all(c);
  EXPECT_TRUE(has_problem(c, "edge 9 (1, 0) duplicates edge 0")) << all(c);
  // An interior constrained edge is allowed: (0, 4) is the diagonal of cell (0, 0).
  m = fixtures::unit_square_grid(2, false);
  m.edge.push_back({0, 4});
  m.edge_ref.push_back(9);
  EXPECT_TRUE(check_valid(m).ok()) << all(check_valid(m));
}

TEST(CheckValid, IndicesOutOfRange) {
  Mesh m = fixtures::two_triangles(false);
  m.tri[1][1] = 17;
  m.edge[2][0] = -3;
  m.corners.push_back(4);
  m.required_edges.push_back(4);
  m.required_vertices.push_back(-1);
  const MeshCheck c = check_valid(m);
  EXPECT_TRUE(has_problem(c, "triangle 1: vertex index 17 out of range [0, 4)")) << all(c);
  EXPECT_TRUE(has_problem(c, "edge 2: vertex index -3 out of range [0, 4)")) << all(c);
  EXPECT_TRUE(has_problem(c, "corners[4] = 4 is out of range [0, 4) of vertices")) << all(c);
  EXPECT_TRUE(has_problem(c, "required_edges[0] = 4 is out of range [0, 4) of edges")) << all(c);
  EXPECT_TRUE(has_problem(c, "required_vertices[0] = -1 is out of range")) << all(c);
  Mesh q = fixtures::quad_mesh(2, true, false);
  q.quad[3][2] = 100;
  EXPECT_TRUE(has_problem(check_valid(q), "quad 3: vertex index 100 out of range"));
}

TEST(CheckValid, RefArraySizesDuplicateAndUnusedVertices) {
  Mesh m = fixtures::two_triangles(false);
  m.tri_ref = {1};
  m.xy.push_back({0.5, 0.5});  // unused
  m.xy.push_back({1, 1});      // duplicates vertex 2, unused
  m.xy[0].x = NAN;
  const MeshCheck c = check_valid(m);
  EXPECT_TRUE(has_problem(c, "tri_ref has 1 entries, expected 0 or 2")) << all(c);
  EXPECT_TRUE(has_problem(c, "vertex 4 is not used by any element")) << all(c);
  EXPECT_TRUE(has_problem(c, "vertices 2 and 5 coincide at (1, 1)")) << all(c);
  EXPECT_TRUE(has_problem(c, "vertex 0 has a non-finite coordinate")) << all(c);
}

TEST(CheckValid, Quads) {
  // A non-convex (dart) quad is valid.
  Mesh dart;
  dart.xy = {{0, 0}, {2, 1}, {0, 2}, {0.5, 1}};
  dart.quad = {{0, 1, 2, 3}};
  dart.edge = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  EXPECT_TRUE(check_valid(dart).ok()) << all(check_valid(dart));
  // Clockwise: inverted. Bow-tie: self-intersecting. A fold: degenerate.
  Mesh m = dart;
  m.quad = {{0, 3, 2, 1}};
  EXPECT_TRUE(has_problem(check_valid(m), "quad 0 is inverted (signed area -1.5)"))
      << all(check_valid(m));
  m = fixtures::quad_mesh(1, true, false);
  m.quad = {{0, 1, 2, 3}};  // (0,0) (1,0) (0,1) (1,1)
  EXPECT_TRUE(has_problem(check_valid(m), "quad 0 is self-intersecting")) << all(check_valid(m));
  Mesh f;
  f.xy = {{0, 0}, {2, 0}, {1, 0}, {1, 1}};
  f.quad = {{0, 1, 2, 3}};
  EXPECT_TRUE(
      has_problem(check_valid(f, {.require_boundary_edges = false}), "quad 0 is degenerate"))
      << all(check_valid(f, {.require_boundary_edges = false}));
  // Mixed mesh: a quad and a triangle sharing an edge in the same direction.
  Mesh mix = fixtures::quad_mesh(2, false, false);
  std::swap(mix.tri[0][1], mix.tri[0][2]);
  EXPECT_FALSE(check_valid(mix).ok());
}

TEST(CheckValid, StaleAndCorruptAdjacency) {
  Mesh m = fixtures::unit_square_grid(2);
  EXPECT_TRUE(check_valid(m).ok());
  m.tri_nbr.pop_back();
  EXPECT_TRUE(has_problem(check_valid(m), "adjacency is stale")) << all(check_valid(m));
  m = fixtures::unit_square_grid(2);
  m.tri_nbr[0][0] = 2;
  MeshCheck c = check_valid(m);
  EXPECT_TRUE(
      has_problem(c, "adjacency: triangle 0 edge 0 has neighbour 2 (edge 1), expected 3 (edge 1)"))
      << all(c);
  m = fixtures::unit_square_grid(2);
  m.tri_nbr[0][2] = 5;  // a boundary edge given a neighbour
  c = check_valid(m);
  EXPECT_TRUE(has_problem(c, "adjacency: triangle 0 edge 2 has neighbour 5")) << all(c);
  m = fixtures::unit_square_grid(2);
  std::swap(m.v2t[0], m.v2t[5]);
  c = check_valid(m);
  EXPECT_TRUE(has_problem(c, "v2t: the triangles listed around vertex 0")) << all(c);
  m = fixtures::unit_square_grid(2);
  m.v2t.pop_back();
  EXPECT_TRUE(has_problem(check_valid(m), "v2t is stale"));
}

TEST(CheckValid, OverlapWithoutInversionIsFound) {
  // Five positive triangles around vertex 0 whose rim goes round twice (a pentagram): every
  // element test passes; the angle sum (720 degrees) and the crossing boundary do not.
  Mesh m;
  m.xy.push_back({0, 0});
  for (int k = 0; k < 5; ++k) {
    const double a = 2 * std::numbers::pi * (2 * k % 5) / 5.0;
    m.xy.push_back({std::cos(a), std::sin(a)});
  }
  for (int k = 0; k < 5; ++k) {
    m.tri.push_back({0, 1 + k, 1 + (k + 1) % 5});
    m.edge.push_back({1 + k, 1 + (k + 1) % 5});
  }
  const MeshCheck c = check_valid(m);
  EXPECT_TRUE(has_problem(c, "elements overlap around vertex 0 (angle sum 720 degrees")) << all(c);
  EXPECT_TRUE(has_problem(c, "cross")) << all(c);
  for (Index t = 0; t < 5; ++t) EXPECT_FALSE(has_problem(c, "triangle " + std::to_string(t)));
}

TEST(CheckValid, ProblemsAreCappedButCounted) {
  Mesh m = fixtures::unit_square_grid(10, false);
  for (auto& t : m.tri) std::swap(t[1], t[2]);  // all 200 inverted (and more)
  const MeshCheck c = check_valid(m, {.max_problems = 7});
  EXPECT_EQ(c.problems.size(), 7u);
  EXPECT_GE(c.total_problems, 200);
  EXPECT_THAT(c.status().message(), HasSubstr("problems): triangle 0 is inverted"));
  const MeshCheck c0 = check_valid(m, {.max_problems = 0});
  EXPECT_FALSE(c0.ok());  // at least one problem is always kept
}

}  // namespace
}  // namespace amesh
