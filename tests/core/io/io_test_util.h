// File: tests/core/io/io_test_util.h
//
// Shared helpers of the io tests: fixture paths, a per-test temporary directory, whole-file
// read/write, a small mixed mesh that uses every Mesh array, and mesh comparison.
//
//   TempDir dir;
//   ASSERT_TRUE(amesh::io::write_mesh(sample_mesh(), dir.path("m.mesh")).ok());
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "amesh/io/io.h"
#include "amesh/mesh/mesh.h"

namespace amesh::io::testing {

inline std::string data_path(const std::string& name) {
  return std::string(AMESH_TEST_DATA_DIR) + "/io/" + name;
}

class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("amesh_io_") + (info ? info->name() : "x") + "_" +
                       std::to_string(::getpid()) + "_" + std::to_string(counter++);
    dir_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string path(const std::string& file) const { return (dir_ / file).string(); }

 private:
  std::filesystem::path dir_;
};

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// A 3x3-vertex grid on [0, 1] x [0, 0.3]: 2 quads, 4 triangles, 8 boundary edges with refs
// per side, 4 corners, required vertex and edges, coordinates that are not short decimals.
//
//   6 --- 7 --- 8      quad 1 = (4 5 8 7)  ref 4
//   | \ t3|  q1 |      t2 = (3 4 7), t3 = (3 7 6)  ref 2
//   3 --- 4 --- 5
//   | q0  | t1/t0      quad 0 = (0 1 4 3)  ref 3;  t0 = (1 2 5), t1 = (1 5 4)  ref 1
//   0 --- 1 --- 2
inline Mesh sample_mesh() {
  Mesh m;
  const double xs[3] = {0.0, 1.0 / 3.0, 1.0};
  const double ys[3] = {0.0, 0.1, 0.1 + 0.2};
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) m.xy.push_back({xs[i], ys[j]});
  }
  m.xy[3].x = 1e-300;
  m.xy[4] = {1.0 / 3.0 + 1e-9, 0.1 + 1.0 / 7.0 * 1e-3};
  m.vertex_ref = {1, 1, 2, 1, 0, 2, 3, 3, -7};
  m.tri = {{1, 2, 5}, {1, 5, 4}, {3, 4, 7}, {3, 7, 6}};
  m.tri_ref = {1, 1, 2, 2};
  m.quad = {{0, 1, 4, 3}, {4, 5, 8, 7}};
  m.quad_ref = {3, 4};
  m.edge = {{0, 1}, {1, 2}, {2, 5}, {5, 8}, {8, 7}, {7, 6}, {6, 3}, {3, 0}};
  m.edge_ref = {1, 1, 2, 2, 3, 3, 4, 4};
  m.corners = {0, 2, 8, 6};
  m.required_vertices = {4};
  m.required_edges = {0, 5};
  m.ridges = {2, 3, 7};
  return m;
}

struct CompareOptions {
  bool vertex_refs = true;
  bool required = true;
};

inline void expect_same_mesh(const Mesh& a, const Mesh& b, CompareOptions o = {}) {
  ASSERT_EQ(a.xy.size(), b.xy.size());
  for (std::size_t i = 0; i < a.xy.size(); ++i) {
    EXPECT_EQ(a.xy[i].x, b.xy[i].x) << "vertex " << i;  // bit-exact round trips
    EXPECT_EQ(a.xy[i].y, b.xy[i].y) << "vertex " << i;
  }
  if (o.vertex_refs) {
    EXPECT_EQ(a.vertex_ref, b.vertex_ref);
  }
  EXPECT_EQ(a.tri, b.tri);
  EXPECT_EQ(a.tri_ref, b.tri_ref);
  EXPECT_EQ(a.quad, b.quad);
  EXPECT_EQ(a.quad_ref, b.quad_ref);
  EXPECT_EQ(a.edge, b.edge);
  EXPECT_EQ(a.edge_ref, b.edge_ref);
  EXPECT_EQ(a.corners, b.corners);
  if (o.required) {
    EXPECT_EQ(a.required_vertices, b.required_vertices);
    EXPECT_EQ(a.required_edges, b.required_edges);
    EXPECT_EQ(a.ridges, b.ridges);
  }
}

// Expects a PARSE_ERROR whose message contains every piece of `parts`.
inline void expect_parse_error(const Status& st, const std::vector<std::string>& parts) {
  EXPECT_EQ(st.code(), StatusCode::kParseError) << st.to_string();
  for (const std::string& p : parts) {
    EXPECT_THAT(st.message(), ::testing::HasSubstr(p)) << st.to_string();
  }
}

}  // namespace amesh::io::testing
