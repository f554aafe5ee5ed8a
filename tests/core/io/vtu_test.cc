// VTK .vtu output: counts, cell types, point and cell data, parsed back from the XML text.
#include <regex>

#include "io_test_util.h"

namespace amesh::io {
namespace {

using testing::read_bytes;
using testing::sample_mesh;
using testing::TempDir;

// The whitespace-separated values of the DataArray named `name`.
std::vector<std::string> data_array(const std::string& xml, const std::string& name) {
  const std::string open = "Name=\"" + name + "\"";
  const std::size_t at = xml.find(open);
  if (at == std::string::npos) return {};
  const std::size_t start = xml.find('>', at) + 1;
  const std::size_t end = xml.find("</DataArray>", start);
  std::vector<std::string> values;
  std::istringstream in(xml.substr(start, end - start));
  for (std::string v; in >> v;) values.push_back(v);
  return values;
}

TEST(Vtu, WritesPointsCellsTypesAndData) {
  TempDir dir;
  const Mesh m = sample_mesh();
  std::vector<Field> point_fields = {{"u", FieldType::kScalar, std::vector<double>(9, 0.5)},
                                     {"M", FieldType::kTensor, std::vector<double>(27, 2.0)}};
  WriteOptions o;
  o.cell_fields = {{"quality_metric", FieldType::kScalar, {0.1, 0.2, 0.3, 0.4, 0.5, 0.6}}};
  ASSERT_TRUE(write_mesh(m, dir.path("m.vtu"), point_fields, o).ok());
  const std::string xml = read_bytes(dir.path("m.vtu"));
  EXPECT_THAT(xml, ::testing::HasSubstr("<VTKFile type=\"UnstructuredGrid\""));
  EXPECT_THAT(xml, ::testing::HasSubstr("NumberOfPoints=\"9\" NumberOfCells=\"6\""));
  EXPECT_EQ(data_array(xml, "Points").size(), 27u);
  EXPECT_EQ(data_array(xml, "types"),
            (std::vector<std::string>{"5", "5", "5", "5", "9", "9"}));  // triangles, then quads
  EXPECT_EQ(data_array(xml, "offsets"),
            (std::vector<std::string>{"3", "6", "9", "12", "16", "20"}));
  const auto conn = data_array(xml, "connectivity");
  ASSERT_EQ(conn.size(), 20u);
  EXPECT_EQ((std::vector<std::string>(conn.begin(), conn.begin() + 3)),
            (std::vector<std::string>{"1", "2", "5"}));  // 0-based
  EXPECT_EQ((std::vector<std::string>(conn.end() - 4, conn.end())),
            (std::vector<std::string>{"4", "5", "8", "7"}));
  EXPECT_EQ(data_array(xml, "ref"), (std::vector<std::string>{"1", "1", "2", "2", "3", "4"}));
  EXPECT_EQ(data_array(xml, "quality_metric"),
            (std::vector<std::string>{"0.1", "0.2", "0.3", "0.4", "0.5", "0.6"}));
  EXPECT_EQ(data_array(xml, "u").size(), 9u);
  EXPECT_EQ(data_array(xml, "M").size(), 81u);  // 9 components per tensor
  EXPECT_EQ(data_array(xml, "vertex_ref").size(), 9u);
  // Well-formed enough: every opened DataArray is closed.
  std::regex open("<DataArray "), close("</DataArray>");
  auto count = [&](const std::regex& r) {
    return std::distance(std::sregex_iterator(xml.begin(), xml.end(), r), std::sregex_iterator());
  };
  EXPECT_EQ(count(open), count(close));
  EXPECT_EQ(count(open), 9);
}

TEST(Vtu, CellFieldsMustHaveOneValuePerCell) {
  TempDir dir;
  WriteOptions o;
  o.cell_fields = {{"q", FieldType::kScalar, {1, 2, 3, 4}}};  // 6 cells
  Status st = write_mesh(sample_mesh(), dir.path("m.vtu"), {}, o);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), ::testing::HasSubstr("6 cells (triangles then quads)"));
}

TEST(Vtu, EscapesFieldNames) {
  TempDir dir;
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {0, 1}};
  m.tri = {{0, 1, 2}};
  ASSERT_TRUE(
      write_mesh(m, dir.path("m.vtu"), {{"a<b&\"c\"", FieldType::kScalar, {1, 2, 3}}}).ok());
  EXPECT_THAT(read_bytes(dir.path("m.vtu")),
              ::testing::HasSubstr("Name=\"a&lt;b&amp;&quot;c&quot;\""));
}

}  // namespace
}  // namespace amesh::io
