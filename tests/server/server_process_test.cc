// A spawned amesh-server process: flags and environment variables, real requests, errors,
// SIGTERM drain with a request in flight, exit codes.
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <thread>

#include <grpcpp/create_channel.h>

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

std::string http_get(int port, const std::string& path) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    close(fd);
    return {};
  }
  const std::string req = "GET " + path + " HTTP/1.0\r\nHost: localhost\r\n\r\n";
  std::string out;
  if (write(fd, req.data(), req.size()) >= 0) {
    char buf[4096];
    for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;)
      out.append(buf, static_cast<std::size_t>(n));
  }
  close(fd);
  return out;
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
                      {"AMESH_UPLOAD_IDLE_TIMEOUT", "12.5"},
                      {"AMESH_MAX_CALL_DURATION", "120"},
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
  EXPECT_EQ(ev["upload_idle_timeout_ms"], 12500);
  EXPECT_EQ(ev["max_call_duration_ms"], 120000);
  EXPECT_EQ(ev["download_stall_timeout_ms"], 60000);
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

TEST_F(ServerProcess, QuietUploadsDoNotHoldSigterm) {
  // Six uploads that send a header and go quiet fill 2 workers + 4 queue slots; SIGTERM's
  // drain is over once the idle timeout has ended them, long before the grace period.
  testing::Process p({AMESH_SERVER_BIN, "--listen", "127.0.0.1:0", "--log-format", "json",
                      "--max-concurrent", "2", "--queue", "4", "--grace-seconds", "60",
                      "--upload-idle-timeout", "0.3", "--metrics-listen", "127.0.0.1:0"});
  ASSERT_TRUE(p.started());
  ASSERT_TRUE(p.wait_for_output("\"listening\"", 10000)) << p.output();
  const nlohmann::json ev = listening_event(p.output());
  ASSERT_TRUE(ev.is_object()) << p.output();
  EXPECT_EQ(ev["upload_idle_timeout_ms"], 300);
  auto ch = grpc::CreateChannel("127.0.0.1:" + std::to_string(ev["port"].get<int>()),
                                grpc::InsecureChannelCredentials());
  auto stub = v1::MeshAdapter::NewStub(ch);
  std::vector<std::unique_ptr<grpc::ClientContext>> ctxs;
  std::vector<std::unique_ptr<grpc::ClientReaderWriter<v1::AdaptRequest, v1::AdaptEvent>>> streams;
  v1::AdaptRequest header;
  client::for_each_request(testing::square_job(), [&](const v1::AdaptRequest& m) {
    header = m;
    return false;
  });
  for (int i = 0; i < 6; ++i) {
    ctxs.push_back(std::make_unique<grpc::ClientContext>());
    streams.push_back(stub->Adapt(ctxs.back().get()));
    ASSERT_TRUE(streams.back()->Write(header));
  }
  // The server has admitted all six (a client Write may complete before the server sees it).
  const int metrics_port = ev["metrics_port"].get<int>();
  bool admitted = false;
  for (int i = 0; i < 200 && !admitted; ++i) {
    admitted =
        http_get(metrics_port, "/metrics").find("amesh_requests_in_flight 6") != std::string::npos;
    if (!admitted) std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(admitted) << http_get(metrics_port, "/metrics");
  const auto t0 = std::chrono::steady_clock::now();
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait(10000), 0) << p.output();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 5.0);
  EXPECT_THAT(p.output(), HasSubstr("--upload-idle-timeout"));
  for (auto& st : streams) st->Finish();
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
