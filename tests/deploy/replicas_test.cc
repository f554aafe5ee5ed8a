// Replicas without Kubernetes: three amesh-server processes on loopback behind one client whose
// target lists the three addresses (round-robin). Every replica serves a share of the calls (its
// Prometheus counters say so); a replica killed (SIGKILL) with a call in flight loses no call
// when the client re-issues Adapt (ClientOptions::adapt_attempts); a draining replica (SIGTERM)
// is skipped by the channel's retry policy alone. The controls show which mechanism does what:
// without re-issue the killed call fails UNAVAILABLE, without the retry policy calls to the
// draining replica fail UNAVAILABLE.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <future>
#include <iostream>
#include <sstream>
#include <thread>
#include <vector>

#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/process.h"
#include "support/test_support.h"

namespace amesh {
namespace {

using namespace std::chrono_literals;

std::chrono::system_clock::time_point in(std::chrono::milliseconds d) {
  return std::chrono::system_clock::now() + d;
}

// GET http://127.0.0.1:port/metrics (HTTP/1.0, the body only; empty on failure).
std::string http_get_metrics(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return {};
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  timeval tv{2, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::string text;
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
    const std::string req = "GET /metrics HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
    if (send(fd, req.data(), req.size(), 0) == static_cast<ssize_t>(req.size())) {
      char buf[8192];
      for (ssize_t n; (n = recv(fd, buf, sizeof buf, 0)) > 0;) text.append(buf, n);
    }
  }
  close(fd);
  const auto body = text.find("\r\n\r\n");
  return body == std::string::npos ? std::string() : text.substr(body + 4);
}

// The value of the sample `name{labels...}` whose labels include every `want` pair; -1 if absent.
double sample(const std::string& metrics, const std::string& name,
              const std::vector<std::pair<std::string, std::string>>& want = {}) {
  std::istringstream lines(metrics);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(name, 0) != 0) continue;
    const std::string rest = line.substr(name.size());
    if (rest.empty() || (rest[0] != '{' && rest[0] != ' ')) continue;  // a longer name
    bool all = true;
    for (const auto& [k, v] : want) all = all && rest.find(k + "=\"" + v + "\"") != rest.npos;
    if (!all) continue;
    return std::stod(rest.substr(rest.rfind(' ') + 1));
  }
  return -1.0;
}

// One amesh-server child process with its gRPC and metrics ports.
struct Replica {
  std::unique_ptr<testing::Process> proc;
  int port = 0, metrics_port = 0;

  std::string address() const { return "127.0.0.1:" + std::to_string(port); }
  std::string metrics() const { return http_get_metrics(metrics_port); }
  double adapt_count(const std::string& outcome) const {
    return std::max(0.0, sample(metrics(), "amesh_requests_total",
                                {{"method", "Adapt"}, {"outcome", outcome}}));
  }
  double in_flight() const { return sample(metrics(), "amesh_requests_in_flight"); }
};

Replica start_replica() {
  Replica r;
  r.proc = std::make_unique<testing::Process>(std::vector<std::string>{
      AMESH_SERVER_BIN, "--listen", "127.0.0.1:0", "--metrics-listen", "127.0.0.1:0",
      "--log-format", "json", "--max-concurrent", "2", "--queue", "8", "--grace-seconds", "20"});
  if (!r.proc->started() || !r.proc->wait_for_output("\"listening\"", 10000)) return r;
  std::istringstream lines(r.proc->output());
  for (std::string line; std::getline(lines, line);) {
    if (line.find("\"listening\"") == std::string::npos) continue;
    const auto ev = nlohmann::json::parse(line, nullptr, false);
    if (!ev.is_object()) break;
    r.port = ev.value("port", 0);
    r.metrics_port = ev.value("metrics_port", 0);
  }
  return r;
}

// About 2500 vertices on the real generator: tens of milliseconds, long enough to be caught in
// flight, short enough for 30 of them.
client::Job work_job() { return testing::square_job("uniform", {{"h", 0.02}}); }
// About 40000 vertices: a call whose progress stream has started well before it ends.
client::Job long_job() { return testing::square_job("uniform", {{"h", 0.005}}); }

// An Adapt call whose upload is held open: the server has admitted it and keeps it in flight
// (reading) without using a CPU, until finish() half-closes the upload; then it runs normally.
class HeldCall {
 public:
  HeldCall(const std::string& address, const client::Job& job)
      : channel_(grpc::CreateChannel(address, grpc::InsecureChannelCredentials())),
        stub_(v1::MeshAdapter::NewStub(channel_)) {
    ctx_.set_deadline(in(60s));
    stream_ = stub_->Adapt(&ctx_);
    client::for_each_request(job, [&](const v1::AdaptRequest& m) { return stream_->Write(m); });
  }
  // Completes the call: its status, and the vertex count of the answer.
  grpc::Status finish(std::uint64_t* vertices) {
    stream_->WritesDone();
    v1::AdaptEvent ev;
    while (stream_->Read(&ev))
      if (ev.has_result()) *vertices = ev.result().num_vertices();
    return stream_->Finish();
  }

 private:
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::MeshAdapter::Stub> stub_;
  grpc::ClientContext ctx_;
  std::unique_ptr<grpc::ClientReaderWriter<v1::AdaptRequest, v1::AdaptEvent>> stream_;
};

class Replicas : public ::testing::Test {
 protected:
  void start(int n) {
    for (int i = 0; i < n; ++i) {
      replicas_.push_back(start_replica());
      ASSERT_GT(replicas_.back().port, 0) << replicas_.back().proc->output();
      ASSERT_GT(replicas_.back().metrics_port, 0) << replicas_.back().proc->output();
    }
  }
  // "ipv4:127.0.0.1:a,127.0.0.1:b,...": one channel balanced over every replica.
  std::string target() const {
    std::string t = "ipv4:";
    for (std::size_t i = 0; i < replicas_.size(); ++i) t += (i ? "," : "") + replicas_[i].address();
    return t;
  }
  std::vector<Replica> replicas_;
};

// Runs `total` Adapt calls of `job` on `threads` threads; when `after_done` calls are done,
// calls `event` once (from the caller's thread). The results in call order.
std::vector<client::Result<client::AdaptOutput>> run_calls(const client::Client& c,
                                                           const client::Job& job, int total,
                                                           int threads, int after_done,
                                                           const std::function<void()>& event) {
  std::vector<std::optional<client::Result<client::AdaptOutput>>> slots(total);
  std::atomic<int> next{0}, done{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (int i; (i = next.fetch_add(1)) < total;) {
        slots[i].emplace(c.adapt(job, {}, in(60s)));
        done.fetch_add(1);
      }
    });
  if (event) {
    while (done.load() < after_done) std::this_thread::sleep_for(1ms);
    event();
  }
  for (auto& th : pool) th.join();
  std::vector<client::Result<client::AdaptOutput>> out;
  for (auto& s : slots) out.push_back(std::move(*s));
  return out;
}

// Waits until the replica has an Adapt call in flight; false after the timeout.
bool wait_in_flight(const Replica& r, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (r.in_flight() >= 1.0) return true;
    std::this_thread::sleep_for(2ms);
  }
  return false;
}

TEST_F(Replicas, RoundRobinSpreadsCallsAndAKilledReplicaLosesNone) {
  start(3);
  client::ClientOptions opt;
  opt.adapt_attempts = 4;  // re-issue a call lost with its replica
  const client::Client c(target(), opt);
  // Warm-up: one call per replica connects every subchannel before the timed run.
  for (const Replica& r : replicas_) {
    auto h = client::Client(r.address()).health("", in(10s));
    ASSERT_TRUE(h && *h == client::HealthStatus::kServing);
  }

  Replica& victim = replicas_[1];
  double victim_ok_before_kill = -1.0;
  bool caught_in_flight = false;
  const auto results = run_calls(c, work_job(), 30, 3, 9, [&] {
    caught_in_flight = wait_in_flight(victim, 10s);
    victim_ok_before_kill = victim.adapt_count("OK");
    victim.proc->signal(SIGKILL);
  });
  EXPECT_TRUE(caught_in_flight) << "the victim never had a call in flight";
  EXPECT_EQ(victim.proc->wait(5000), -1);  // killed by the signal, no exit code

  std::size_t vertices = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    ASSERT_TRUE(results[i]) << "call " << i << ": " << results[i].error().to_string();
    EXPECT_TRUE(results[i]->report.validity().ok()) << "call " << i;
    if (i == 0) vertices = results[i]->mesh.num_vertices();
    EXPECT_EQ(results[i]->mesh.num_vertices(), vertices) << "call " << i;  // deterministic
  }
  EXPECT_GT(vertices, 2000u);

  // Every replica served some calls; the survivors plus the victim's count before the kill
  // account for all 30 (the victim may have finished its other worker's call between the
  // snapshot and the kill: at most 2, its --max-concurrent).
  const double ok0 = replicas_[0].adapt_count("OK"), ok2 = replicas_[2].adapt_count("OK");
  std::cout << "calls served (amesh_requests_total OK): replica 0: " << ok0
            << ", replica 1 (killed): " << victim_ok_before_kill
            << " before the kill, replica 2: " << ok2 << "\n";
  EXPECT_GT(ok0, 0);
  EXPECT_GT(ok2, 0);
  EXPECT_GT(victim_ok_before_kill, 0);
  EXPECT_LE(ok0 + ok2 + victim_ok_before_kill, 30.0);
  EXPECT_GE(ok0 + ok2 + victim_ok_before_kill, 28.0);
  // Round-robin: neither survivor took (nearly) everything before the kill.
  EXPECT_GE(ok0, 5);
  EXPECT_GE(ok2, 5);
}

// Control for the test above: gRPC's retry policy alone does not save a call whose answer had
// started streaming when its replica died (the call is committed); it ends UNAVAILABLE.
TEST_F(Replicas, WithoutReissueACallKilledMidStreamFailsUnavailable) {
  start(1);
  const client::Client c(replicas_[0].address());  // retry policy on, adapt_attempts = 1
  std::promise<void> first_progress;
  std::atomic<bool> seen{false};
  auto running = std::async(std::launch::async, [&] {
    return c.adapt(
        long_job(),
        [&](const v1::Progress& p) {
          if (p.stage() != "queued" && !seen.exchange(true)) first_progress.set_value();
        },
        in(60s));
  });
  ASSERT_EQ(first_progress.get_future().wait_for(30s), std::future_status::ready);
  replicas_[0].proc->signal(SIGKILL);
  auto r = running.get();
  ASSERT_FALSE(r) << "the call finished before the kill: make long_job() longer";
  EXPECT_EQ(r.error().code, grpc::StatusCode::UNAVAILABLE) << r.error().to_string();
}

// A replica draining after SIGTERM answers new calls UNAVAILABLE before any byte of answer: the
// channel's retry policy re-sends them to the other replicas; the call it was running completes
// and the drained process exits 0. The control: without the policy, calls that round-robin
// sends to the draining replica fail.
TEST_F(Replicas, RetryPolicyRoutesAroundADrainingReplica) {
  start(3);
  Replica& drained = replicas_[2];
  HeldCall held(drained.address(), work_job());  // keeps the drain going until finished
  ASSERT_TRUE(wait_in_flight(drained, 10s));
  drained.proc->signal(SIGTERM);
  ASSERT_TRUE(drained.proc->wait_for_output("\"draining\"", 5000)) << drained.proc->output();

  client::ClientOptions no_retry;
  no_retry.retry_unavailable = false;
  const auto failing = run_calls(client::Client(target(), no_retry), work_job(), 6, 1, 0, {});
  int unavailable = 0, ok = 0;
  for (const auto& r : failing) {
    ok += r.has_value();
    unavailable += !r && r.error().code == grpc::StatusCode::UNAVAILABLE;
  }
  EXPECT_GE(unavailable, 1) << "round-robin never picked the draining replica";
  EXPECT_EQ(ok + unavailable, 6);

  const double refused_before = drained.adapt_count("UNAVAILABLE");
  EXPECT_GE(refused_before, unavailable);
  const auto results = run_calls(client::Client(target()), work_job(), 9, 1, 0, {});
  for (std::size_t i = 0; i < results.size(); ++i)
    EXPECT_TRUE(results[i]) << "call " << i << ": " << results[i].error().to_string();
  // The draining replica refused some of them (round-robin keeps picking it: its connection is
  // still up); the retry policy re-sent those to the others.
  EXPECT_GE(drained.adapt_count("UNAVAILABLE"), refused_before + 1);
  EXPECT_EQ(drained.adapt_count("OK"), 0);

  std::uint64_t vertices = 0;
  const grpc::Status st = held.finish(&vertices);
  EXPECT_TRUE(st.ok()) << st.error_message();
  EXPECT_GT(vertices, 2000u);
  EXPECT_EQ(drained.proc->wait(20000), 0) << drained.proc->output();
}

}  // namespace
}  // namespace amesh
