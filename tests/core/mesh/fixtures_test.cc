#include "fixtures/fixtures.h"

#include <gtest/gtest.h>

namespace amesh {
namespace {

TEST(Fixtures, UnitSquareGridLayout) {
  const Mesh m = fixtures::unit_square_grid(3);
  EXPECT_EQ(m.num_vertices(), 16);
  EXPECT_EQ(m.num_triangles(), 18);
  EXPECT_EQ(m.num_edges(), 12);
  EXPECT_EQ(m.xy[7], (Vec2{1, 1.0 / 3.0}));  // (i, j) = (3, 1)
  EXPECT_EQ(m.xy[15], (Vec2{1, 1}));
  // Cell (i, j) = (2, 1): triangles 2 * (1 * 3 + 2) = 10 and 11.
  EXPECT_EQ(m.tri[10], (std::array<Index, 3>{6, 7, 11}));
  EXPECT_EQ(m.tri[11], (std::array<Index, 3>{6, 11, 10}));
  EXPECT_EQ(m.edge_ref, (std::vector<std::int32_t>{1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4}));
  EXPECT_EQ(m.edge[0], (std::array<Index, 2>{0, 1}));
  EXPECT_EQ(m.edge[6], (std::array<Index, 2>{15, 14}));  // top, right to left
  EXPECT_EQ(m.corners, (std::vector<Index>{0, 3, 15, 12}));
}

TEST(Fixtures, ShapesHaveTheirCounts) {
  const Mesh l = fixtures::l_shape(2);
  EXPECT_EQ(l.num_triangles(), 2 * 12);
  EXPECT_EQ(l.num_edges(), 16);
  EXPECT_EQ(l.corners.size(), 6u);
  const Mesh h = fixtures::square_with_hole(1);
  EXPECT_EQ(h.num_triangles(), 16);
  EXPECT_EQ(h.num_vertices(), 16);
  EXPECT_EQ(h.num_edges(), 16);
  EXPECT_EQ(h.corners.size(), 8u);
  EXPECT_EQ(h.edge_ref,
            (std::vector<std::int32_t>{1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4, 8, 7, 6, 5}));
  const Mesh q = fixtures::quad_mesh(2);
  EXPECT_EQ(q.num_quads(), 2);
  EXPECT_EQ(q.num_triangles(), 4);
  EXPECT_EQ(fixtures::quad_mesh(2, true).num_triangles(), 0);
  EXPECT_EQ(fixtures::fan(9).num_triangles(), 9);
}

}  // namespace
}  // namespace amesh
