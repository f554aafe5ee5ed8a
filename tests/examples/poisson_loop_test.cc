// amesh_poisson_loop end to end: a spawned amesh-server, the example binary run against it for
// three adaptations (complexity 500 -> 1000 -> 2000 from a 10 x 10 grid), and its CSV: the L2 and
// H1 errors fall at every iteration and the vertex counts follow the complexities.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "amesh/client/loop.h"
#include "poisson/fem.h"
#include "support/process.h"
#include "support/test_support.h"

namespace amesh::examples {
namespace {

struct CsvRow {
  std::string kind;
  int iteration = 0;
  double vertices = 0, complexity = 0, l2 = 0, h1 = 0;
};

std::vector<CsvRow> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<CsvRow> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (cells.size() < 7) continue;
    rows.push_back({cells[0], std::stoi(cells[1]), std::stod(cells[2]), std::stod(cells[4]),
                    std::stod(cells[5]), std::stod(cells[6])});
  }
  return rows;
}

// The port of the server's JSON "listening" event, or -1.
int listening_port(const std::string& log) {
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("\"listening\"") == std::string::npos) continue;
    const auto ev = nlohmann::json::parse(line, nullptr, false);
    if (ev.is_object() && ev.contains("port")) return ev["port"].get<int>();
  }
  return -1;
}

class PoissonLoop : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::make_temp_dir("amesh-poisson-");
    server_ = std::make_unique<testing::Process>(std::vector<std::string>{
        AMESH_SERVER_BIN, "--listen", "127.0.0.1:0", "--log-format", "json"});
    ASSERT_TRUE(server_->started());
    ASSERT_TRUE(server_->wait_for_output("\"listening\"", 15000)) << server_->output();
    port_ = listening_port(server_->output());
    ASSERT_GT(port_, 0) << server_->output();
  }
  void TearDown() override {
    server_.reset();
    std::filesystem::remove_all(dir_);
  }
  std::string target() const { return "127.0.0.1:" + std::to_string(port_); }

  std::string dir_;
  std::unique_ptr<testing::Process> server_;
  int port_ = -1;
};

TEST_F(PoissonLoop, ExampleBinaryErrorFallsAtEachIteration) {
  const std::string csv = dir_ + "/convergence.csv", mesh = dir_ + "/final.txt";
  testing::Process run({AMESH_POISSON_LOOP_BIN, "--server", target(), "--iterations", "4",
                        "--start-cells", "10", "--complexity", "500", "--factor", "2", "--csv", csv,
                        "--mesh-out", mesh});
  ASSERT_TRUE(run.started());
  ASSERT_EQ(run.wait(180000), 0) << run.output() << "\nserver:\n" << server_->output();
  const std::vector<CsvRow> rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].vertices, 121);  // the 10 x 10 start grid
  for (std::size_t k = 1; k < rows.size(); ++k) {
    SCOPED_TRACE("iteration " + std::to_string(k));
    EXPECT_EQ(rows[k].kind, "adapted");
    EXPECT_DOUBLE_EQ(rows[k].complexity, 500.0 * std::pow(2.0, static_cast<double>(k - 1)));
    // The vertex count follows the complexity (within a factor 2 either way).
    EXPECT_GT(rows[k].vertices, 0.5 * rows[k].complexity);
    EXPECT_LT(rows[k].vertices, 2.0 * rows[k].complexity);
    EXPECT_LT(rows[k].l2, rows[k - 1].l2);
    EXPECT_LT(rows[k].h1, rows[k - 1].h1);
  }
  // The final mesh file: "nv nt" then the vertices with u_h.
  std::ifstream in(mesh);
  std::size_t nv = 0, nt = 0;
  in >> nv >> nt;
  EXPECT_EQ(static_cast<double>(nv), rows.back().vertices);
  EXPECT_GT(nt, nv);
}

// adapt_loop in process with the example's solver through the same server: the adapted meshes
// beat the uniform grid of the same size already at N ~ 1000.
TEST_F(PoissonLoop, AdaptedBeatsUniformAtTheSameSize) {
  auto client = client::Client(target());
  const TanhLayer problem;
  client::LoopOptions opt;
  opt.iterations = 3;
  opt.complexity = 500;
  opt.metric.set_hmin(1e-5);
  opt.metric.set_hmax(0.3);
  opt.adapt.set_gradation(1.5);
  opt.adapt.set_skip_report(true);
  std::vector<double> l2;
  auto solve = [&](const client::SolveInput& in) -> client::Result<client::SolveOutput> {
    PoissonSolution s = solve_poisson(*in.mesh, problem);
    if (!s.ok) return client::Error(grpc::StatusCode::INTERNAL, s.message);
    client::SolveOutput out;
    out.error_estimate = error_norms(*in.mesh, s.u, problem).l2;
    l2.push_back(out.error_estimate);
    out.fields.push_back({"u", std::move(s.u)});
    return out;
  };
  auto r = client::adapt_loop(client, client::structured_rectangle(10, 10), solve, opt);
  ASSERT_TRUE(r) << r.error().to_string();
  ASSERT_EQ(r->history.size(), 3u);
  const std::size_t n = r->history.back().vertices;
  const int cells = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n)))) - 1;
  const client::MeshData grid = client::structured_rectangle(cells, cells);
  const PoissonSolution su = solve_poisson(grid, problem);
  ASSERT_TRUE(su.ok);
  const double uniform = error_norms(grid, su.u, problem).l2;
  EXPECT_LT(l2.back() * 2.0, uniform) << "adapted N " << n << ": " << l2.back() << ", uniform N "
                                      << grid.num_vertices() << ": " << uniform;
}

}  // namespace
}  // namespace amesh::examples
