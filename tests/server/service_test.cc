// The MeshAdapter service in process over loopback gRPC: bad input end to end, limits,
// overload, cancellation and deadlines, concurrency, streaming, transfer, drain, metrics, logs.
#include "amesh/server/service.h"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <future>
#include <sstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <nlohmann/json.hpp>

#include "amesh/generate/adapt.h"
#include "amesh/metric/analytic_field.h"
#include "amesh/server/local.h"
#include "support/test_support.h"

namespace amesh::server {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;
using testing::BlockingProbe;
using testing::TestServer;

std::chrono::system_clock::time_point in(std::chrono::milliseconds d) {
  return std::chrono::system_clock::now() + d;
}

void expect_invalid(const client::Result<client::AdaptOutput>& r, const std::string& field) {
  ASSERT_FALSE(r) << "expected INVALID_ARGUMENT on " << field;
  EXPECT_EQ(r.error().code, grpc::StatusCode::INVALID_ARGUMENT) << r.error().to_string();
  EXPECT_THAT(r.error().message, HasSubstr(field));
  ASSERT_FALSE(r.error().violations.empty()) << r.error().to_string();
  EXPECT_THAT(r.error().violations[0].field, HasSubstr(field));
}

// ---- Bad input over the network ---------------------------------------------------------------

TEST(Service, BadInputOverTheWire) {
  TestServer ts(testing::service_options(testing::fake_grid_adapt(4)));
  auto c = ts.client();
  client::Job job = testing::square_job();
  job.mesh.xy[3] = std::nan("");
  expect_invalid(c.adapt(job, {}, in(10s)), "vertices.xy[3]");

  job = testing::grid_job(3, 0.5);
  job.mesh.triangles[10] = 1000;
  expect_invalid(c.adapt(job, {}, in(10s)), "triangles.vertices[10]");

  job = testing::grid_job(3, 0.5);
  job.metric[0] = -1.0;
  expect_invalid(c.adapt(job, {}, in(10s)), "metric.m[0]");
}

TEST(Service, OpenBoundaryIsInvalid) {
  TestServer ts(testing::service_options());
  client::Job job = testing::square_job();
  job.mesh.boundary_edges.resize(6);  // 3 of the 4 sides: not closed
  job.mesh.boundary_edge_refs.resize(3);
  expect_invalid(ts.client().adapt(job, {}, in(10s)), "boundary_edges");
}

TEST(Service, SelfIntersectingBoundaryIsInvalid) {
  TestServer ts(testing::service_options());
  client::Job job = testing::square_job();
  job.mesh.xy = {0, 0, 1, 0, 0, 1, 1, 1};  // a bow tie: 0-1-2-3 crosses itself
  job.mesh.corners.clear();
  expect_invalid(ts.client().adapt(job, {}, in(10s)), "boundary_edges");
}

TEST(Service, UnknownAnalyticMetricIsInvalid) {
  TestServer ts(testing::service_options());
  auto r = ts.client().adapt(testing::square_job("no_such_metric", {}), {}, in(10s));
  expect_invalid(r, "header.metric.analytic");
  EXPECT_THAT(r.error().message, HasSubstr("no_such_metric"));
}

TEST(Service, EchoedLongNamesAreCutAndKeepTheirCode) {
  // 5000-character names were echoed whole: the status outgrew the trailing metadata and the
  // client saw RESOURCE_EXHAUSTED.
  TestServer ts(testing::service_options());
  const std::string name(5000, 'x');
  auto r = ts.client().adapt(testing::square_job(name, {}), {}, in(10s));
  expect_invalid(r, "header.metric.analytic");
  EXPECT_LT(r.error().message.size(), 1400u);
  EXPECT_THAT(r.error().message, HasSubstr("more bytes)"));
  auto p = ts.client().adapt(testing::square_job("uniform", {{name, 1.0}}), {}, in(10s));
  expect_invalid(p, "header.metric.analytic");
  EXPECT_LT(p.error().message.size(), 1400u);
}

TEST(Service, AnInvalidMeshIsNeverAnsweredOk) {
  // A generator whose report finds its mesh invalid: the server answers INTERNAL naming the
  // problem, not OK with the mesh.
  auto bad = [](const AdaptInput& in, const AdaptOptions& o, const ProgressFn& p,
                const CancelFn& c) -> Expected<AdaptResult> {
    auto r = testing::fake_grid_adapt(2)(in, o, p, c);
    if (r) r->report.validity.first_problem = "triangle 3 has negative area";
    return r;
  };
  TestServer ts(testing::service_options(bad));
  auto r = ts.client().adapt(testing::square_job(), {}, in(10s));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::INTERNAL);
  EXPECT_THAT(r.error().message, HasSubstr("triangle 3 has negative area"));
}

TEST(Service, ANonPositiveMetricTensorNamesItsVertex) {
  // Graded (the default) or not, the tensor at vertex 5 is blamed on the field "metric" (the
  // upload checks every tensor before the pipeline grades them).
  TestServer ts(testing::service_options());
  for (double g : {2.0, 0.0}) {
    client::Job job = testing::grid_job(4, 0.2);
    job.metric[3 * 5] = -1.0;
    job.header.mutable_metric()->set_sample_gradation(g);
    auto r = ts.client().adapt(job, {}, in(10s));
    expect_invalid(r, "metric");
    EXPECT_THAT(r.error().message, HasSubstr("vertex 5")) << g;
  }
}

TEST(Service, NoBoundaryAtAllIsInvalid) {
  TestServer ts(testing::service_options(testing::fake_grid_adapt(2)));
  client::Job job = testing::square_job();
  job.mesh.boundary_edges.clear();
  job.mesh.boundary_edge_refs.clear();
  expect_invalid(ts.client().adapt(job, {}, in(10s)), "boundary_edges");
}

// ---- Limits and overload ------------------------------------------------------------------------

TEST(Service, OversizeIsResourceExhausted) {
  auto opt = testing::service_options(testing::fake_grid_adapt(2));
  opt.limits.max_vertices = 100;
  TestServer ts(opt);
  auto r = ts.client().adapt(testing::grid_job(20, 0.1), {}, in(10s));  // 441 vertices
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(r.error().message, HasSubstr("header.num_vertices: 441"));
  // The output limit too: the fake makes 121 vertices > 100.
  auto opt2 = testing::service_options(testing::fake_grid_adapt(10));
  opt2.limits.max_vertices = 100;
  TestServer ts2(opt2);
  // The fake ignores max_vertices; the real generator is asked for at most the smaller limit.
  EXPECT_EQ(to_core_options(v1::AdaptOptions(), opt2.limits).max_vertices, 100);
  v1::AdaptOptions o;
  o.set_max_vertices(50);
  EXPECT_EQ(to_core_options(o, opt2.limits).max_vertices, 50);
  // The bend cap: on unless the request turns it off.
  EXPECT_TRUE(to_core_options(v1::AdaptOptions(), opt2.limits).bend_limit);
  o.set_bend_limit(false);
  EXPECT_FALSE(to_core_options(o, opt2.limits).bend_limit);
}

TEST(Service, OverloadIsResourceExhaustedAtOnce) {
  auto probe = std::make_shared<BlockingProbe>();
  TestServer ts(testing::service_options(testing::blocking_adapt(probe), 1, 1));
  auto c = ts.client();
  std::atomic<bool> stop{false};
  auto cancel = [&] { return stop.load(); };
  auto first = std::async(std::launch::async,
                          [&] { return c.adapt(testing::square_job(), {}, in(30s), cancel); });
  ASSERT_TRUE(probe->wait_started(1));
  // The second waits in the queue (and is told so).
  std::atomic<int> queued_events{0};
  auto second = std::async(std::launch::async, [&] {
    return c.adapt(
        testing::square_job(),
        [&](const v1::Progress& p) {
          if (p.stage() == "queued") queued_events.fetch_add(1);
        },
        in(30s), cancel);
  });
  for (int i = 0; i < 2000 && ts.server().service().queued() < 1; ++i)
    std::this_thread::sleep_for(1ms);
  ASSERT_EQ(ts.server().service().in_flight(), 2);
  ASSERT_EQ(ts.server().service().queued(), 1);
  // The third is refused at once.
  const auto t0 = std::chrono::steady_clock::now();
  auto third = c.adapt(testing::square_job(), {}, in(30s));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(third);
  EXPECT_EQ(third.error().code, grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(third.error().message, HasSubstr("server busy"));
  EXPECT_EQ(third.error().quota_violations.at(0).field, "max_concurrent");
  EXPECT_LT(ms, 1000.0);
  // Let both finish normally.
  probe->release.store(true);
  auto r1 = first.get();
  auto r2 = second.get();
  EXPECT_TRUE(r1) << r1.error().to_string();
  EXPECT_TRUE(r2) << r2.error().to_string();
  EXPECT_GE(queued_events.load(), 1);
  EXPECT_EQ(ts.server().service().in_flight(), 0);
  EXPECT_EQ(ts.server().service().queued(), 0);
}

// ---- Cancellation and deadlines -----------------------------------------------------------------

// The server gave the call's admission slot back within 100 ms of `since_ns` (steady clock): the
// client gets its CANCELLED / DEADLINE_EXCEEDED at once, the server notices within its polling
// interval.
::testing::AssertionResult slot_freed(TestServer& ts, std::int64_t since_ns) {
  while (ts.server().service().in_flight() > 0) {
    if (testing::steady_ns() - since_ns > 100'000'000)
      return ::testing::AssertionFailure() << "the slot was still taken 100 ms later";
    std::this_thread::sleep_for(1ms);
  }
  return ::testing::AssertionSuccess();
}

TEST(Service, ClientCancelStopsMeshingWithin100ms) {
  auto probe = std::make_shared<BlockingProbe>();
  std::atomic<int> grid_calls{0};
  auto blocking = testing::blocking_adapt(probe);
  auto grid = testing::fake_grid_adapt(3, &grid_calls);
  // First call blocks; later calls (after the cancel) get a grid.
  std::atomic<int> n{0};
  AdaptFn fn = [&](const AdaptInput& i, const AdaptOptions& o, const ProgressFn& p,
                   const CancelFn& c) {
    return n.fetch_add(1) == 0 ? blocking(i, o, p, c) : grid(i, o, p, c);
  };
  TestServer ts(testing::service_options(fn, 1, 0));
  auto c = ts.client();
  std::atomic<std::int64_t> cancel_at{0};
  auto fut = std::async(std::launch::async, [&] {
    return c.adapt(testing::square_job(), {}, in(30s), [&] { return cancel_at.load() != 0; });
  });
  ASSERT_TRUE(probe->wait_started(1));
  std::this_thread::sleep_for(50ms);
  cancel_at.store(testing::steady_ns());
  auto r = fut.get();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::CANCELLED);
  for (int i = 0; i < 1000 && probe->running.load() > 0; ++i) std::this_thread::sleep_for(1ms);
  ASSERT_EQ(probe->running.load(), 0);
  const double stop_ms = static_cast<double>(probe->stopped_at_ns.load() - cancel_at.load()) / 1e6;
  EXPECT_GE(stop_ms, 0.0);
  EXPECT_LT(stop_ms, 100.0) << "the meshing stopped " << stop_ms << " ms after the cancel";
  ASSERT_TRUE(slot_freed(ts, cancel_at.load()));
  // The single worker is free again: the next call is served.
  auto next = c.adapt(testing::square_job(), {}, in(10s));
  ASSERT_TRUE(next) << next.error().to_string();
  EXPECT_EQ(next->mesh.num_vertices(), 16u);
  EXPECT_EQ(grid_calls.load(), 1);
}

TEST(Service, DeadlineStopsMeshingWithin100ms) {
  auto probe = std::make_shared<BlockingProbe>();
  auto blocking = testing::blocking_adapt(probe);
  auto grid = testing::fake_grid_adapt(3);
  std::atomic<int> n{0};
  AdaptFn fn = [&](const AdaptInput& i, const AdaptOptions& o, const ProgressFn& p,
                   const CancelFn& c) {
    return n.fetch_add(1) == 0 ? blocking(i, o, p, c) : grid(i, o, p, c);
  };
  TestServer ts(testing::service_options(fn, 1, 0));
  auto c = ts.client();
  const auto deadline = in(300ms);
  auto r = c.adapt(testing::square_job(), {}, deadline);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::DEADLINE_EXCEEDED);
  for (int i = 0; i < 1000 && probe->running.load() > 0; ++i) std::this_thread::sleep_for(1ms);
  ASSERT_EQ(probe->running.load(), 0);
  // stopped_at is steady; convert the deadline through "now" on both clocks.
  const auto sys_now = std::chrono::system_clock::now();
  const std::int64_t steady_now = testing::steady_ns();
  const std::int64_t deadline_steady =
      steady_now - std::chrono::duration_cast<std::chrono::nanoseconds>(sys_now - deadline).count();
  const double late_ms = static_cast<double>(probe->stopped_at_ns.load() - deadline_steady) / 1e6;
  EXPECT_LT(late_ms, 100.0) << "the meshing stopped " << late_ms << " ms after the deadline";
  ASSERT_TRUE(slot_freed(ts, deadline_steady));
  auto next = c.adapt(testing::square_job(), {}, in(10s));
  ASSERT_TRUE(next) << next.error().to_string();
}

TEST(Service, CancelWhileQueuedReturnsAtOnce) {
  auto probe = std::make_shared<BlockingProbe>();
  TestServer ts(testing::service_options(testing::blocking_adapt(probe), 1, 2));
  auto c = ts.client();
  std::atomic<bool> stop_all{false};
  auto first = std::async(std::launch::async, [&] {
    return c.adapt(testing::square_job(), {}, in(30s), [&] { return stop_all.load(); });
  });
  ASSERT_TRUE(probe->wait_started(1));
  std::atomic<bool> stop_second{false};
  auto second = std::async(std::launch::async, [&] {
    return c.adapt(testing::square_job(), {}, in(30s), [&] { return stop_second.load(); });
  });
  for (int i = 0; i < 2000 && ts.server().service().queued() < 1; ++i)
    std::this_thread::sleep_for(1ms);
  ASSERT_EQ(ts.server().service().queued(), 1);
  const auto t0 = std::chrono::steady_clock::now();
  stop_second.store(true);
  auto r2 = second.get();
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(r2);
  EXPECT_EQ(r2.error().code, grpc::StatusCode::CANCELLED);
  EXPECT_LT(ms, 100.0);
  EXPECT_EQ(probe->started.load(), 1);  // never reached the generator
  stop_all.store(true);
  EXPECT_FALSE(first.get());
}

// ---- Failures inside the generator --------------------------------------------------------------

TEST(Service, ExceptionBecomesInternalAndServerSurvives) {
  std::atomic<int> n{0};
  auto grid = testing::fake_grid_adapt(2);
  AdaptFn fn = [&](const AdaptInput& i, const AdaptOptions& o, const ProgressFn& p,
                   const CancelFn& c) -> Expected<AdaptResult> {
    if (n.fetch_add(1) == 0) throw std::runtime_error("boom");
    return grid(i, o, p, c);
  };
  TestServer ts(testing::service_options(fn, 1, 0));
  auto c = ts.client();
  auto r = c.adapt(testing::square_job(), {}, in(10s));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::INTERNAL);
  EXPECT_THAT(r.error().message, HasSubstr("boom"));
  EXPECT_TRUE(c.adapt(testing::square_job(), {}, in(10s)));
}

TEST(Service, CoreErrorsKeepTheirCode) {
  AdaptFn fn = [](const AdaptInput&, const AdaptOptions&, const ProgressFn&,
                  const CancelFn&) -> Expected<AdaptResult> {
    return resource_exhausted("more than max_vertices = 10 vertices needed");
  };
  TestServer ts(testing::service_options(fn, 1, 0));
  auto r = ts.client().adapt(testing::square_job(), {}, in(10s));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(r.error().message, HasSubstr("max_vertices"));
}

// ---- Streaming ----------------------------------------------------------------------------------

TEST(Service, MillionVertexResultStreamsInChunks) {
  TestServer ts(testing::service_options(testing::fake_grid_adapt(999)));  // 1000 x 1000
  client::Job job = testing::square_job();
  job.header.set_output_chunk_bytes(512 * 1024);
  auto r = ts.client().adapt(job, {}, in(120s));
  ASSERT_TRUE(r) << r.error().to_string();
  const client::MeshData& m = r->mesh;
  ASSERT_EQ(m.num_vertices(), 1'000'000u);
  ASSERT_EQ(m.num_triangles(), 2u * 999 * 999);
  EXPECT_EQ(m.num_boundary_edges(), 4u * 999);
  EXPECT_EQ(m.boundary_edge_refs.size(), m.num_boundary_edges());
  EXPECT_EQ(m.corners, (std::vector<std::uint32_t>{0, 999, 999'999, 999'000}));
  // Vertex (i, j) = (i / 999, j / 999), exactly as the generator computed it.
  EXPECT_EQ(m.xy[2 * 1234], 234.0 / 999.0);
  EXPECT_EQ(m.xy[2 * 1234 + 1], 1.0 / 999.0);
  EXPECT_EQ(m.xy[2 * 999'999], 1.0);
  // Triangle 5 is cell (2, 0)'s second: (2, 1003, 1002).
  EXPECT_EQ(m.triangles[3 * 5 + 1], 1003u);
  EXPECT_EQ(m.triangles[3 * 5 + 2], 1002u);
  // Chunks: ~40 MB in messages of at most ~512 KiB -> many messages, each under 1 MiB.
  EXPECT_GT(r->stats.messages_received, 60u);
  EXPECT_LT(r->stats.bytes_received / r->stats.messages_received, 1u << 20);
  EXPECT_EQ(r->warnings, std::vector<std::string>{"fake generator: a grid"});
}

// ---- Field transfer -----------------------------------------------------------------------------

TEST(Service, LinearFieldIsTransferredExactly) {
  // Background: a 4 x 4 grid carrying u = 2x + 3y - 1; output: the fake's 7 x 7 grid.
  TestServer ts(testing::service_options(testing::fake_grid_adapt(6)));
  client::Job job = testing::grid_job(4, 0.3);
  client::Field u{"u", {}};
  client::Field w{"w", {}};
  for (std::size_t v = 0; v < job.mesh.num_vertices(); ++v) {
    u.values.push_back(2 * job.mesh.xy[2 * v] + 3 * job.mesh.xy[2 * v + 1] - 1);
    w.values.push_back(5.0);
  }
  job.fields = {u, w};
  job.header.add_transfer_fields("u");
  auto r = ts.client().adapt(job, {}, in(10s));
  ASSERT_TRUE(r) << r.error().to_string();
  ASSERT_EQ(r->fields.size(), 1u);
  EXPECT_EQ(r->fields[0].name, "u");
  ASSERT_EQ(r->fields[0].values.size(), r->mesh.num_vertices());
  for (std::size_t v = 0; v < r->mesh.num_vertices(); ++v) {
    const double x = r->mesh.xy[2 * v], y = r->mesh.xy[2 * v + 1];
    EXPECT_NEAR(r->fields[0].values[v], 2 * x + 3 * y - 1, 1e-12) << "vertex " << v;
  }
}

// ---- Health, drain, capabilities, metrics, logs -------------------------------------------------

TEST(Service, HealthIsNotServingDuringDrain) {
  auto probe = std::make_shared<BlockingProbe>();
  TestServer ts(testing::service_options(testing::blocking_adapt(probe), 1, 1));
  auto c = ts.client();
  auto h = c.health("", in(5s));
  ASSERT_TRUE(h) << h.error().to_string();
  EXPECT_EQ(*h, client::HealthStatus::kServing);
  EXPECT_EQ(*c.health("amesh.v1.MeshAdapter", in(5s)), client::HealthStatus::kServing);

  auto running =
      std::async(std::launch::async, [&] { return c.adapt(testing::square_job(), {}, in(30s)); });
  ASSERT_TRUE(probe->wait_started(1));
  auto drained = std::async(std::launch::async, [&] { return ts.server().drain(10s); });
  for (int i = 0; i < 1000 && !ts.server().service().draining(); ++i)
    std::this_thread::sleep_for(1ms);
  std::this_thread::sleep_for(20ms);
  auto during = c.health("", in(5s));
  ASSERT_TRUE(during) << during.error().to_string();
  EXPECT_EQ(*during, client::HealthStatus::kNotServing);
  EXPECT_EQ(*c.health("amesh.v1.MeshAdapter", in(5s)), client::HealthStatus::kNotServing);
  auto refused = c.adapt(testing::square_job(), {}, in(5s));
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, grpc::StatusCode::UNAVAILABLE);
  // The running call completes inside the grace period.
  probe->release.store(true);
  auto done = running.get();
  EXPECT_TRUE(done) << done.error().to_string();
  EXPECT_EQ(drained.get(), 0);
}

TEST(Service, DrainCancelsWhatOutlivesTheGracePeriod) {
  auto probe = std::make_shared<BlockingProbe>();
  TestServer ts(testing::service_options(testing::blocking_adapt(probe), 1, 1));
  auto c = ts.client();
  auto running =
      std::async(std::launch::async, [&] { return c.adapt(testing::square_job(), {}, in(30s)); });
  ASSERT_TRUE(probe->wait_started(1));
  EXPECT_EQ(ts.server().drain(100ms), 1);
  auto r = running.get();
  ASSERT_FALSE(r);
  EXPECT_EQ(probe->running.load(), 0);
}

TEST(Service, Capabilities) {
  auto opt = testing::service_options({}, 3, 5);
  opt.limits.max_vertices = 12345;
  opt.upload_idle_timeout = 1500ms;
  opt.download_stall_timeout = 0ms;
  opt.max_call_duration = 600s;
  TestServer ts(opt);
  auto caps = ts.client().capabilities(in(5s));
  ASSERT_TRUE(caps) << caps.error().to_string();
  EXPECT_DOUBLE_EQ(caps->upload_idle_timeout_seconds(), 1.5);
  EXPECT_DOUBLE_EQ(caps->download_stall_timeout_seconds(), 0.0);
  EXPECT_DOUBLE_EQ(caps->max_call_duration_seconds(), 600.0);
  EXPECT_EQ(caps->api_version(), "amesh.v1");
  EXPECT_EQ(caps->workers(), 3u);
  EXPECT_EQ(caps->queue(), 5u);
  EXPECT_EQ(caps->max_vertices(), 12345u);
  EXPECT_FALSE(caps->auth_required());
  EXPECT_TRUE(caps->field_transfer());
  EXPECT_THAT(
      std::vector<std::string>(caps->analytic_metrics().begin(), caps->analytic_metrics().end()),
      ::testing::IsSupersetOf({"chi", "diag", "cross", "circle"}));
  EXPECT_LT(caps->default_output_chunk_bytes(), 1u << 20);
  EXPECT_THAT(
      std::vector<std::string>(caps->metric_sources().begin(), caps->metric_sources().end()),
      ::testing::ElementsAre("analytic", "per_vertex", "from_field", "from_fields"));
  EXPECT_EQ(caps->transfer_modes_size(), 2);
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
  if (write(fd, req.data(), req.size()) < 0) return {};
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;)
    out.append(buf, static_cast<std::size_t>(n));
  close(fd);
  return out;
}

TEST(Service, MetricsCountOutcomesAndServeHttp) {
  ServerOptions base;
  base.metrics_listen = "127.0.0.1:0";
  TestServer ts(testing::service_options(testing::fake_grid_adapt(9)), base);
  auto c = ts.client();
  ASSERT_TRUE(c.adapt(testing::square_job(), {}, in(10s)));
  client::Job bad = testing::square_job();
  bad.mesh.xy[0] = std::nan("");
  ASSERT_FALSE(c.adapt(bad, {}, in(10s)));
  const std::string text = ts.server().metrics()->serialize();
  EXPECT_THAT(text, HasSubstr(R"(amesh_requests_total{method="Adapt",outcome="OK"} 1)"));
  EXPECT_THAT(text,
              HasSubstr(R"(amesh_requests_total{method="Adapt",outcome="INVALID_ARGUMENT"} 1)"));
  EXPECT_THAT(text, HasSubstr("amesh_vertices_produced_total 100"));
  EXPECT_THAT(text, HasSubstr("amesh_requests_in_flight 0"));
  EXPECT_THAT(text, HasSubstr("amesh_queue_depth 0"));
  EXPECT_THAT(text, HasSubstr("amesh_request_duration_seconds_count{method=\"Adapt\"} 2"));
  ASSERT_GT(ts.server().metrics_port(), 0);
  const std::string http = http_get(ts.server().metrics_port(), "/metrics");
  EXPECT_THAT(http, HasSubstr("200 OK"));
  EXPECT_THAT(http, HasSubstr("amesh_requests_total"));
}

TEST(Service, JsonLogLinePerRequest) {
  auto os = std::make_shared<std::ostringstream>();
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(*os);
  auto logger = std::make_shared<spdlog::logger>("test", sink);
  logger->set_pattern("%v");
  auto opt = testing::service_options(testing::fake_grid_adapt(2));
  opt.logger = logger;
  opt.log_format = LogFormat::kJson;
  {
    TestServer ts(opt);
    client::Job job = testing::square_job();
    job.header.set_request_id("job-42");
    ASSERT_TRUE(ts.client().adapt(job, {}, in(10s)));
    job.mesh.xy[1] = std::nan("");
    ASSERT_FALSE(ts.client().adapt(job, {}, in(10s)));
  }
  logger->flush();
  std::istringstream lines(os->str());
  std::vector<nlohmann::json> events;
  for (std::string line; std::getline(lines, line);) events.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(events.size(), 2u) << os->str();
  EXPECT_EQ(events[0]["event"], "request");
  EXPECT_EQ(events[0]["request_id"], "job-42");
  EXPECT_EQ(events[0]["outcome"], "OK");
  EXPECT_EQ(events[0]["vertices_in"], 4);
  EXPECT_EQ(events[0]["vertices_out"], 9);
  EXPECT_GT(events[0]["bytes_in"].get<int>(), 0);
  EXPECT_GT(events[0]["bytes_out"].get<int>(), 0);
  EXPECT_THAT(events[0]["peer"].get<std::string>(), HasSubstr("127.0.0.1"));
  EXPECT_TRUE(events[0].contains("duration_ms"));
  EXPECT_EQ(events[1]["outcome"], "INVALID_ARGUMENT");
  EXPECT_THAT(events[1]["message"].get<std::string>(), HasSubstr("vertices.xy[1]"));
}

TEST(Service, TextLogFormat) {
  const std::string line = format_event(LogFormat::kText, spdlog::level::info, "request",
                                        {{"peer", "ipv4:1.2.3.4:5"}, {"message", "a b"}, {"n", 3}});
  EXPECT_EQ(line, "request peer=ipv4:1.2.3.4:5 message=\"a b\" n=3");
}

// ---- The real generator -------------------------------------------------------------------------

client::Result<client::AdaptOutput> adapt_real(const client::Client& c, const client::Job& job) {
  return c.adapt(job, {}, in(120s));
}

void expect_same_mesh(const client::AdaptOutput& a, const client::AdaptOutput& b) {
  EXPECT_EQ(a.mesh, b.mesh);  // bit for bit: coordinates compared as doubles with ==
  EXPECT_EQ(a.fields, b.fields);
  EXPECT_EQ(a.warnings, b.warnings);
  EXPECT_EQ(a.report.vertices(), b.report.vertices());
  EXPECT_EQ(a.report.edge_length().mean(), b.report.edge_length().mean());
  EXPECT_EQ(a.report.angles().pct_gt120(), b.report.angles().pct_gt120());
}

TEST(ServiceReal, UniformSquareThroughTheServer) {
  TestServer ts(testing::service_options());
  auto r = adapt_real(ts.client(), testing::square_job("uniform", {{"h", 0.1}}));
  ASSERT_TRUE(r) << r.error().to_string();
  // A unit-size mesh of h = 0.1 on the unit square: ~100-150 vertices.
  EXPECT_GT(r->mesh.num_vertices(), 80u);
  EXPECT_LT(r->mesh.num_vertices(), 250u);
  EXPECT_TRUE(r->report.validity().ok()) << r->report.validity().first_problem();
  EXPECT_EQ(r->report.vertices(), r->mesh.num_vertices());
  EXPECT_EQ(r->report.angles().hist10_size(), 18);
  bool has_adapt = false;
  for (const auto& t : r->report.timings()) has_adapt |= t.stage() == "server.adapt";
  EXPECT_TRUE(has_adapt);
}

TEST(ServiceReal, RemoteIsBitIdenticalToInProcess) {
  TestServer ts(testing::service_options());
  const client::Job job = testing::square_job("chi", {});
  auto remote = adapt_real(ts.client(), job);
  ASSERT_TRUE(remote) << remote.error().to_string();
  auto local = adapt_in_process(job);
  ASSERT_TRUE(local) << local.error().to_string();
  expect_same_mesh(*remote, *local);
  // And the same as calling the generator directly on the same domain.
  const Mesh pslg = [] {
    Mesh m;
    m.xy = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    m.edge = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
    m.edge_ref = {1, 2, 3, 4};
    m.corners = {0, 1, 2, 3};
    return m;
  }();
  auto domain = Domain::from_mesh_boundary(pslg);
  ASSERT_TRUE(domain);
  auto field = make_analytic_field("chi");
  ASSERT_TRUE(field);
  // The options the server derives from a default header (the vertex cap is the server's).
  auto direct = amesh::adapt(
      {*domain, *field}, to_core_options(v1::AdaptOptions(), testing::service_options().limits));
  ASSERT_TRUE(direct) << direct.status().to_string();
  ASSERT_EQ(direct->mesh.xy.size(), remote->mesh.num_vertices());
  for (std::size_t v = 0; v < direct->mesh.xy.size(); ++v) {
    ASSERT_EQ(direct->mesh.xy[v].x, remote->mesh.xy[2 * v]);
    ASSERT_EQ(direct->mesh.xy[v].y, remote->mesh.xy[2 * v + 1]);
  }
}

TEST(ServiceReal, EightConcurrentClients) {
  TestServer ts(testing::service_options({}, 2, 8));
  const client::Job job = testing::square_job("uniform", {{"h", 0.05}});
  std::vector<std::future<client::Result<client::AdaptOutput>>> futs;
  for (int i = 0; i < 8; ++i) {
    futs.push_back(std::async(std::launch::async, [&ts, &job] {
      return ts.client().adapt(job, {}, in(120s));  // a channel per client
    }));
  }
  std::vector<client::AdaptOutput> outs;
  for (auto& f : futs) {
    auto r = f.get();
    ASSERT_TRUE(r) << r.error().to_string();
    outs.push_back(std::move(*r));
  }
  for (std::size_t i = 1; i < outs.size(); ++i) EXPECT_EQ(outs[i].mesh, outs[0].mesh);
  EXPECT_GT(outs[0].mesh.num_vertices(), 300u);
}

TEST(ServiceReal, PerVertexMetricOnABackgroundMesh) {
  TestServer ts(testing::service_options());
  auto r = adapt_real(ts.client(), testing::grid_job(10, 0.1));
  ASSERT_TRUE(r) << r.error().to_string();
  EXPECT_GT(r->mesh.num_vertices(), 80u);
  EXPECT_LT(r->mesh.num_vertices(), 250u);
  EXPECT_TRUE(r->report.validity().ok()) << r->report.validity().first_problem();
}

// A 20 x 20 grid of h = 0.1 whose centre vertex asks for 1e-4: a feature the grid does not
// resolve. Graded on the grid (the default, ratio 2: sizes at most 1e-4 + 0.05 ln 2 one sample
// away) it reaches the neighbouring samples and the mesh refines around it; ungraded, linear
// sizes keep it to a spot about the vertex.
client::Job fine_spot_job() {
  client::Job job = testing::grid_job(20, 0.1);
  const std::size_t centre = 10 * 21 + 10;
  job.metric[3 * centre] = job.metric[3 * centre + 2] = 1e8;
  return job;
}

TEST(ServiceReal, SampleGradationWidensAnUnresolvedFeature) {
  TestServer ts(testing::service_options());
  client::Job graded = fine_spot_job(), off = fine_spot_job(), log = fine_spot_job();
  off.header.mutable_metric()->set_sample_gradation(0);
  log.header.mutable_metric()->set_sample_gradation(0);
  log.header.mutable_metric()->set_interpolation(v1::METRIC_INTERPOLATION_LOG_EUCLIDEAN);
  auto rg = adapt_real(ts.client(), graded);
  auto ro = adapt_real(ts.client(), off);
  auto rl = adapt_real(ts.client(), log);
  ASSERT_TRUE(rg && ro && rl);
  const auto ng = rg->mesh.num_vertices(), no = ro->mesh.num_vertices(),
             nl = rl->mesh.num_vertices();
  RecordProperty("vertices_graded", std::to_string(ng));
  RecordProperty("vertices_ungraded", std::to_string(no));
  RecordProperty("vertices_log_euclidean", std::to_string(nl));
  EXPECT_GT(ng, no + 50) << ng << " vs " << no;
  EXPECT_GT(nl, no) << nl << " vs " << no;  // geometric sizes spread the spot too
  for (const auto* r : {&rg, &ro, &rl})
    EXPECT_TRUE((*r)->report.validity().ok()) << (*r)->report.validity().first_problem();
}

TEST(ServiceReal, MetricFromAField) {
  TestServer ts(testing::service_options());
  client::Job job = testing::grid_job(30, 0.1);
  job.metric.clear();
  client::Field f{"f", {}};
  for (std::size_t v = 0; v < job.mesh.num_vertices(); ++v) {
    const double x = job.mesh.xy[2 * v], y = job.mesh.xy[2 * v + 1];
    f.values.push_back(std::tanh(20 * (y - 0.5 - 0.2 * x)));
  }
  job.fields.push_back(f);
  job.header.add_transfer_fields("f");
  auto* fm = job.header.mutable_metric()->mutable_from_field();
  fm->set_field("f");
  fm->set_norm(2);
  fm->set_complexity(400);
  fm->set_hmin(1e-3);
  fm->set_hmax(0.2);
  auto r = adapt_real(ts.client(), job);
  ASSERT_TRUE(r) << r.error().to_string();
  EXPECT_GT(r->mesh.num_vertices(), 100u);
  EXPECT_TRUE(r->report.validity().ok());
  ASSERT_EQ(r->fields.size(), 1u);
  ASSERT_EQ(r->fields[0].values.size(), r->mesh.num_vertices());
  for (double v : r->fields[0].values) {
    EXPECT_GE(v, -1.0 - 1e-12);
    EXPECT_LE(v, 1.0 + 1e-12);
  }
}

// The real generator on a large case (chi with eps / 64, ~300k vertices): a cancel and a deadline
// each stop it within 100 ms, and the worker serves the next call.
AdaptFn timed_real_adapt(std::atomic<std::int64_t>* returned_ns, std::atomic<int>* calls) {
  return [returned_ns, calls](const AdaptInput& i, const AdaptOptions& o, const ProgressFn& p,
                              const CancelFn& c) {
    calls->fetch_add(1);
    auto r = amesh::adapt(i, o, p, c);
    returned_ns->store(testing::steady_ns());
    return r;
  };
}

TEST(ServiceReal, CancelStopsTheRealGeneratorWithin100ms) {
  std::atomic<std::int64_t> returned{0};
  std::atomic<int> calls{0};
  TestServer ts(testing::service_options(timed_real_adapt(&returned, &calls), 1, 0));
  auto c = ts.client();
  std::atomic<std::int64_t> cancel_at{0};
  std::atomic<bool> meshing{false};
  auto fut = std::async(std::launch::async, [&] {
    return c.adapt(
        testing::square_job("chi", {{"scale", 64}}),
        [&](const v1::Progress& p) {
          if (p.stage() == "insert") meshing.store(true);
        },
        in(60s), [&] { return cancel_at.load() != 0; });
  });
  for (int k = 0; k < 20000 && !meshing.load(); ++k) std::this_thread::sleep_for(1ms);
  ASSERT_TRUE(meshing.load()) << "the generator never reached the insertion stage";
  std::this_thread::sleep_for(100ms);
  cancel_at.store(testing::steady_ns());
  auto r = fut.get();
  ASSERT_FALSE(r) << "finished before the cancel: make the case larger";
  EXPECT_EQ(r.error().code, grpc::StatusCode::CANCELLED);
  for (int k = 0; k < 2000 && returned.load() == 0; ++k) std::this_thread::sleep_for(1ms);
  const double stop_ms = static_cast<double>(returned.load() - cancel_at.load()) / 1e6;
  EXPECT_LT(stop_ms, 100.0) << "amesh::adapt returned " << stop_ms << " ms after the cancel";
  RecordProperty("cancel_stop_ms", std::to_string(stop_ms));
  ASSERT_TRUE(slot_freed(ts, cancel_at.load()));
  auto next = c.adapt(testing::square_job("uniform", {{"h", 0.1}}), {}, in(30s));
  ASSERT_TRUE(next) << next.error().to_string();
  EXPECT_EQ(calls.load(), 2);
}

TEST(ServiceReal, DeadlineStopsTheRealGeneratorWithin100ms) {
  std::atomic<std::int64_t> returned{0};
  std::atomic<int> calls{0};
  TestServer ts(testing::service_options(timed_real_adapt(&returned, &calls), 1, 0));
  auto c = ts.client();
  const auto deadline = in(400ms);
  auto r = c.adapt(testing::square_job("chi", {{"scale", 64}}), {}, deadline);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::DEADLINE_EXCEEDED);
  for (int k = 0; k < 2000 && returned.load() == 0; ++k) std::this_thread::sleep_for(1ms);
  const auto sys_now = std::chrono::system_clock::now();
  const std::int64_t deadline_steady =
      testing::steady_ns() -
      std::chrono::duration_cast<std::chrono::nanoseconds>(sys_now - deadline).count();
  const double late_ms = static_cast<double>(returned.load() - deadline_steady) / 1e6;
  EXPECT_LT(late_ms, 100.0) << "amesh::adapt returned " << late_ms << " ms after the deadline";
  ASSERT_TRUE(slot_freed(ts, deadline_steady));
  auto next = c.adapt(testing::square_job("uniform", {{"h", 0.1}}), {}, in(30s));
  ASSERT_TRUE(next) << next.error().to_string();
}

}  // namespace
}  // namespace amesh::server
