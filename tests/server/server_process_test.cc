// A spawned amesh-server process: flags and environment variables, real requests, errors,
// SIGTERM drain with a request in flight, exit codes.
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <future>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/process.h"
#include "support/test_support.h"

namespace amesh::server {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

std::chrono::system_clock::time_point in(std::chrono::milliseconds d) {
  return std::chrono::system_clock::now() + d;
}

// The JSON "listening" event of the server's log.
nlohmann::json listening_event(const std::string& log) {
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("\"listening\"") == std::string::npos) continue;
    return nlohmann::json::parse(line, nullptr, false);
  }
  return {};
}

class ServerProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::make_temp_dir("amesh-proc-");
    std::ofstream(dir_ + "/token") << "proc-token\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
};

TEST_F(ServerProcess, ServesStopsOnSigtermAndExitsZero) {
  testing::Process p({AMESH_SERVER_BIN, "--listen", "127.0.0.1:0", "--log-format", "json",
                      "--grace-seconds", "20"},
                     {{"AMESH_MAX_VERTICES", "50000"},
                      {"AMESH_MAX_CONCURRENT", "1"},
                      {"AMESH_QUEUE", "3"},
                      {"AMESH_AUTH_TOKEN_FILE", dir_ + "/token"}});
  ASSERT_TRUE(p.started());
  ASSERT_TRUE(p.wait_for_output("\"listening\"", 10000)) << p.output();
  const nlohmann::json ev = listening_event(p.output());
  ASSERT_TRUE(ev.is_object()) << p.output();
  // The environment variables took effect.
  EXPECT_EQ(ev["max_vertices"], 50000);
  EXPECT_EQ(ev["workers"], 1);
  EXPECT_EQ(ev["queue"], 3);
  EXPECT_EQ(ev["auth"], true);
  const int port = ev["port"].get<int>();
  ASSERT_GT(port, 0);
  const std::string target = "127.0.0.1:" + std::to_string(port);
  client::ClientOptions co;
  co.bearer_token = "proc-token";
  client::Client c(target, co);

  auto ok = c.adapt(testing::square_job("uniform", {{"h", 0.1}}), {}, in(60s));
  ASSERT_TRUE(ok) << ok.error().to_string();
  EXPECT_GT(ok->mesh.num_vertices(), 80u);
  EXPECT_TRUE(ok->report.validity().ok());

  auto unauth = client::Client(target).adapt(testing::square_job(), {}, in(10s));
  ASSERT_FALSE(unauth);
  EXPECT_EQ(unauth.error().code, grpc::StatusCode::UNAUTHENTICATED);

  auto big = c.adapt(testing::grid_job(230, 0.1), {}, in(10s));  // 53361 vertices > 50000
  ASSERT_FALSE(big);
  EXPECT_EQ(big.error().code, grpc::StatusCode::RESOURCE_EXHAUSTED);

  client::Job bad = testing::square_job();
  bad.mesh.corners[1] = 99;
  auto invalid = c.adapt(bad, {}, in(10s));
  ASSERT_FALSE(invalid);
  EXPECT_EQ(invalid.error().code, grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(invalid.error().violations.at(0).field, "corners.vertices[1]");

  // SIGTERM with a request in flight: it still completes, then the process exits 0.
  std::promise<void> first_progress;
  std::atomic<bool> signalled{false};
  auto running = std::async(std::launch::async, [&] {
    return c.adapt(
        testing::square_job("chi", {}),
        [&](const v1::Progress&) {
          if (!signalled.exchange(true)) first_progress.set_value();
        },
        in(60s));
  });
  ASSERT_EQ(first_progress.get_future().wait_for(30s), std::future_status::ready);
  p.signal(SIGTERM);
  auto r = running.get();
  EXPECT_TRUE(r) << r.error().to_string();
  EXPECT_EQ(p.wait(20000), 0) << p.output();
  EXPECT_THAT(p.output(), HasSubstr("\"draining\""));
  EXPECT_THAT(p.output(), HasSubstr("\"stopped\""));
  EXPECT_THAT(p.output(), HasSubstr("\"outcome\":\"UNAUTHENTICATED\""));
}

TEST_F(ServerProcess, BadFlagsExitTwo) {
  testing::Process p({AMESH_SERVER_BIN, "--log-format", "xml"});
  ASSERT_TRUE(p.started());
  EXPECT_EQ(p.wait(10000), 2) << p.output();
  EXPECT_THAT(p.output(), HasSubstr("log-format"));
}

TEST_F(ServerProcess, UnbindableAddressExitsOne) {
  testing::Process p({AMESH_SERVER_BIN, "--listen", "256.1.1.1:1"});
  ASSERT_TRUE(p.started());
  EXPECT_EQ(p.wait(10000), 1) << p.output();
  EXPECT_THAT(p.output(), HasSubstr("cannot listen"));
}

TEST_F(ServerProcess, EmptyTokenFileIsRefused) {
  std::ofstream(dir_ + "/empty") << "\n";
  testing::Process p(
      {AMESH_SERVER_BIN, "--listen", "127.0.0.1:0", "--auth-token-file", dir_ + "/empty"});
  ASSERT_TRUE(p.started());
  EXPECT_EQ(p.wait(10000), 1) << p.output();
  EXPECT_THAT(p.output(), HasSubstr("empty"));
}

}  // namespace
}  // namespace amesh::server
