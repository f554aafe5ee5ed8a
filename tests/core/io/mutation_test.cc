// Robustness: thousands of randomly damaged copies of valid files (bytes flipped, digits
// changed, cut short) go through every reader. Each must answer OK or PARSE_ERROR, never crash,
// hang or throw. Deterministic (fixed seed).
#include <random>

#include "io_test_util.h"

namespace amesh::io {
namespace {

using testing::data_path;
using testing::read_bytes;
using testing::sample_mesh;
using testing::TempDir;
using testing::write_bytes;

std::string mutate(const std::string& good, std::mt19937& rng) {
  std::string s = good;
  std::uniform_int_distribution<std::size_t> pos(0, s.size() - 1);
  const int kind = static_cast<int>(rng() % 4);
  const int n = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < n; ++k) {
    const std::size_t at = pos(rng);
    switch (kind) {
      case 0:
        s[at] = static_cast<char>(rng() & 0xff);  // any byte
        break;
      case 1:
        s[at] = "0123456789-+.e \n"[rng() % 16];  // plausible text damage
        break;
      case 2:
        s[at] = static_cast<char>(s[at] ^ (1 << (rng() % 8)));  // one bit
        break;
      default:
        s.resize(at);  // cut short
        return s;
    }
  }
  return s;
}

TEST(IoMutation, DamagedFilesNeverCrashTheReaders) {
  TempDir dir;
  const Mesh m = sample_mesh();
  Solution sol{m.num_vertices(),
               {{"m", FieldType::kTensor, std::vector<double>(27, 0.5)},
                {"s", FieldType::kScalar, std::vector<double>(9, 2.0)}}};
  ASSERT_TRUE(write_mesh(m, dir.path("a.mesh")).ok());
  ASSERT_TRUE(write_mesh(m, dir.path("a.meshb")).ok());
  WriteOptions v3;
  v3.meshb_version = 3;
  ASSERT_TRUE(write_mesh(m, dir.path("b.meshb"), {}, v3).ok());
  ASSERT_TRUE(write_mesh(m, dir.path("a.msh"), sol.fields).ok());
  ASSERT_TRUE(write_sol(sol, dir.path("a.sol")).ok());
  ASSERT_TRUE(write_sol(sol, dir.path("a.solb")).ok());
  const std::vector<std::string> sources = {dir.path("a.mesh"),
                                            dir.path("a.meshb"),
                                            dir.path("b.meshb"),
                                            dir.path("a.msh"),
                                            dir.path("a.sol"),
                                            dir.path("a.solb"),
                                            data_path("gmsh_square.msh"),
                                            data_path("medit_skip.mesh"),
                                            data_path("mmg2d_square.sol")};
  std::mt19937 rng(12345);
  int ok = 0, parse_errors = 0;
  for (const std::string& src : sources) {
    const std::string good = read_bytes(src);
    ASSERT_FALSE(good.empty()) << src;
    const std::string ext = src.substr(src.find_last_of('.'));
    const std::string bad = dir.path("bad" + ext);
    for (int trial = 0; trial < 400; ++trial) {
      write_bytes(bad, mutate(good, rng));
      const bool is_sol = ext == ".sol" || ext == ".solb";
      Status st = is_sol ? read_sol(bad).status() : read_mesh_with_fields(bad).status();
      if (st.ok()) {
        ++ok;
      } else {
        ASSERT_EQ(st.code(), StatusCode::kParseError) << src << ": " << st.to_string();
        ASSERT_THAT(st.message(), ::testing::AnyOf(::testing::HasSubstr(": line "),
                                                   ::testing::HasSubstr(": byte offset "),
                                                   ::testing::HasSubstr("no SolAtVertices")))
            << st.to_string();
        ++parse_errors;
      }
    }
  }
  EXPECT_GT(parse_errors, 1000);  // most damage is detected
  EXPECT_GT(ok, 0);               // some damage is harmless (a changed digit)
}

}  // namespace
}  // namespace amesh::io
