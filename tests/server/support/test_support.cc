#include "test_support.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "amesh/metric/analytic_field.h"

namespace amesh::testing {

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

client::Job square_job(const std::string& analytic, const std::map<std::string, double>& params) {
  client::Job job;
  job.mesh.xy = {0, 0, 1, 0, 1, 1, 0, 1};
  job.mesh.boundary_edges = {0, 1, 1, 2, 2, 3, 3, 0};
  job.mesh.boundary_edge_refs = {1, 2, 3, 4};
  job.mesh.corners = {0, 1, 2, 3};
  auto* a = job.header.mutable_metric()->mutable_analytic();
  a->set_name(analytic);
  for (const auto& [k, v] : params) (*a->mutable_params())[k] = v;
  return job;
}

client::Job grid_job(int n, double h) {
  const Mesh g = unit_square_grid(n);
  client::Job job;
  for (const Vec2& p : g.xy) {
    job.mesh.xy.push_back(p.x);
    job.mesh.xy.push_back(p.y);
  }
  for (const auto& t : g.tri)
    for (Index v : t) job.mesh.triangles.push_back(static_cast<std::uint32_t>(v));
  for (const auto& e : g.edge)
    for (Index v : e) job.mesh.boundary_edges.push_back(static_cast<std::uint32_t>(v));
  job.mesh.boundary_edge_refs.assign(g.edge_ref.begin(), g.edge_ref.end());
  for (Index c : g.corners) job.mesh.corners.push_back(static_cast<std::uint32_t>(c));
  for (std::size_t v = 0; v < g.xy.size(); ++v) {
    job.metric.push_back(1.0 / (h * h));
    job.metric.push_back(0.0);
    job.metric.push_back(1.0 / (h * h));
  }
  job.header.mutable_metric()->mutable_per_vertex();
  return job;
}

server::AdaptFn fake_grid_adapt(int n, std::atomic<int>* calls) {
  return [n, calls](const AdaptInput& in, const AdaptOptions&, const ProgressFn& progress,
                    const CancelFn& cancel) -> Expected<AdaptResult> {
    if (calls) calls->fetch_add(1);
    Vec2 lo, hi;
    in.domain.bounds(lo, hi);
    AdaptResult r;
    Mesh& m = r.mesh;
    const int k = n + 1;
    m.xy.reserve(static_cast<std::size_t>(k) * k);
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < k; ++i)
        m.xy.push_back({lo.x + (hi.x - lo.x) * i / n, lo.y + (hi.y - lo.y) * j / n});
    m.tri.reserve(2 * static_cast<std::size_t>(n) * n);
    for (int j = 0; j < n; ++j) {
      if (cancel && cancel()) return cancelled("cancelled");
      for (int i = 0; i < n; ++i) {
        const Index a = j * k + i, b = a + 1, c = a + k + 1, d = a + k;
        m.tri.push_back({a, b, c});
        m.tri.push_back({a, c, d});
      }
    }
    for (int i = 0; i < n; ++i) {
      m.edge.push_back({i, i + 1});
      m.edge_ref.push_back(1);
    }
    for (int j = 0; j < n; ++j) {
      m.edge.push_back({j * k + n, (j + 1) * k + n});
      m.edge_ref.push_back(2);
    }
    for (int i = n; i > 0; --i) {
      m.edge.push_back({n * k + i, n * k + i - 1});
      m.edge_ref.push_back(3);
    }
    for (int j = n; j > 0; --j) {
      m.edge.push_back({j * k, (j - 1) * k});
      m.edge_ref.push_back(4);
    }
    m.corners = {0, n, k * k - 1, n * k};
    if (progress) progress({"insert", 1.0, static_cast<std::int64_t>(m.xy.size())});
    r.warnings.push_back("fake generator: a grid");
    r.report.vertices = m.num_vertices();
    r.report.triangles = m.num_triangles();
    r.timings.push_back({"fake", 0.0});
    return r;
  };
}

bool BlockingProbe::wait_started(int n, std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (started.load() < n) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

server::AdaptFn blocking_adapt(std::shared_ptr<BlockingProbe> probe) {
  return [probe](const AdaptInput& in, const AdaptOptions& o, const ProgressFn& progress,
                 const CancelFn& cancel) -> Expected<AdaptResult> {
    probe->started.fetch_add(1);
    probe->running.fetch_add(1);
    struct Done {
      BlockingProbe* p;
      ~Done() {
        p->stopped_at_ns.store(steady_ns());
        p->running.fetch_sub(1);
      }
    } done{probe.get()};
    // Memory the cancellation must free: 8 MB held while "meshing".
    std::vector<double> work(1 << 20, 1.0);
    int tick = 0;
    while (!probe->release.load()) {
      if (cancel && cancel()) return cancelled("cancelled while meshing");
      if (progress && (++tick % 200) == 0) progress({"insert", 0.5, tick});
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    return fake_grid_adapt(2)(in, o, progress, cancel);
  };
}

server::ServiceOptions service_options(server::AdaptFn adapt, int workers, int queue) {
  server::ServiceOptions o;
  o.adapt = std::move(adapt);
  o.workers = workers;
  o.queue = queue;
  o.limits.max_vertices = 2'000'000;
  o.limits.max_request_bytes = 256ull << 20;
  o.metrics = std::make_shared<server::Metrics>();
  return o;
}

TestServer::TestServer(server::ServiceOptions service, server::ServerOptions base) {
  base.listen = "127.0.0.1:0";
  base.service = std::move(service);
  auto s = server::AmeshServer::start(std::move(base));
  if (!s) throw std::runtime_error("test server: " + s.status().to_string());
  server_ = std::move(*s);
}

client::Client TestServer::client(const std::string& token) const {
  client::ClientOptions o;
  o.bearer_token = token;
  return client::Client(target(), o);
}

std::string make_temp_dir(const std::string& prefix) {
  std::string templ = (std::filesystem::temp_directory_path() / (prefix + "XXXXXX")).string();
  if (!mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed");
  return templ;
}

int run_shell(const std::string& command) {
  const int rc = std::system(command.c_str());
  if (rc == -1) return -1;
  return WEXITSTATUS(rc);
}

}  // namespace amesh::testing
