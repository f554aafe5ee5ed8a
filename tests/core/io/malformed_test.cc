// The corpus of malformed text files in tests/data/io/bad: each must give PARSE_ERROR with its
// own message naming the file and the line of the problem.
#include "io_test_util.h"

namespace amesh::io {
namespace {

using testing::data_path;
using testing::expect_parse_error;

struct BadCase {
  const char* file;
  std::vector<std::string> message_parts;  // besides the file name
};

std::ostream& operator<<(std::ostream& os, const BadCase& c) { return os << c.file; }

Status read_any(const std::string& path) {
  if (path.ends_with(".sol")) return read_sol(path).status();
  return read_mesh(path).status();
}

class Malformed : public ::testing::TestWithParam<BadCase> {};

TEST_P(Malformed, GivesItsOwnParseError) {
  const BadCase& c = GetParam();
  std::vector<std::string> parts = c.message_parts;
  parts.push_back(std::string("bad/") + c.file);
  expect_parse_error(read_any(data_path(std::string("bad/") + c.file)), parts);
}

const BadCase kMedit[] = {
    {"truncated_vertices.mesh", {"line 7", "unexpected end of file in Vertices entry 3 of 4"}},
    {"truncated_short.mesh",
     {"line 4", "Vertices: declared count 4 needs at least 12 values but only 16 bytes remain",
      "truncated file or wrong count"}},
    {"count_too_small.mesh",
     {"line 8", "expected a keyword, found '0'", "more data than the count of Vertices"}},
    {"count_too_large.mesh",
     {"line 12", "Triangles entry 3 of 3: expected an integer, found 'End'",
      "declared count is larger"}},
    {"index_out_of_range.mesh",
     {"line 12", "Triangles entry 2 of 2: vertex index 5 out of range [1, 4]"}},
    {"index_zero.mesh",
     {"line 12", "Edges entry 2 of 2: vertex index 0 is invalid (Medit indices start at 1)"}},
    {"nan_coordinate.mesh", {"line 6", "Vertices entry 2 of 3: non-finite value 'nan'"}},
    {"inf_coordinate.mesh", {"line 7", "Vertices entry 3 of 3: non-finite value '-inf'"}},
    {"missing_dimension.mesh", {"line 2", "Vertices before Dimension"}},
    {"no_dimension_at_all.mesh", {"line 1", "missing Dimension"}},
    {"wrong_dimension.mesh", {"line 2", "Dimension 4 is not supported"}},
    {"wrong_version.mesh", {"line 1", "unsupported MeshVersionFormatted 7"}},
    {"huge_count.mesh",
     {"line 4", "Vertices: declared count 2000000000 needs at least 6000000000 values",
      "truncated file or wrong count"}},
    {"negative_count.mesh", {"line 4", "Vertices: invalid count -5"}},
    {"garbage.mesh", {"line 1", "not a Medit file: expected MeshVersionFormatted"}},
    {"nonplanar_3d.mesh", {"line 6", "Vertices entry 2 of 2: z = 0.5", "planar"}},
    {"ref_not_integer.mesh", {"line 9", "Edges entry 1 of 1: expected an integer, found '1.5'"}},
    {"required_edge_out_of_range.mesh",
     {"line 12", "RequiredEdges entry 1 of 1: edge index 2 out of range [1, 1]"}},
    {"ridge_out_of_range.mesh",
     {"line 15", "Ridges entry 2 of 2: edge index 3 out of range [1, 2]"}},
    {"ridges_count_too_large.mesh",
     {"line 17", "Ridges entry 3 of 3: expected an integer, found 'End'",
      "declared count is larger"}},
    {"deferred_ridge.mesh",
     {"line 3",
      "Ridges block (read before its targets), entry 1: edge index 4 out of range [1, 1]"}},
    {"deferred_index.mesh",
     {"line 3",
      "Triangles block (read before its targets), entry 1: vertex index 9 out of "
      "range [1, 3]"}},
    {"duplicate_block.mesh", {"line 6", "second Vertices block"}},
    {"stray_number.mesh", {"line 6", "expected a keyword, found '1e999'"}},
};
INSTANTIATE_TEST_SUITE_P(Medit, Malformed, ::testing::ValuesIn(kMedit));

const BadCase kSol[] = {
    {"nan.sol", {"line 7", "SolAtVertices entry 2 of 3: non-finite value 'nan'"}},
    {"full_matrix.sol", {"line 5", "SolAtVertices field 1", "type 4 (full matrix)"}},
    {"unknown_type.sol", {"line 5", "SolAtVertices field 2: unknown solution type 7"}},
    {"truncated.sol", {"line 7", "unexpected end of file in SolAtVertices entry 2 of 3"}},
    {"no_solution.sol", {"no SolAtVertices block"}},
    {"nonplanar_tensor.sol",
     {"line 6", "SolAtVertices entry 1 of 1, field 1: 3D tensor with m13 = 0.5"}},
    {"huge_count.sol", {"line 5", "SolAtVertices: declared count 1000000000 needs at least"}},
};
INSTANTIATE_TEST_SUITE_P(Sol, Malformed, ::testing::ValuesIn(kSol));

const BadCase kGmsh[] = {
    {"version22.msh", {"line 2", "MSH version 2.2 is not supported (only 4.1 is read)"}},
    {"binary.msh", {"line 2", "binary MSH files are not supported"}},
    {"unknown_node_tag.msh", {"line 17", "$Elements block 1, element 1: unknown node tag 99"}},
    {"node_count_mismatch.msh",
     {"line 12", "$Nodes: the header declares 4 nodes but the blocks hold 3"}},
    {"unsupported_element.msh", {"line 16", "element type 9 (6-node triangle) is not supported"}},
    {"truncated_nodes.msh", {"line 11", "unexpected end of file in $Nodes block 1, node 3"}},
    {"partial_node_data.msh", {"line 22", "$NodeData 'u': values for 2 nodes, the mesh has 3"}},
    {"nonplanar.msh", {"line 10", "$Nodes block 1, node 2: z = 0.25"}},
    {"duplicate_node_tag.msh", {"line 8", "$Nodes block 1: duplicate node tag 1"}},
    {"nan_node_data.msh", {"line 24", "$NodeData 'u', node 2: non-finite value 'nan'"}},
    {"garbage.msh", {"line 1", "not a Gmsh MSH file: expected $MeshFormat"}},
    {"huge_count.msh", {"line 5", "$Nodes header: declared count 900000000 cannot fit"}},
    {"element_count_mismatch.msh",
     {"line 17", "$Elements: the header declares 2 elements but the blocks hold 1"}},
    {"unknown_entity.msh", {"line 20", "$Elements block 1: unknown surface entity 5"}},
};
INSTANTIATE_TEST_SUITE_P(Gmsh, Malformed, ::testing::ValuesIn(kGmsh));

TEST(MalformedSol, NonPositiveDefiniteTensorsAreNotJudged) {
  testing::TempDir dir;
  testing::write_bytes(dir.path("neg.sol"),
                       "MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n2\n1 3\n"
                       "-1 0 -1\n1 5 1\nEnd\n");
  auto s = read_sol(dir.path("neg.sol"), 2);
  ASSERT_TRUE(s) << s.status().to_string();
  EXPECT_EQ(s->fields[0].values, (std::vector<double>{-1, 0, -1, 1, 5, 1}));
}

}  // namespace
}  // namespace amesh::io
