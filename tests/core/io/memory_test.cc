// Reading from memory (read_mesh_with_fields_from_memory, read_sol_from_memory): the same
// answers as the path readers on the same bytes, the format picked by the name's extension.
#include "io_test_util.h"

namespace amesh::io {
namespace {

using testing::expect_same_mesh;
using testing::read_bytes;
using testing::sample_mesh;
using testing::TempDir;

TEST(IoMemory, EveryMeshFormatReadsAsFromItsFile) {
  TempDir dir;
  const Mesh m = sample_mesh();
  const std::vector<Field> fields = {{"s", FieldType::kScalar, std::vector<double>(9, 2.0)}};
  for (const char* name : {"m.mesh", "m.meshb", "m.msh"}) {
    const std::string path = dir.path(name);
    ASSERT_TRUE(
        write_mesh(m, path, std::string(name) == "m.msh" ? fields : std::vector<Field>{}).ok());
    auto from_file = read_mesh_with_fields(path);
    auto from_memory = read_mesh_with_fields_from_memory(read_bytes(path), name);
    ASSERT_TRUE(from_file) << from_file.status().to_string();
    ASSERT_TRUE(from_memory) << from_memory.status().to_string();
    expect_same_mesh(from_file->mesh, from_memory->mesh);
    ASSERT_EQ(from_file->fields.size(), from_memory->fields.size()) << name;
    for (std::size_t i = 0; i < from_file->fields.size(); ++i)
      EXPECT_EQ(from_file->fields[i].values, from_memory->fields[i].values) << name;
  }
}

TEST(IoMemory, SolutionsReadAsFromTheirFiles) {
  TempDir dir;
  const Solution sol{3, {{"m", FieldType::kTensor, {1, 0, 1, 2, 0.5, 2, 4, 0, 1}}}};
  for (const char* name : {"s.sol", "s.solb"}) {
    ASSERT_TRUE(write_sol(sol, dir.path(name)).ok());
    auto back = read_sol_from_memory(read_bytes(dir.path(name)), name, 3);
    ASSERT_TRUE(back) << back.status().to_string();
    ASSERT_EQ(back->fields.size(), 1u);
    EXPECT_EQ(back->fields[0].values, sol.fields[0].values) << name;
    EXPECT_EQ(read_sol_from_memory(read_bytes(dir.path(name)), name, 4).status().code(),
              StatusCode::kParseError)
        << name;
  }
}

TEST(IoMemory, TheNameDecidesTheFormat) {
  EXPECT_EQ(read_mesh_with_fields_from_memory("", "m.vtu").status().code(),
            StatusCode::kUnimplemented);
  EXPECT_EQ(read_mesh_with_fields_from_memory("", "m.sol").status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(read_mesh_with_fields_from_memory("", "m").status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(read_sol_from_memory("", "m.mesh").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(read_mesh_with_fields_from_memory("garbage", "m.mesh").status().code(),
            StatusCode::kParseError);
}

}  // namespace
}  // namespace amesh::io
