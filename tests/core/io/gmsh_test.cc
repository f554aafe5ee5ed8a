// Gmsh MSH 4.1: a file in the shape Gmsh writes, non-contiguous node tags, round trips with
// NodeData, what the writer's model looks like.
#include "io_test_util.h"

namespace amesh::io {
namespace {

using testing::data_path;
using testing::expect_parse_error;
using testing::expect_same_mesh;
using testing::read_bytes;
using testing::sample_mesh;
using testing::TempDir;

TEST(Gmsh, ReadsAGmshOutputFileWithPhysicalGroupsAndNodeData) {
  auto r = read_mesh_with_fields(data_path("gmsh_square.msh"));
  ASSERT_TRUE(r) << r.status().to_string();
  const Mesh& m = r->mesh;
  ASSERT_EQ(m.num_vertices(), 6);
  EXPECT_EQ(m.xy[4], Vec2(0.5, 0));
  EXPECT_EQ(m.xy[5], Vec2(0.5, 0.5));
  EXPECT_EQ(m.corners, (std::vector<Index>{0}));
  EXPECT_EQ(m.vertex_ref, (std::vector<std::int32_t>{4, 0, 0, 0, 0, 0}));  // Physical Point 4
  EXPECT_EQ(m.edge, (std::vector<std::array<Index, 2>>{{0, 4}, {4, 1}, {1, 2}, {2, 3}, {3, 0}}));
  EXPECT_EQ(m.edge_ref, (std::vector<std::int32_t>{1, 1, 1, 1, 2}));  // curves 1-3 wall, 4 inlet
  ASSERT_EQ(m.num_triangles(), 5);
  EXPECT_EQ(m.tri[0], (std::array<Index, 3>{0, 4, 5}));
  EXPECT_EQ(m.tri[4], (std::array<Index, 3>{3, 0, 5}));
  EXPECT_EQ(m.tri_ref, std::vector<std::int32_t>(5, 3));
  ASSERT_EQ(r->fields.size(), 2u);
  EXPECT_EQ(r->fields[0].name, "u");
  EXPECT_EQ(r->fields[0].type, FieldType::kScalar);
  EXPECT_EQ(r->fields[0].values, (std::vector<double>{0, 1, 2, 3, 0.5, 1.5}));
  EXPECT_EQ(r->fields[1].name, "metric");
  EXPECT_EQ(r->fields[1].type, FieldType::kTensor);
  const std::vector<double>& t = r->fields[1].values;
  ASSERT_EQ(t.size(), 18u);
  EXPECT_DOUBLE_EQ(t[0], 2);
  EXPECT_DOUBLE_EQ(t[1], 0.2);  // (xy + yx) / 2 = (0.1 + 0.3) / 2
  EXPECT_DOUBLE_EQ(t[2], 5);
  EXPECT_EQ((std::vector<double>{t[12], t[13], t[14]}), (std::vector<double>{10, -2, 3}));
  EXPECT_EQ((std::vector<double>{t[15], t[16], t[17]}), (std::vector<double>{1e4, 0, 1e-2}));
}

TEST(Gmsh, NodeDataAsASolution) {
  auto s = read_sol(data_path("gmsh_square.msh"), 6);
  ASSERT_TRUE(s) << s.status().to_string();
  EXPECT_EQ(s->num_vertices, 6);
  ASSERT_EQ(s->fields.size(), 2u);
  EXPECT_EQ(s->fields[1].name, "metric");
  EXPECT_EQ(read_sol(data_path("gmsh_square.msh"), 7).status().code(), StatusCode::kParseError);
}

TEST(Gmsh, MapsNonContiguousUnsortedTagsAndSkipsUnknownSections) {
  auto m = read_mesh(data_path("gmsh_gaps.msh"));
  ASSERT_TRUE(m) << m.status().to_string();
  // Tags 3, 7, 55, 101 -> vertices 0..3 (in tag order), parametric coordinates skipped.
  EXPECT_EQ(m->xy, (std::vector<Vec2>{{0, 0}, {1, 2}, {1, 0}, {2, 0}}));
  EXPECT_EQ(m->edge, (std::vector<std::array<Index, 2>>{{0, 2}, {2, 3}}));
  EXPECT_EQ(m->edge_ref, (std::vector<std::int32_t>{0, 0}));  // no physical groups
  EXPECT_EQ(m->tri, (std::vector<std::array<Index, 3>>{{0, 2, 1}, {2, 3, 1}}));
  EXPECT_TRUE(m->vertex_ref.empty());
  EXPECT_TRUE(m->corners.empty());
}

TEST(Gmsh, RoundTripWithNodeData) {
  TempDir dir;
  Mesh m = sample_mesh();
  m.required_vertices.clear();  // not representable in .msh
  m.required_edges.clear();
  m.ridges.clear();
  // Only corners carry vertex refs in .msh.
  std::vector<std::int32_t> vref(9, 0);
  for (Index c : m.corners) vref[c] = m.vertex_ref[c];
  m.vertex_ref = vref;
  std::vector<Field> fields = {
      {"pressure", FieldType::kScalar, {0, 1, 2, 3, 4, 5, 6, 7, 1.0 / 3.0}},
      {"velocity", FieldType::kVector, std::vector<double>(18, -0.25)},
      {"metric", FieldType::kTensor, {}}};
  for (int i = 0; i < 9; ++i) {
    fields[2].values.insert(fields[2].values.end(), {100.0 + i, 0.1 * i - 0.3, 1e-3 * (i + 1)});
  }
  ASSERT_TRUE(write_mesh(m, dir.path("m.msh"), fields).ok());
  auto back = read_mesh_with_fields(dir.path("m.msh"));
  ASSERT_TRUE(back) << back.status().to_string();
  expect_same_mesh(m, back->mesh);
  ASSERT_EQ(back->fields.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(back->fields[k].name, fields[k].name);
    EXPECT_EQ(back->fields[k].type, fields[k].type);
    EXPECT_EQ(back->fields[k].values, fields[k].values);
  }
  // The tensor travels as 9 components, symmetric, zz = 1.
  const std::string text = read_bytes(dir.path("m.msh"));
  EXPECT_THAT(text, ::testing::HasSubstr("\n9\n9\n1 100 -0.3 0 -0.3 0.001 0 0 0 1\n"));
  EXPECT_THAT(text, ::testing::HasSubstr("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"));
}

TEST(Gmsh, WritesAConsistentMinimalModel) {
  TempDir dir;
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.tri = {{0, 1, 2}, {0, 2, 3}};
  m.tri_ref = {0, 0};
  m.edge = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  m.edge_ref = {5, 5, 0, 5};
  m.corners = {2};
  ASSERT_TRUE(write_mesh(m, dir.path("s.msh")).ok());
  const std::string text = read_bytes(dir.path("s.msh"));
  EXPECT_THAT(text, ::testing::HasSubstr("$PhysicalNames\n1\n1 5 \"ref5\"\n$EndPhysicalNames\n"));
  // 1 point, 2 curves (refs 0 and 5), 1 surface; ref 0 has no physical tag.
  EXPECT_THAT(text, ::testing::HasSubstr("$Entities\n1 2 1 0\n1 1 1 0 0\n"));
  EXPECT_THAT(text, ::testing::HasSubstr("\n1 0 1 0 1 1 0 0 0\n"));    // curve ref 0: box, 0, 0
  EXPECT_THAT(text, ::testing::HasSubstr("\n2 0 0 0 1 1 0 1 5 0\n"));  // curve ref 5
  // Corner node in point 1, the other three in surface 1.
  EXPECT_THAT(text, ::testing::HasSubstr("$Nodes\n2 4 1 4\n0 1 0 1\n3\n1 1 0\n2 1 0 3\n1\n2\n4\n"));
  // Elements in runs of equal refs: the point, edges 5 5 | 0 | 5, the triangles.
  EXPECT_THAT(text, ::testing::HasSubstr("$Elements\n5 7 1 7\n0 1 15 1\n1 3\n1 2 1 2\n2 1 2\n"
                                         "3 2 3\n1 1 1 1\n4 3 4\n1 2 1 1\n5 4 1\n2 1 2 2\n"));
  auto back = read_mesh(dir.path("s.msh"));
  ASSERT_TRUE(back) << back.status().to_string();
  m.vertex_ref.clear();  // the corner's ref is 0: nothing to carry
  expect_same_mesh(m, *back);
}

TEST(Gmsh, MeshWithoutCellsStillHostsItsNodes) {
  TempDir dir;
  Mesh m;
  m.xy = {{0, 0}, {1, 0}};
  m.edge = {{0, 1}};
  ASSERT_TRUE(write_mesh(m, dir.path("e.msh")).ok());
  auto back = read_mesh(dir.path("e.msh"));
  ASSERT_TRUE(back) << back.status().to_string();
  EXPECT_EQ(back->xy, m.xy);
  EXPECT_EQ(back->edge, m.edge);
  ASSERT_TRUE(write_mesh(Mesh{}, dir.path("empty.msh")).ok());
  auto empty = read_mesh(dir.path("empty.msh"));
  ASSERT_TRUE(empty) << empty.status().to_string();
  EXPECT_EQ(empty->num_vertices(), 0);
}

TEST(Gmsh, FieldOfTheWrongSizeIsRejected) {
  TempDir dir;
  Status st = write_mesh(sample_mesh(), dir.path("m.msh"), {{"u", FieldType::kScalar, {1, 2}}});
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), ::testing::HasSubstr("field 'u' has 2 values"));
}

// Found by the fuzzer: a $Nodes header that declares no nodes but a tag range, then an element
// naming a tag in that range, read the empty tag map out of bounds.
TEST(Gmsh, ElementsOnAnEmptyNodeSectionAreRefused) {
  const std::string text =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
      "$Entities\n0 0 1 0\n1 0 0 0 1 1 0 0 0\n$EndEntities\n"
      "$Nodes\n1 0 1 1\n2 1 0 0\n$EndNodes\n"
      "$Elements\n1 1 1 1\n2 1 2 1\n1 1 1 1\n$EndElements\n";
  auto r = read_mesh_with_fields_from_memory(text, "empty_nodes.msh");
  ASSERT_FALSE(r.has_value());
  EXPECT_THAT(r.status().message(), ::testing::HasSubstr("unknown node tag 1"));
}

}  // namespace
}  // namespace amesh::io
