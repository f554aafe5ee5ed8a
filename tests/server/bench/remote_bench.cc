// amesh_remote_bench: remote (a spawned amesh-server over loopback gRPC) against in-process
// (amesh::adapt called directly, and the server pipeline in process) on the chi case and on chi
// with eps / 64 (~300k vertices); streaming throughput; server memory per request.
// A benchmark, not a test:
//
//   cmake --build build --target amesh_remote_bench amesh-server
//   build/tests/server/amesh_remote_bench [--runs 3] [--scales 1,64]
//
// Prints a Markdown table (medians over interleaved runs). Remote time is the client's wall time
// of the whole call (upload, queue, meshing, report, streaming, reassembly); in-process is
// amesh::adapt alone with the same options; remote overhead = remote time - the server's own
// "server.adapt" stage of that call (everything that is not meshing: robust to load drift);
// stream MB/s = answer size / the server's "server.stream" stage; RSS growth = the server's
// peak RSS after the runs minus its RSS before them.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "amesh/metric/analytic_field.h"
#include "amesh/server/local.h"
#include "support/process.h"
#include "support/test_support.h"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// VmRSS / VmHWM of a process, kB.
long proc_kb(int pid, const char* key) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind(key, 0) == 0)
      return std::strtol(line.c_str() + std::strlen(key) + 1, nullptr, 10);
  return -1;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double stage(const amesh::v1::QualityReport& r, const std::string& name) {
  for (const auto& t : r.timings())
    if (t.stage() == name) return t.seconds();
  return 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  std::vector<double> scales = {1, 64};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--runs") runs = std::max(1, std::atoi(argv[i + 1]));
    if (a == "--scales") {
      scales.clear();
      std::stringstream ss(argv[i + 1]);
      for (std::string s; std::getline(ss, s, ',');) scales.push_back(std::atof(s.c_str()));
    }
  }
  std::printf(
      "| case | vertices | in-process adapt (s) | local pipeline (s) | remote (s) | "
      "remote / in-process | remote overhead (s) | streamed MB | stream MB/s | "
      "server peak RSS growth (MB) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (double scale : scales) {
    const std::map<std::string, double> params = {{"scale", scale}};
    const amesh::client::Job job = amesh::testing::square_job("chi", params);
    // In process: the generator alone, with the options the server would use.
    auto domain = amesh::Domain::from_mesh_boundary([] {
      amesh::Mesh m;
      m.xy = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      m.edge = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
      m.edge_ref = {1, 2, 3, 4};
      m.corners = {0, 1, 2, 3};
      return m;
    }());
    auto field = amesh::make_analytic_field("chi", params);
    if (!domain || !field) return 1;
    const amesh::server::Limits limits;
    const amesh::AdaptOptions opt =
        amesh::server::to_core_options(amesh::v1::AdaptOptions(), limits);
    // Remote: a fresh server process per case (its peak RSS growth is this case's).
    amesh::testing::Process srv({AMESH_SERVER_BIN, "--listen", "127.0.0.1:0", "--log-format",
                                 "json", "--max-concurrent", "1"});
    if (!srv.wait_for_output("\"listening\"", 10000)) return 1;
    const std::string log = srv.output();
    const auto brace = log.find('{');
    const int port =
        nlohmann::json::parse(log.substr(brace, log.find('\n', brace) - brace))["port"].get<int>();
    amesh::client::Client c("127.0.0.1:" + std::to_string(port));
    const long rss0 = proc_kb(srv.pid(), "VmRSS:");
    // Interleaved runs (in-process, local pipeline, remote) so that machine load drifts alike.
    std::vector<double> t_core, t_local, t_remote, ratio, overhead;
    std::size_t nv = 0;
    double mb = 0, stream_s = 0;
    for (int r = 0; r < runs; ++r) {
      auto t0 = Clock::now();
      auto res = amesh::adapt({*domain, *field}, opt);
      t_core.push_back(since(t0));
      if (!res) {
        std::fprintf(stderr, "adapt: %s\n", res.status().to_string().c_str());
        return 1;
      }
      nv = res->mesh.xy.size();
      res = amesh::Status();  // free it before the next runs
      t0 = Clock::now();
      if (!amesh::server::adapt_in_process(job)) return 1;
      t_local.push_back(since(t0));
      t0 = Clock::now();
      auto rem = c.adapt(job);
      t_remote.push_back(since(t0));
      if (!rem) {
        std::fprintf(stderr, "remote: %s\n", rem.error().to_string().c_str());
        return 1;
      }
      ratio.push_back(t_remote.back() / t_core.back());
      overhead.push_back(t_remote.back() - stage(rem->report, "server.adapt"));
      mb = static_cast<double>(rem->stats.bytes_received) / 1048576.0;
      stream_s = stage(rem->report, "server.stream");
    }
    const long hwm = proc_kb(srv.pid(), "VmHWM:");
    srv.signal(SIGTERM);
    srv.wait(30000);
    std::printf("| chi scale %g | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.1f | %.0f | %.1f |\n",
                scale, nv, median(t_core), median(t_local), median(t_remote), median(ratio),
                median(overhead), mb, stream_s > 0 ? mb / stream_s : 0.0,
                static_cast<double>(hwm - rss0) / 1024.0);
    std::fflush(stdout);
  }
  return 0;
}
