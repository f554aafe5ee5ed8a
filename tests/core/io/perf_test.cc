// Throughput of the codecs on a structured triangle mesh. The default size keeps the suite
// fast; AMESH_IO_PERF_VERTICES=1000000 measures the 1M-vertex case. The bound only catches
// order-of-magnitude regressions (a minute instead of a second for 1M vertices).
#include <chrono>
#include <cmath>
#include <cstdlib>

#include "io_test_util.h"

namespace amesh::io {
namespace {

using testing::TempDir;

Mesh grid(int n) {
  Mesh m;
  m.xy.reserve(static_cast<std::size_t>(n) * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      m.xy.push_back({std::sin(0.001 * i) + i / (n - 1.0), j / (n - 1.0) + 1e-7 * i});
    }
  }
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      const Index a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      m.tri.push_back({a, b, c});
      m.tri.push_back({a, c, d});
    }
  }
  m.tri_ref.assign(m.tri.size(), 1);
  m.vertex_ref.assign(m.xy.size(), 0);
  return m;
}

TEST(IoPerf, WriteAndReadScaleLinearly) {
  int n = 200;
  if (const char* env = std::getenv("AMESH_IO_PERF_VERTICES")) {
    n = std::max(2, static_cast<int>(std::sqrt(std::atof(env))));
  }
  const Mesh m = grid(n);
  std::vector<Field> fields = {{"metric", FieldType::kTensor, {}}};
  fields[0].values.reserve(m.xy.size() * 3);
  for (const Vec2& p : m.xy)
    fields[0].values.insert(fields[0].values.end(), {1 + p.x, 0.1, 2 + p.y});
  TempDir dir;
  for (const char* ext : {"mesh", "meshb", "msh"}) {
    const std::string path = dir.path(std::string("g.") + ext);
    auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(write_mesh(m, path, fields).ok());
    auto t1 = std::chrono::steady_clock::now();
    auto back = read_mesh_with_fields(path);
    auto t2 = std::chrono::steady_clock::now();
    ASSERT_TRUE(back) << back.status().to_string();
    ASSERT_EQ(back->mesh.num_vertices(), m.num_vertices());
    ASSERT_EQ(back->mesh.tri, m.tri);
    ASSERT_EQ(back->mesh.xy.back(), m.xy.back());
    const double w = std::chrono::duration<double>(t1 - t0).count();
    const double r = std::chrono::duration<double>(t2 - t1).count();
    std::printf(
        "[ io perf ] .%-5s %8d vertices %8zu triangles: write %.3f s, read %.3f s, %zu MB\n", ext,
        m.num_vertices(), m.tri.size(), w, r,
        static_cast<std::size_t>(std::filesystem::file_size(path) >> 20));
    EXPECT_LT((w + r) / m.num_vertices(), 20e-6) << ext;
  }
  const std::string sol = dir.path("g.solb");
  Solution s{m.num_vertices(), fields};
  auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(write_sol(s, sol).ok());
  auto back = read_sol(sol, m.num_vertices());
  auto t1 = std::chrono::steady_clock::now();
  ASSERT_TRUE(back) << back.status().to_string();
  EXPECT_EQ(back->fields[0].values, fields[0].values);
  std::printf("[ io perf ] .solb write+read %.3f s\n",
              std::chrono::duration<double>(t1 - t0).count());
}

}  // namespace
}  // namespace amesh::io
