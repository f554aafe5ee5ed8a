#include <algorithm>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "amesh/mesh/mesh.h"
#include "fixtures/fixtures.h"

namespace amesh {
namespace {

using ::testing::HasSubstr;

TEST(Adjacency, HandComputedOnTwoByTwoGrid) {
  // Vertex (i, j) = 3j + i. Cell (0,0): t0 = (0,1,4), t1 = (0,4,3); cell (1,0): t2 = (1,2,5),
  // t3 = (1,5,4); cell (0,1): t4 = (3,4,7), t5 = (3,7,6).
  Mesh m = fixtures::unit_square_grid(2);
  ASSERT_EQ(m.num_triangles(), 8);
  EXPECT_EQ(m.tri[0], (std::array<Index, 3>{0, 1, 4}));
  EXPECT_EQ(m.tri[3], (std::array<Index, 3>{1, 5, 4}));
  // t0 edge 0 = (1,4) is t3 edge 1 = (4,1); t0 edge 1 = (4,0) is t1 edge 2 = (0,4); edge 2 free.
  EXPECT_EQ(m.tri_nbr[0], (std::array<Index, 3>{3, 1, kNone}));
  EXPECT_EQ(m.tri_nbr_edge[0][0], 1);
  EXPECT_EQ(m.tri_nbr_edge[0][1], 2);
  // t1 = (0,4,3): edge 0 = (4,3) is t4 edge 2 = (3,4); edge 1 = (3,0) free; edge 2 = (0,4) -> t0.
  EXPECT_EQ(m.tri_nbr[1], (std::array<Index, 3>{4, kNone, 0}));
  EXPECT_EQ(m.tri_nbr_edge[1][0], 2);
  EXPECT_EQ(m.tri_nbr_edge[1][2], 1);
  // v2t: vertex 4 (the centre) is in t0, t1, t3, t4, t6, t7... all but t2 and t5.
  ASSERT_EQ(m.v2t_offsets.size(), 10u);
  const std::vector<Index> around4(m.v2t.begin() + m.v2t_offsets[4],
                                   m.v2t.begin() + m.v2t_offsets[5]);
  EXPECT_EQ(around4, (std::vector<Index>{0, 1, 3, 4, 6, 7}));
  EXPECT_EQ(m.v2t_offsets[1] - m.v2t_offsets[0], 2);  // vertex 0: t0, t1
  EXPECT_EQ(m.v2t_offsets[3] - m.v2t_offsets[2], 1);  // vertex 2 (1,0): t2 only
}

TEST(Adjacency, InvariantsOverTheFixtureCorpus) {
  for (const auto& [name, m] : fixtures::corpus()) {
    SCOPED_TRACE(name);
    if (m.tri.empty()) continue;
    ASSERT_TRUE(m.has_adjacency());
    std::int64_t free_edges = 0;
    for (Index t = 0; t < m.num_triangles(); ++t) {
      for (int j = 0; j < 3; ++j) {
        const Index n = m.tri_nbr[t][j];
        if (n == kNone) {
          ++free_edges;
          continue;
        }
        const int k = m.tri_nbr_edge[t][j];
        ASSERT_EQ(m.tri_nbr[n][k], t);
        ASSERT_EQ(m.tri_nbr_edge[n][k], j);
        // The same edge, traversed the other way.
        EXPECT_EQ(m.tri[t][kTriEdge[j][0]], m.tri[n][kTriEdge[k][1]]);
        EXPECT_EQ(m.tri[t][kTriEdge[j][1]], m.tri[n][kTriEdge[k][0]]);
      }
    }
    // Triangle-only fixtures: the free edges are exactly the boundary edges.
    if (m.quad.empty()) {
      EXPECT_EQ(free_edges, m.num_edges());
    }
    // v2t lists each triangle at each of its vertices.
    ASSERT_EQ(m.v2t.size(), 3 * m.tri.size());
    for (Index v = 0; v < m.num_vertices(); ++v) {
      for (Index i = m.v2t_offsets[v]; i < m.v2t_offsets[v + 1]; ++i) {
        const auto& t = m.tri[m.v2t[i]];
        EXPECT_TRUE(t[0] == v || t[1] == v || t[2] == v);
      }
    }
  }
}

TEST(Adjacency, NonManifoldEdgeIsNamed) {
  Mesh m = fixtures::two_triangles(false);
  m.xy.push_back({2, 0.5});
  m.tri.push_back({2, 0, 4});  // a third triangle on edge (0, 2)
  const Status s = build_adjacency(m);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("edge (0, 2)"));
  EXPECT_THAT(s.message(), HasSubstr("3 triangles (0, 1, 2)"));
  EXPECT_FALSE(m.has_adjacency());  // nothing half-built is left behind
  EXPECT_TRUE(m.v2t.empty());
}

TEST(Adjacency, BadIndexAndRepeatedVertexAreRejected) {
  Mesh m = fixtures::two_triangles(false);
  m.tri[1][2] = 4;
  Status s = build_adjacency(m);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("triangle 1: vertex index 4 out of range [0, 4)"));
  m.tri[1][2] = -1;
  EXPECT_FALSE(build_adjacency(m).ok());
  m.tri[1] = {0, 2, 2};
  s = build_adjacency(m);
  EXPECT_THAT(s.message(), HasSubstr("triangle 1 repeats a vertex"));
}

TEST(Adjacency, RebuildAfterEditAndClear) {
  Mesh m = fixtures::unit_square_grid(3);
  EXPECT_TRUE(m.has_adjacency());
  m.clear_adjacency();
  EXPECT_FALSE(m.has_adjacency());
  EXPECT_TRUE(m.tri_nbr_edge.empty() && m.v2t.empty() && m.v2t_offsets.empty());
  ASSERT_TRUE(build_adjacency(m).ok());
  EXPECT_TRUE(m.has_adjacency());
  // Empty mesh: OK, nothing to link.
  Mesh e;
  EXPECT_TRUE(build_adjacency(e).ok());
  EXPECT_FALSE(e.has_adjacency());
}

TEST(Adjacency, HighDegreeFanIsLinear) {
  // One vertex of degree 20000: the counting-sort table does not degrade (a per-vertex scan
  // would be quadratic here).
  Mesh m = fixtures::fan(20000);
  EXPECT_EQ(m.v2t_offsets[1] - m.v2t_offsets[0], 20000);
  for (Index t = 0; t < m.num_triangles(); ++t) {
    EXPECT_EQ(m.tri_nbr[t][0], kNone);                    // the rim edge
    EXPECT_EQ(m.tri_nbr[t][1], (t + 1) % 20000);          // edge (b, 0)
    EXPECT_EQ(m.tri_nbr[t][2], (t + 20000 - 1) % 20000);  // edge (0, a)
  }
}

}  // namespace
}  // namespace amesh
