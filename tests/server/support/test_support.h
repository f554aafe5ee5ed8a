// Helpers shared by the server and client test suites: small jobs, fake generators, and an
// in-process server on a free loopback port.
//
//   TestServer ts(options_with(fake_grid_adapt(10)));
//   auto out = ts.client().adapt(square_job("uniform", {{"h", 0.2}}));
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "amesh/client/client.h"
#include "amesh/server/server.h"

namespace amesh::testing {

// The unit square as a PSLG (4 vertices, 4 edges with refs 1..4, 4 corners) and an analytic metric.
client::Job square_job(const std::string& analytic = "uniform",
                       const std::map<std::string, double>& params = {{"h", 0.2}});
// An n x n grid of the unit square (amesh::unit_square_grid) with a per-vertex isotropic metric
// of size h, boundary edges, refs and corners.
client::Job grid_job(int n, double h);

// A fake generator returning the (n+1) x (n+1) grid of the domain's bounding box, so that
// streaming tests do not depend on the mesher. Counts its calls in *calls when given.
server::AdaptFn fake_grid_adapt(int n, std::atomic<int>* calls = nullptr);

// A fake generator that runs until cancelled (polling every 0.5 ms, like the core), recording
// when it started and when it noticed the cancellation.
struct BlockingProbe {
  std::atomic<int> started{0};
  std::atomic<int> running{0};
  std::atomic<std::int64_t> stopped_at_ns{0};  // steady_clock of the last return
  std::atomic<bool> release{false};            // return normally (an empty-ish result)
  bool wait_started(int n, std::chrono::milliseconds timeout = std::chrono::seconds(10)) const;
};
server::AdaptFn blocking_adapt(std::shared_ptr<BlockingProbe> probe);

std::int64_t steady_ns();

// ServiceOptions with a fake or real generator and small, fast limits.
server::ServiceOptions service_options(server::AdaptFn adapt = {}, int workers = 2, int queue = 4);

class TestServer {
 public:
  explicit TestServer(server::ServiceOptions service = service_options(),
                      server::ServerOptions base = {});
  server::AmeshServer& server() { return *server_; }
  std::string target() const { return "127.0.0.1:" + std::to_string(server_->port()); }
  client::Client client(const std::string& token = {}) const;

 private:
  std::unique_ptr<server::AmeshServer> server_;
};

// A fresh temporary directory (removed by the caller if wanted).
std::string make_temp_dir(const std::string& prefix);
// Runs a shell command; its exit status.
int run_shell(const std::string& command);

}  // namespace amesh::testing
