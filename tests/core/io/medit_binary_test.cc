// libMeshb .meshb / .solb: exact byte layout, round trips in versions 2, 3 and 4, byte-swapped
// files, the variants mmg writes, and corrupted files with the byte offset of the problem.
#include <cmath>
#include <cstring>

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

// Little- or big-endian byte builder for hand-made files.
struct Bytes {
  bool big = false;
  std::string s;
  void raw(const void* p, std::size_t n) {
    const char* c = static_cast<const char*>(p);
    if (big) {
      for (std::size_t i = n; i-- > 0;) s.push_back(c[i]);
    } else {
      s.append(c, n);
    }
  }
  Bytes& i32(std::int32_t v) { return raw(&v, 4), *this; }
  Bytes& i64(std::int64_t v) { return raw(&v, 8), *this; }
  Bytes& f64(double v) { return raw(&v, 8), *this; }
};

std::int32_t get_i32(const std::string& s, std::size_t at) {
  std::int32_t v;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}
void set_i32(std::string& s, std::size_t at, std::int32_t v) { std::memcpy(&s[at], &v, 4); }
void set_f64(std::string& s, std::size_t at, double v) { std::memcpy(&s[at], &v, 8); }

Mesh tiny_mesh() {
  Mesh m;
  m.xy = {{0, 0}, {1, 0}, {0, 1}};
  m.vertex_ref = {5, 6, 7};
  m.tri = {{0, 1, 2}};
  m.tri_ref = {3};
  return m;
}

TEST(MeditBinary, Version2LayoutMatchesLibMeshb) {
  TempDir dir;
  ASSERT_TRUE(write_mesh(tiny_mesh(), dir.path("t.meshb")).ok());
  Bytes e;
  e.i32(1).i32(2);          // code word, version
  e.i32(3).i32(20).i32(2);  // Dimension, next at 20, dim 2
  e.i32(4).i32(92).i32(3);  // Vertices, next at 28 + 4 + 3 * 20 = 92, count 3
  e.f64(0).f64(0).i32(5).f64(1).f64(0).i32(6).f64(0).f64(1).i32(7);
  e.i32(6).i32(120).i32(1);       // Triangles, next at 100 + 4 + 16 = 120, count 1
  e.i32(1).i32(2).i32(3).i32(3);  // 1-based vertices, ref
  e.i32(54).i32(0);               // End
  EXPECT_EQ(read_bytes(dir.path("t.meshb")), e.s);
}

TEST(MeditBinary, Version3UsesEightBytePositions) {
  TempDir dir;
  WriteOptions o;
  o.meshb_version = 3;
  ASSERT_TRUE(write_mesh(tiny_mesh(), dir.path("t.meshb"), {}, o).ok());
  Bytes e;
  e.i32(1).i32(3);
  e.i32(3).i64(24).i32(2);
  e.i32(4).i64(100).i32(3);  // 36 + 4 + 60
  e.f64(0).f64(0).i32(5).f64(1).f64(0).i32(6).f64(0).f64(1).i32(7);
  e.i32(6).i64(132).i32(1);  // 112 + 4 + 16
  e.i32(1).i32(2).i32(3).i32(3);
  e.i32(54).i64(0);
  EXPECT_EQ(read_bytes(dir.path("t.meshb")), e.s);
}

class MeditBinaryVersions : public ::testing::TestWithParam<int> {};

TEST_P(MeditBinaryVersions, RoundTripKeepsEveryArrayExactly) {
  TempDir dir;
  WriteOptions o;
  o.meshb_version = GetParam();
  const Mesh m = sample_mesh();
  ASSERT_TRUE(write_mesh(m, dir.path("m.meshb"), {}, o).ok());
  auto back = read_mesh(dir.path("m.meshb"));
  ASSERT_TRUE(back) << back.status().to_string();
  expect_same_mesh(m, *back);
}

TEST_P(MeditBinaryVersions, SolRoundTripScalarVectorTensor) {
  TempDir dir;
  WriteOptions o;
  o.meshb_version = GetParam();
  Solution s;
  s.num_vertices = 2;
  s.fields = {{"", FieldType::kScalar, {0.1, -1e300}},
              {"", FieldType::kTensor, {4, -1, 0.25, 1, 0, 1}},
              {"", FieldType::kVector, {1, 2, 3, 4}}};
  ASSERT_TRUE(write_sol(s, dir.path("s.solb"), o).ok());
  auto back = read_sol(dir.path("s.solb"), 2);
  ASSERT_TRUE(back) << back.status().to_string();
  ASSERT_EQ(back->fields.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(back->fields[k].type, s.fields[k].type);
    EXPECT_EQ(back->fields[k].values, s.fields[k].values);
  }
}

INSTANTIATE_TEST_SUITE_P(Versions, MeditBinaryVersions, ::testing::Values(2, 3, 4));

TEST(MeditBinary, SolbLayoutHasCountTypesAndValues) {
  TempDir dir;
  Solution s;
  s.num_vertices = 1;
  s.fields = {{"", FieldType::kScalar, {2.0}}, {"", FieldType::kTensor, {1, 0, 3}}};
  ASSERT_TRUE(write_sol(s, dir.path("s.solb")).ok());
  Bytes e;
  e.i32(1).i32(2).i32(3).i32(20).i32(2);
  e.i32(62).i32(28 + 4 + 4 + 8 + 32).i32(1).i32(2).i32(1).i32(3);  // count, 2 types: 1 3
  e.f64(2).f64(1).f64(0).f64(3);
  e.i32(54).i32(0);
  EXPECT_EQ(read_bytes(dir.path("s.solb")), e.s);
}

TEST(MeditBinary, AsciiAndBinaryOfTheMmgFixtureAgree) {
  TempDir dir;
  auto a = read_mesh(data_path("mmg2d_square.mesh"));
  ASSERT_TRUE(a) << a.status().to_string();
  ASSERT_TRUE(write_mesh(*a, dir.path("b.meshb")).ok());
  auto b = read_mesh(dir.path("b.meshb"));
  ASSERT_TRUE(b) << b.status().to_string();
  expect_same_mesh(*a, *b);
  auto sa = read_sol(data_path("mmg2d_square.sol"));
  ASSERT_TRUE(sa);
  ASSERT_TRUE(write_sol(*sa, dir.path("b.solb")).ok());
  auto sb = read_sol(dir.path("b.solb"), 5);
  ASSERT_TRUE(sb) << sb.status().to_string();
  EXPECT_EQ(sb->fields[0].values, sa->fields[0].values);
}

TEST(MeditBinary, ReadsByteSwappedFiles) {
  TempDir dir;
  Bytes e;
  e.big = true;
  e.i32(1).i32(2).i32(3).i32(20).i32(2);
  e.i32(4).i32(92).i32(3);
  e.f64(0.5).f64(0).i32(1).f64(1).f64(0.25).i32(2).f64(0).f64(1).i32(3);
  e.i32(6).i32(120).i32(1).i32(1).i32(2).i32(3).i32(-4);
  e.i32(54).i32(0);
  write_bytes(dir.path("be.meshb"), e.s);
  auto m = read_mesh(dir.path("be.meshb"));
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_EQ(m->xy, (std::vector<Vec2>{{0.5, 0}, {1, 0.25}, {0, 1}}));
  EXPECT_EQ(m->vertex_ref, (std::vector<std::int32_t>{1, 2, 3}));
  EXPECT_EQ(m->tri, (std::vector<std::array<Index, 3>>{{0, 1, 2}}));
  EXPECT_EQ(m->tri_ref, (std::vector<std::int32_t>{-4}));
}

TEST(MeditBinary, ReadsWhatMmgWritesAndSkipsUnknownKeywords) {
  // mmg2d: End carries the end-of-file position; its .solb End has no position at all.
  // A keyword amesh does not store (RequiredTriangles, 17) and a made-up one (99) are jumped
  // over.
  TempDir dir;
  Bytes e;
  e.i32(1).i32(2).i32(3).i32(20).i32(2);
  e.i32(4).i32(72).i32(2).f64(0).f64(0).i32(0).f64(1).f64(0).i32(0);  // 28 + 4 + 40
  e.i32(17).i32(92).i32(2).i32(1).i32(2);                             // RequiredTriangles
  e.i32(99).i32(108).i32(12345).i32(0);                               // unknown
  e.i32(5).i32(132).i32(1).i32(1).i32(2).i32(8);                      // Edges
  e.i32(54).i32(140);
  write_bytes(dir.path("mmg.meshb"), e.s);
  auto m = read_mesh(dir.path("mmg.meshb"));
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_EQ(m->num_vertices(), 2);
  EXPECT_EQ(m->edge, (std::vector<std::array<Index, 2>>{{0, 1}}));
  EXPECT_EQ(m->edge_ref, (std::vector<std::int32_t>{8}));

  Bytes s;
  s.i32(1).i32(2).i32(3).i32(20).i32(2);
  s.i32(62).i32(48).i32(1).i32(1).i32(1).f64(42);
  s.i32(54);
  write_bytes(dir.path("mmg.solb"), s.s);
  auto sol = read_sol(dir.path("mmg.solb"), 1);
  ASSERT_TRUE(sol) << sol.status().to_string();
  EXPECT_EQ(sol->fields[0].values, (std::vector<double>{42}));
}

TEST(MeditBinary, RidgesAreReadAsWrittenByLibMeshbAndBadOnesNamed) {
  // Vertices (2), Edges (1), Ridges (code 14): count, then 1-based edge indices.
  TempDir dir;
  auto file = [](std::int32_t count, std::int32_t ridge) {
    Bytes e;
    e.i32(1).i32(2).i32(3).i32(20).i32(2);
    e.i32(4).i32(72).i32(2).f64(0).f64(0).i32(0).f64(1).f64(0).i32(0);
    e.i32(5).i32(96).i32(1).i32(1).i32(2).i32(8);
    e.i32(14).i32(112).i32(count).i32(ridge);
    e.i32(54).i32(0);
    return e.s;
  };
  write_bytes(dir.path("r.meshb"), file(1, 1));
  auto m = read_mesh(dir.path("r.meshb"));
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_EQ(m->ridges, (std::vector<Index>{0}));

  write_bytes(dir.path("r.meshb"), file(1, 2));
  expect_parse_error(
      read_mesh(dir.path("r.meshb")).status(),
      {"r.meshb", "byte offset 108", "Ridges entry 1: edge index 2 out of range [1, 1]"});
  write_bytes(dir.path("r.meshb"), file(5, 1));
  expect_parse_error(read_mesh(dir.path("r.meshb")).status(),
                     {"r.meshb", "byte offset 104", "Ridges: declared count 5 of 4-byte entries",
                      "only 4 remain in the block"});
}

TEST(MeditBinary, ReadsVersion1SinglePrecision) {
  TempDir dir;
  Bytes e;
  e.i32(1).i32(1).i32(3).i32(20).i32(2);
  const float x = 0.5f, y = 0.25f;
  e.i32(4).i32(44).i32(1);
  e.raw(&x, 4);
  e.raw(&y, 4);
  e.i32(9);
  e.i32(54).i32(0);
  write_bytes(dir.path("v1.meshb"), e.s);
  auto m = read_mesh(dir.path("v1.meshb"));
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_EQ(m->xy, (std::vector<Vec2>{{0.5, 0.25}}));
  EXPECT_EQ(m->vertex_ref, (std::vector<std::int32_t>{9}));
}

TEST(MeditBinary, RejectsVersionsItDoesNotWrite) {
  TempDir dir;
  WriteOptions o;
  o.meshb_version = 1;
  EXPECT_EQ(write_mesh(tiny_mesh(), dir.path("t.meshb"), {}, o).code(),
            StatusCode::kInvalidArgument);
  o.meshb_version = 5;
  EXPECT_EQ(write_mesh(tiny_mesh(), dir.path("t.meshb"), {}, o).code(),
            StatusCode::kInvalidArgument);
}

// Corrupted files: each names the byte offset of the problem.
class MeditBinaryCorrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(write_mesh(tiny_mesh(), dir_.path("ok.meshb")).ok());
    good_ = read_bytes(dir_.path("ok.meshb"));
    ASSERT_EQ(good_.size(), 128u);
  }
  Status read_modified(const std::string& bytes) {
    write_bytes(dir_.path("bad.meshb"), bytes);
    return read_mesh(dir_.path("bad.meshb")).status();
  }
  TempDir dir_;
  std::string good_;
};

TEST_F(MeditBinaryCorrupt, Garbage) {
  std::string g =
      "\x7f"
      "ELF garbage that is not a mesh at all";
  expect_parse_error(read_modified(g),
                     {"bad.meshb", "byte offset 0", "not a libMeshb file", "code word 0x464c457f"});
  expect_parse_error(read_modified(""), {"byte offset 0", "too short"});
}

TEST_F(MeditBinaryCorrupt, WrongVersion) {
  std::string b = good_;
  set_i32(b, 4, 9);
  expect_parse_error(read_modified(b), {"byte offset 4", "unsupported libMeshb version 9"});
}

TEST_F(MeditBinaryCorrupt, Truncated) {
  expect_parse_error(read_modified(good_.substr(0, 60)),
                     {"byte offset 24", "next-keyword offset 92 is outside (20, 60]"});
  expect_parse_error(read_modified(good_.substr(0, 22)),
                     {"byte offset 20", "truncated keyword code"});
}

TEST_F(MeditBinaryCorrupt, HugeDeclaredCount) {
  std::string b = good_;
  set_i32(b, 28, 2000000000);  // the Vertices count
  expect_parse_error(read_modified(b),
                     {"byte offset 28", "Vertices: declared count 2000000000", "only 60 remain"});
  set_i32(b, 28, -3);
  expect_parse_error(read_modified(b), {"byte offset 28", "invalid count -3"});
}

TEST_F(MeditBinaryCorrupt, OutOfRangeAndZeroIndices) {
  std::string b = good_;
  set_i32(b, 108, 4);  // second vertex of the triangle
  expect_parse_error(read_modified(b), {"byte offset 108", "Triangles entry 1",
                                        "vertex index 4 out of range [1, 3]"});
  set_i32(b, 104, 0);
  expect_parse_error(read_modified(b),
                     {"byte offset 104", "vertex index 0 is invalid (Medit indices start at 1)"});
}

TEST_F(MeditBinaryCorrupt, NonFiniteCoordinateAndBadDimension) {
  std::string b = good_;
  set_f64(b, 52, std::nan(""));  // x of the second vertex
  expect_parse_error(read_modified(b), {"byte offset 52", "Vertices entry 2", "non-finite"});
  b = good_;
  set_i32(b, 16, 4);
  expect_parse_error(read_modified(b), {"byte offset 16", "Dimension 4 is not supported"});
  b = good_;
  set_i32(b, 8, 77);  // the Dimension keyword becomes an unknown one
  expect_parse_error(read_modified(b), {"byte offset 28", "Vertices before Dimension"});
}

TEST_F(MeditBinaryCorrupt, NextOffsetPointingBackwards) {
  std::string b = good_;
  set_i32(b, 96, 10);  // Triangles' next-keyword offset
  expect_parse_error(read_modified(b), {"byte offset 96", "next-keyword offset 10"});
  EXPECT_EQ(get_i32(good_, 92), 6);
}

TEST(MeditBinaryCorruptSol, NanValueAndBadType) {
  TempDir dir;
  Bytes e;
  e.i32(1).i32(2).i32(3).i32(20).i32(2);
  e.i32(62).i32(56).i32(2).i32(1).i32(1).f64(1).f64(std::nan(""));
  e.i32(54).i32(0);
  write_bytes(dir.path("nan.solb"), e.s);
  expect_parse_error(read_sol(dir.path("nan.solb")).status(),
                     {"byte offset 48", "SolAtVertices entry 2, field 1: non-finite value"});
  Bytes t;
  t.i32(1).i32(2).i32(3).i32(20).i32(2);
  t.i32(62).i32(48).i32(1).i32(1).i32(4).f64(1);
  write_bytes(dir.path("mat.solb"), t.s);
  expect_parse_error(read_sol(dir.path("mat.solb")).status(), {"byte offset 36", "full matrix"});
  Bytes h;
  h.i32(1).i32(2).i32(3).i32(20).i32(2);
  h.i32(62).i32(0).i32(1000000000).i32(1).i32(3).f64(1);
  write_bytes(dir.path("huge.solb"), h.s);
  expect_parse_error(read_sol(dir.path("huge.solb")).status(),
                     {"byte offset 40", "declared count 1000000000", "only 8 remain"});
}

}  // namespace
}  // namespace amesh::io
