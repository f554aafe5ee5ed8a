// Medit ASCII .mesh / .sol: round trips, files in the shape mmg2d writes, skipped keywords,
// dispatch and file-system errors.
#include <cmath>

#include "io_test_util.h"

namespace amesh::io {
namespace {

using testing::data_path;
using testing::expect_parse_error;
using testing::expect_same_mesh;
using testing::read_bytes;
using testing::sample_mesh;
using testing::TempDir;
using testing::write_bytes;

TEST(MeditAscii, RoundTripKeepsEveryArrayExactly) {
  TempDir dir;
  const Mesh m = sample_mesh();
  ASSERT_TRUE(write_mesh(m, dir.path("m.mesh")).ok());
  auto back = read_mesh(dir.path("m.mesh"));
  ASSERT_TRUE(back) << back.status().to_string();
  expect_same_mesh(m, *back);
}

TEST(MeditAscii, WritesTheMmgLayout) {
  TempDir dir;
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {0, 0.5}};
  m.tri = {{0, 1, 2}};
  ASSERT_TRUE(write_mesh(m, dir.path("t.mesh")).ok());
  // No refs in memory -> 0 on disk; 1-based indices; shortest exact numbers.
  EXPECT_EQ(read_bytes(dir.path("t.mesh")),
            "MeshVersionFormatted 2\n\nDimension 2\n\nVertices\n3\n0 0 0\n1 0 0\n0 0.5 0\n"
            "\nTriangles\n1\n1 2 3 0\n\nEnd\n");
}

TEST(MeditAscii, EmptyRefsReadBackAsZeros) {
  TempDir dir;
  Mesh m = sample_mesh();
  m.vertex_ref.clear();
  m.edge_ref.clear();
  ASSERT_TRUE(write_mesh(m, dir.path("m.mesh")).ok());
  auto back = read_mesh(dir.path("m.mesh"));
  ASSERT_TRUE(back) << back.status().to_string();
  EXPECT_EQ(back->vertex_ref, std::vector<std::int32_t>(9, 0));
  EXPECT_EQ(back->edge_ref, std::vector<std::int32_t>(8, 0));
}

TEST(MeditAscii, ReadsAnMmg2dOutputFile) {
  auto m = read_mesh(data_path("mmg2d_square.mesh"));
  ASSERT_TRUE(m) << m.status().to_string();
  ASSERT_EQ(m->num_vertices(), 5);
  EXPECT_EQ(m->xy[2], Vec2(1, 1));
  EXPECT_EQ(m->xy[4], Vec2(0.333333333333333, 0.666666666666667));
  EXPECT_EQ(m->vertex_ref, (std::vector<std::int32_t>{1, 1, 2, 2, 0}));
  EXPECT_EQ(m->corners, (std::vector<Index>{0, 1, 2, 3}));
  EXPECT_EQ(m->required_vertices, (std::vector<Index>{0, 1, 2, 3}));
  ASSERT_EQ(m->num_edges(), 4);
  EXPECT_EQ(m->edge[3], (std::array<Index, 2>{3, 0}));
  EXPECT_EQ(m->edge_ref, (std::vector<std::int32_t>{10, 20, 30, 40}));
  EXPECT_EQ(m->required_edges, (std::vector<Index>{0, 2}));
  ASSERT_EQ(m->num_triangles(), 4);
  EXPECT_EQ(m->tri[1], (std::array<Index, 3>{1, 2, 4}));
  EXPECT_EQ(m->tri_ref, (std::vector<std::int32_t>{1, 1, 2, 2}));
  EXPECT_TRUE(m->quad.empty());
}

TEST(MeditAscii, SkipsCommentsUnknownAndUnstoredKeywordsCaseInsensitively) {
  auto m = read_mesh(data_path("medit_skip.mesh"));
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_EQ(m->num_vertices(), 4);
  EXPECT_EQ(m->xy[1], Vec2(1, 0));
  ASSERT_EQ(m->num_quads(), 1);
  EXPECT_EQ(m->quad[0], (std::array<Index, 4>{0, 1, 2, 3}));
  EXPECT_EQ(m->quad_ref, (std::vector<std::int32_t>{9}));
  ASSERT_EQ(m->num_edges(), 4);  // after the skipped blocks, on one line
  EXPECT_EQ(m->edge[2], (std::array<Index, 2>{2, 3}));
  EXPECT_TRUE(m->tri.empty());
  EXPECT_EQ(m->ridges, (std::vector<Index>{0, 1}));  // read before the Edges they name
}

TEST(MeditAscii, KeepsCornersRequiredAndRidgesThroughARoundTrip) {
  TempDir dir;
  Mesh m = sample_mesh();
  ASSERT_TRUE(write_mesh(m, dir.path("k.mesh")).ok());
  const std::string text = read_bytes(dir.path("k.mesh"));
  EXPECT_THAT(text, ::testing::HasSubstr("\nCorners\n4\n1\n3\n9\n7\n"));
  EXPECT_THAT(text, ::testing::HasSubstr("\nRequiredVertices\n1\n5\n"));
  EXPECT_THAT(text, ::testing::HasSubstr("\nRequiredEdges\n2\n1\n6\n"));
  EXPECT_THAT(text, ::testing::HasSubstr("\nRidges\n3\n3\n4\n8\n"));
  auto back = read_mesh(dir.path("k.mesh"));
  ASSERT_TRUE(back) << back.status().to_string();
  expect_same_mesh(m, *back);
  m.ridges = {8};
  EXPECT_THAT(write_mesh(m, dir.path("k.mesh")).message(),
              ::testing::HasSubstr("ridge 0: edge index 8"));
}

TEST(MeditAscii, ReadsPlanarDimension3FilesAsMmgWritesThemForGmsh) {
  auto m = read_mesh(data_path("mmg2d_planar3d.mesh"));
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_EQ(m->xy, (std::vector<Vec2>{{0, 0}, {2, 0}, {0, 3}}));
  EXPECT_EQ(m->vertex_ref, (std::vector<std::int32_t>{7, 7, 8}));
  EXPECT_EQ(m->tri_ref, (std::vector<std::int32_t>{5}));
  auto s = read_sol(data_path("mmg2d_planar3d.sol"), 3);
  ASSERT_TRUE(s) << s.status().to_string();
  ASSERT_EQ(s->fields.size(), 2u);
  EXPECT_EQ(s->fields[0].type, FieldType::kScalar);
  EXPECT_EQ(s->fields[0].values, (std::vector<double>{0.5, 1.5, 2.5}));
  EXPECT_EQ(s->fields[1].type, FieldType::kTensor);
  // m11 m12 m22 (m13 = m23 = 0, m33 = 1 dropped).
  EXPECT_EQ(s->fields[1].values, (std::vector<double>{1, 0.25, 2, 10, 0, 20, 3, 1, 4}));
}

TEST(MeditSol, ReadsAnMmg2dMetricFile) {
  auto s = read_sol(data_path("mmg2d_square.sol"), 5);
  ASSERT_TRUE(s) << s.status().to_string();
  EXPECT_EQ(s->num_vertices, 5);
  ASSERT_EQ(s->fields.size(), 1u);
  EXPECT_EQ(s->fields[0].name, "sol0");
  EXPECT_EQ(s->fields[0].type, FieldType::kTensor);
  // Type 3 is not judged: vertex 4 (4 -1 1) is not positive definite and still read.
  EXPECT_EQ(s->fields[0].values,
            (std::vector<double>{100, 0, 1, 100, 0.5, 4, 1, 0, 1, 4, -1, 1, 2.5, 1.25e-3, 1e-4}));
}

TEST(MeditSol, RoundTripScalarVectorTensorOnOneLine) {
  TempDir dir;
  Solution s;
  s.num_vertices = 3;
  s.fields = {{"a", FieldType::kScalar, {1.0 / 3.0, -2e-310, 7}},
              {"b", FieldType::kVector, {1, 2, 3, 4, 5, 6}},
              {"m", FieldType::kTensor, {1e6, -0.1, 1e-6, 1, 0, 1, 0.1, 0.2, 0.3}}};
  ASSERT_TRUE(write_sol(s, dir.path("s.sol")).ok());
  const std::string text = read_bytes(dir.path("s.sol"));
  EXPECT_THAT(text, ::testing::HasSubstr("SolAtVertices\n3\n3 1 2 3\n"));
  auto back = read_sol(dir.path("s.sol"), 3);
  ASSERT_TRUE(back) << back.status().to_string();
  ASSERT_EQ(back->fields.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(back->fields[k].type, s.fields[k].type);
    EXPECT_EQ(back->fields[k].values, s.fields[k].values);
    EXPECT_EQ(back->fields[k].name, "sol" + std::to_string(k));
  }
}

TEST(MeditSol, VertexCountMismatchIsAParseError) {
  auto s = read_sol(data_path("mmg2d_square.sol"), 6);
  expect_parse_error(s.status(), {"mmg2d_square.sol", "5 solution values", "6 vertices"});
}

TEST(MeditSol, WriteChecksFieldSizesAndValues) {
  TempDir dir;
  Solution s;
  s.num_vertices = 2;
  s.fields = {{"m", FieldType::kTensor, {1, 0, 1}}};
  Status st = write_sol(s, dir.path("s.sol"));
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), ::testing::HasSubstr("has 3 values"));
  s.fields[0].values = {1, 0, 1, 1, NAN, 1};
  st = write_sol(s, dir.path("s.sol"));
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), ::testing::HasSubstr("not finite"));
  EXPECT_EQ(write_sol(Solution{}, dir.path("s.sol")).code(), StatusCode::kInvalidArgument);
}

TEST(Io, FormatFromPathByExtension) {
  EXPECT_EQ(*format_from_path("a/b.mesh"), Format::kMedit);
  EXPECT_EQ(*format_from_path("B.MESHB"), Format::kMeditBinary);
  EXPECT_EQ(*format_from_path("x.msh"), Format::kGmsh);
  EXPECT_EQ(*format_from_path("x.vtu"), Format::kVtu);
  EXPECT_EQ(*format_from_path("x.sol"), Format::kSol);
  EXPECT_EQ(*format_from_path("x.solb"), Format::kSolBinary);
  EXPECT_EQ(format_from_path("x.stl").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(format_from_path("dir.mesh/file").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(num_components(FieldType::kTensor), 3);
}

TEST(Io, MissingFileIsNotFoundNamingThePath) {
  auto m = read_mesh("/nonexistent/dir/none.mesh");
  EXPECT_EQ(m.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(m.status().message(), ::testing::HasSubstr("/nonexistent/dir/none.mesh"));
  auto s = read_sol("/nonexistent/none.solb");
  EXPECT_EQ(s.status().code(), StatusCode::kNotFound);
}

TEST(Io, UnreadableOrUnwritablePathsAreIoErrors) {
  TempDir dir;
  std::filesystem::create_directories(dir.path("d.mesh"));
  auto m = read_mesh(dir.path("d.mesh"));  // a directory
  EXPECT_EQ(m.status().code(), StatusCode::kIoError) << m.status().to_string();
  EXPECT_THAT(m.status().message(), ::testing::HasSubstr("d.mesh"));
  Status st = write_mesh(sample_mesh(), dir.path("no/such/dir/x.mesh"));
  EXPECT_EQ(st.code(), StatusCode::kIoError);
  EXPECT_THAT(st.message(), ::testing::HasSubstr("no/such/dir/x.mesh"));
}

TEST(Io, WrongKindOfFileForTheCall) {
  TempDir dir;
  EXPECT_EQ(read_mesh(dir.path("x.sol")).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(read_mesh(dir.path("x.vtu")).status().code(), StatusCode::kUnimplemented);
  EXPECT_EQ(read_sol(dir.path("x.mesh")).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(write_mesh(sample_mesh(), dir.path("x.sol")).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(write_sol(Solution{}, dir.path("x.msh")).code(), StatusCode::kInvalidArgument);
  WriteOptions cells;
  cells.cell_fields = {{"q", FieldType::kScalar, std::vector<double>(6, 1.0)}};
  EXPECT_EQ(write_mesh(sample_mesh(), dir.path("x.mesh"), {}, cells).code(),
            StatusCode::kInvalidArgument);
}

TEST(Io, WriteRejectsInvalidMeshes) {
  TempDir dir;
  Mesh m = sample_mesh();
  m.tri[2][1] = 9;
  Status st = write_mesh(m, dir.path("x.mesh"));
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), ::testing::HasSubstr("triangle 2: vertex index 9 out of range [0, 9)"));
  m = sample_mesh();
  m.tri_ref.pop_back();
  EXPECT_THAT(write_mesh(m, dir.path("x.meshb")).message(), ::testing::HasSubstr("tri_ref"));
  m = sample_mesh();
  m.required_edges.push_back(8);
  EXPECT_THAT(write_mesh(m, dir.path("x.msh")).message(),
              ::testing::HasSubstr("required edge 2: edge index 8"));
  m = sample_mesh();
  m.xy[3].y = INFINITY;
  EXPECT_THAT(write_mesh(m, dir.path("x.vtu")).message(), ::testing::HasSubstr("vertex 3"));
}

}  // namespace
}  // namespace amesh::io
