// Hostile clients: hundreds of idle Adapt and reflection streams (with and without the token)
// hold no server thread and do not keep good calls out; slowloris uploads are ended by the idle
// timeout and give their slot back; the server's maximum call duration ends a long call; an
// admission slot stays taken until a cancelled worker has really stopped.
#include <future>
#include <iostream>
#include <thread>

#include <gmock/gmock.h>
#include <grpcpp/create_channel.h>
#include <gtest/gtest.h>

#include "grpc/reflection/v1alpha/reflection.grpc.pb.h"
#include "support/raw_streams.h"
#include "support/test_support.h"

namespace amesh::server {
namespace {

using namespace std::chrono_literals;
using testing::BlockingProbe;
using ::testing::HasSubstr;
using testing::TestServer;
namespace refl = grpc::reflection::v1alpha;
using Clock = std::chrono::steady_clock;
using AdaptStreams = testing::IdleStreams<v1::AdaptRequest, v1::AdaptEvent>;
using ReflectionStreams =
    testing::IdleStreams<refl::ServerReflectionRequest, refl::ServerReflectionResponse>;

constexpr const char* kToken = "hostile-test-token";
// Threads the server may add for any number of idle streams: gRPC's own executor may grow by a
// few, nothing per stream.
constexpr int kThreadMargin = 12;

std::chrono::system_clock::time_point in(std::chrono::milliseconds d) {
  return std::chrono::system_clock::now() + d;
}

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The header message of a small job (what a slowloris client sends before going quiet).
v1::AdaptRequest header_message() {
  v1::AdaptRequest first;
  client::for_each_request(testing::square_job(), [&](const v1::AdaptRequest& m) {
    first = m;
    return false;
  });
  return first;
}

// The unit square scaled by 2: a job the fakes below tell apart from the unit square.
client::Job big_square_job() {
  client::Job job = testing::square_job();
  for (double& v : job.mesh.xy) v *= 2.0;
  return job;
}

// `unit` for jobs on the unit square, `big` for big_square_job() (by the domain, not by the
// order of the calls, which a slow machine may change).
AdaptFn by_domain(AdaptFn unit, AdaptFn big) {
  return [unit, big](const AdaptInput& in, const AdaptOptions& o, const ProgressFn& p,
                     const CancelFn& c) {
    Vec2 lo, hi;
    in.domain.bounds(lo, hi);
    return hi.x > 1.5 ? big(in, o, p, c) : unit(in, o, p, c);
  };
}

bool wait_for_in_flight(TestServer& ts, int n) {
  for (int i = 0; i < 10000 && ts.server().service().in_flight() < n; ++i)
    std::this_thread::sleep_for(1ms);
  return ts.server().service().in_flight() >= n;
}

ServiceOptions hostile_options(std::chrono::milliseconds idle) {
  auto o = testing::service_options(testing::fake_grid_adapt(3), 2, 2);
  o.auth_token = kToken;
  o.upload_idle_timeout = idle;
  return o;
}

// Warms up every lazily started thread (server and client side) with one call of each kind.
void warm_up(TestServer& ts, const std::shared_ptr<grpc::Channel>& ch) {
  ASSERT_TRUE(ts.client(kToken).adapt(testing::square_job(), {}, in(10s)));
  ASSERT_TRUE(ts.client(kToken).capabilities(in(10s)));
  AdaptStreams a;
  ReflectionStreams r;
  auto stub = v1::MeshAdapter::NewStub(ch);
  auto rstub = refl::ServerReflection::NewStub(ch);
  a.open([&](grpc::ClientContext* c, AdaptStreams::Stream* s) { stub->async()->Adapt(c, s); });
  r.open([&](grpc::ClientContext* c, ReflectionStreams::Stream* s) {
    rstub->async()->ServerReflectionInfo(c, s);
  });
  ASSERT_TRUE(a.wait_done(1, 10s));
  ASSERT_TRUE(r.wait_done(1, 10s));
}

TEST(HostileClients, IdleStreamsWithoutATokenHoldNoThread) {
  TestServer ts(hostile_options(30s));
  auto ch = grpc::CreateChannel(ts.target(), grpc::InsecureChannelCredentials());
  warm_up(ts, ch);
  const int before = testing::thread_count();

  auto stub = v1::MeshAdapter::NewStub(ch);
  auto rstub = refl::ServerReflection::NewStub(ch);
  AdaptStreams adapt;
  ReflectionStreams reflection;
  const v1::AdaptRequest header = header_message();
  for (int i = 0; i < 500; ++i) {
    adapt.open([&](grpc::ClientContext* c, AdaptStreams::Stream* s) { stub->async()->Adapt(c, s); },
               {}, i % 2 == 0 ? std::optional(header) : std::nullopt);
    reflection.open([&](grpc::ClientContext* c, ReflectionStreams::Stream* s) {
      rstub->async()->ServerReflectionInfo(c, s);
    });
  }

  // A good call is served at once, whatever the idle streams do.
  const auto t0 = Clock::now();
  auto good = ts.client(kToken).adapt(testing::square_job(), {}, in(10s));
  const double good_ms = ms_since(t0);
  ASSERT_TRUE(good) << good.error().to_string();
  EXPECT_LT(good_ms, 2000.0);
  auto caps = ts.client(kToken).capabilities(in(10s));
  ASSERT_TRUE(caps) << caps.error().to_string();
  const int during = testing::thread_count();
  EXPECT_LE(during, before + kThreadMargin) << "threads before " << before << ", during " << during;

  // Every stream was refused, none is left open.
  ASSERT_TRUE(adapt.wait_done(500, 20s)) << adapt.done();
  ASSERT_TRUE(reflection.wait_done(500, 20s)) << reflection.done();
  EXPECT_EQ(adapt.count(grpc::StatusCode::UNAUTHENTICATED), 500);
  EXPECT_EQ(reflection.count(grpc::StatusCode::UNAUTHENTICATED), 500);
  EXPECT_EQ(ts.server().service().in_flight(), 0);
  RecordProperty("threads_before", before);
  RecordProperty("threads_with_1000_streams", during);
  RecordProperty("good_call_ms", std::to_string(good_ms));
  std::cout << "threads: " << before << " before, " << during << " with 1000 streams; good call "
            << good_ms << " ms\n";
}

TEST(HostileClients, IdleStreamsWithATokenHoldNoThread) {
  TestServer ts(hostile_options(1500ms));
  auto ch = grpc::CreateChannel(ts.target(), grpc::InsecureChannelCredentials());
  warm_up(ts, ch);
  const int before = testing::thread_count();

  auto stub = v1::MeshAdapter::NewStub(ch);
  auto rstub = refl::ServerReflection::NewStub(ch);
  AdaptStreams adapt;
  ReflectionStreams reflection;
  const v1::AdaptRequest header = header_message();
  const auto opened = Clock::now();
  for (int i = 0; i < 500; ++i) {
    adapt.open([&](grpc::ClientContext* c, AdaptStreams::Stream* s) { stub->async()->Adapt(c, s); },
               kToken, i % 2 == 0 ? std::optional(header) : std::nullopt);
    reflection.open(
        [&](grpc::ClientContext* c, ReflectionStreams::Stream* s) {
          rstub->async()->ServerReflectionInfo(c, s);
        },
        kToken);
  }
  // 2 workers + 2 queue slots: four uploads are admitted and wait, the rest are refused.
  ASSERT_TRUE(adapt.wait_done(496, 20s)) << adapt.done();
  EXPECT_EQ(adapt.count(grpc::StatusCode::RESOURCE_EXHAUSTED, "server busy"), 496);
  EXPECT_EQ(ts.server().service().in_flight(), 4);

  // Calls that need no slot are served at once; the thread count does not follow the streams.
  const auto t0 = Clock::now();
  auto caps = ts.client(kToken).capabilities(in(10s));
  const double caps_ms = ms_since(t0);
  ASSERT_TRUE(caps) << caps.error().to_string();
  EXPECT_LT(caps_ms, 2000.0);
  EXPECT_EQ(*ts.client().health("", in(10s)), client::HealthStatus::kServing);
  const int during = testing::thread_count();
  EXPECT_LE(during, before + kThreadMargin) << "threads before " << before << ", during " << during;
  EXPECT_EQ(reflection.done(), 0);  // the authenticated reflection streams are still open

  // The idle timeout ends the four admitted uploads and frees their slots.
  ASSERT_TRUE(adapt.wait_done(500, 20s)) << adapt.done();
  EXPECT_EQ(adapt.count(grpc::StatusCode::DEADLINE_EXCEEDED, "--upload-idle-timeout"), 4);
  EXPECT_GE(
      std::chrono::duration<double>(adapt.last_done(grpc::StatusCode::DEADLINE_EXCEEDED) - opened)
          .count(),
      1.4);
  ASSERT_TRUE(ts.server().service().wait_idle(5s));
  const auto t1 = Clock::now();
  auto good = ts.client(kToken).adapt(testing::square_job(), {}, in(10s));
  const double good_ms = ms_since(t1);
  ASSERT_TRUE(good) << good.error().to_string();
  EXPECT_LT(good_ms, 2000.0);
  reflection.cancel_all();
  RecordProperty("threads_before", before);
  RecordProperty("threads_with_1000_streams", during);
  std::cout << "threads: " << before << " before, " << during
            << " with 4 idle uploads + 500 reflection streams open; capabilities " << caps_ms
            << " ms, good call after the timeout " << good_ms << " ms\n";
}

// Six uploads that send a header (or nothing) and never half-close: the idle timeout ends each
// about 200 ms after its last message, frees its slot, and a drain is not held up by them.
TEST(HostileClients, SlowlorisUploadsAreEndedByTheIdleTimeout) {
  auto opt = testing::service_options(testing::fake_grid_adapt(3), 2, 4);
  opt.upload_idle_timeout = 200ms;
  TestServer ts(opt);
  auto ch = grpc::CreateChannel(ts.target(), grpc::InsecureChannelCredentials());
  auto stub = v1::MeshAdapter::NewStub(ch);
  AdaptStreams s;
  const v1::AdaptRequest header = header_message();
  const auto t0 = Clock::now();
  for (int i = 0; i < 6; ++i)
    s.open([&](grpc::ClientContext* c, AdaptStreams::Stream* r) { stub->async()->Adapt(c, r); }, {},
           i < 3 ? std::optional(header) : std::nullopt);
  ASSERT_TRUE(s.wait_done(6, 10s)) << s.done();
  const double last_ms = std::chrono::duration<double, std::milli>(
                             s.last_done(grpc::StatusCode::DEADLINE_EXCEEDED) - t0)
                             .count();
  EXPECT_EQ(s.count(grpc::StatusCode::DEADLINE_EXCEEDED, "no upload message for 200 ms"), 6);
  EXPECT_GE(last_ms, 190.0);
  EXPECT_LT(last_ms, 2000.0);
  ASSERT_TRUE(ts.server().service().wait_idle(2s));
  auto good = ts.client().adapt(testing::square_job(), {}, in(10s));
  ASSERT_TRUE(good) << good.error().to_string();
  RecordProperty("slowloris_release_ms", std::to_string(last_ms));
  std::cout << "six slowloris uploads ended " << last_ms << " ms after they opened\n";

  // Draining with six quiet uploads open: over after about the idle timeout, not the grace.
  AdaptStreams d;
  for (int i = 0; i < 6; ++i)
    d.open([&](grpc::ClientContext* c, AdaptStreams::Stream* r) { stub->async()->Adapt(c, r); }, {},
           header);
  for (int i = 0; i < 2000 && ts.server().service().in_flight() < 6; ++i)
    std::this_thread::sleep_for(1ms);
  ASSERT_EQ(ts.server().service().in_flight(), 6);
  const auto t1 = Clock::now();
  EXPECT_EQ(ts.server().drain(30s), 0);
  const double drain_ms = ms_since(t1);
  EXPECT_LT(drain_ms, 5000.0);
  std::cout << "drain with six slowloris uploads: " << drain_ms << " ms\n";
}

// A client that uploads a job with a large answer and never reads it: the stall timeout ends
// the call and frees the worker that was cutting the answer.
TEST(HostileClients, AClientThatStopsReadingIsCutOff) {
  // ~40 MB answer for the unit square, a small one for the next call.
  auto opt = testing::service_options(
      by_domain(testing::fake_grid_adapt(999), testing::fake_grid_adapt(2)), 1, 0);
  opt.download_stall_timeout = 300ms;
  TestServer ts(opt);
  auto ch = grpc::CreateChannel(ts.target(), grpc::InsecureChannelCredentials());
  auto stub = v1::MeshAdapter::NewStub(ch);
  std::vector<v1::AdaptRequest> job;
  client::for_each_request(testing::square_job(), [&](const v1::AdaptRequest& m) {
    job.push_back(m);
    return true;
  });
  AdaptStreams s;
  s.open_upload(
      [&](grpc::ClientContext* c, AdaptStreams::Stream* r) { stub->async()->Adapt(c, r); }, job,
      /*read=*/false);
  ASSERT_TRUE(wait_for_in_flight(ts, 1));
  const auto t0 = Clock::now();
  ASSERT_TRUE(ts.server().service().wait_idle(10s)) << "the stalled call still holds its slot";
  const double freed_ms = ms_since(t0);
  EXPECT_LT(freed_ms, 5000.0);
  // The worker is free: the next call is served.
  auto next = ts.client().adapt(big_square_job(), {}, in(60s));
  ASSERT_TRUE(next) << next.error().to_string();
  s.cancel_all();
  std::cout << "stalled download: slot free " << freed_ms << " ms after admission\n";
}

TEST(HostileClients, MaxCallDurationEndsALongAdapt) {
  auto probe = std::make_shared<BlockingProbe>();
  auto opt = testing::service_options(testing::blocking_adapt(probe), 1, 0);
  opt.max_call_duration = 300ms;
  TestServer ts(opt);
  const auto t0 = Clock::now();
  auto r = ts.client().adapt(testing::square_job(), {}, in(30s));
  const double ms = ms_since(t0);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::DEADLINE_EXCEEDED) << r.error().to_string();
  EXPECT_THAT(r.error().message, HasSubstr("--max-call-duration"));
  EXPECT_GE(ms, 290.0);
  EXPECT_LT(ms, 5000.0);
  ASSERT_TRUE(ts.server().service().wait_idle(5s));
  EXPECT_EQ(probe->running.load(), 0);
  EXPECT_EQ(probe->started.load(), 1);
}

// A generator that notices the cancellation but goes on until released (a core slow to stop).
struct StubbornProbe {
  std::atomic<int> started{0}, running{0};
  std::atomic<bool> saw_cancel{false}, release{false};
};
AdaptFn stubborn_adapt(std::shared_ptr<StubbornProbe> p) {
  return [p](const AdaptInput& in, const AdaptOptions& o, const ProgressFn& progress,
             const CancelFn& cancel) -> Expected<AdaptResult> {
    p->started.fetch_add(1);
    p->running.fetch_add(1);
    while (!p->release.load()) {
      if (cancel && cancel()) p->saw_cancel.store(true);
      std::this_thread::sleep_for(500us);
    }
    auto r = testing::fake_grid_adapt(2)(in, o, progress, cancel);
    p->running.fetch_sub(1);
    return r;
  };
}

bool wait_for(const std::function<bool()>& cond, std::chrono::milliseconds timeout = 10s) {
  const auto end = Clock::now() + timeout;
  while (!cond()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

TEST(HostileClients, TheSlotIsHeldUntilTheWorkerStops) {
  auto stubborn = std::make_shared<StubbornProbe>();
  std::atomic<int> n{0};
  auto grid = testing::fake_grid_adapt(2);
  auto first = stubborn_adapt(stubborn);
  AdaptFn fn = [&](const AdaptInput& i, const AdaptOptions& o, const ProgressFn& p,
                   const CancelFn& c) {
    return n.fetch_add(1) == 0 ? first(i, o, p, c) : grid(i, o, p, c);
  };
  TestServer ts(testing::service_options(fn, 1, 1));
  auto c = ts.client();
  std::atomic<bool> stop{false};
  auto fut = std::async(std::launch::async, [&] {
    return c.adapt(testing::square_job(), {}, in(30s), [&] { return stop.load(); });
  });
  ASSERT_TRUE(wait_for([&] { return stubborn->started.load() == 1; }));
  stop.store(true);
  const auto t0 = Clock::now();
  auto r = fut.get();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::CANCELLED);
  EXPECT_LT(ms_since(t0), 1000.0);  // answered at once, the worker still runs
  ASSERT_TRUE(wait_for([&] { return stubborn->saw_cancel.load(); }));
  EXPECT_EQ(stubborn->running.load(), 1);
  EXPECT_EQ(ts.server().service().in_flight(), 1);

  // The next call waits in the queue for the stubborn worker; one more is refused.
  std::atomic<int> queued_events{0};
  auto second = std::async(std::launch::async, [&] {
    return c.adapt(
        testing::square_job(),
        [&](const v1::Progress& p) {
          if (p.stage() == "queued") queued_events.fetch_add(1);
        },
        in(30s));
  });
  ASSERT_TRUE(wait_for([&] { return ts.server().service().queued() == 1; }));
  EXPECT_EQ(ts.server().service().in_flight(), 2);
  auto third = c.adapt(testing::square_job(), {}, in(10s));
  ASSERT_FALSE(third);
  EXPECT_EQ(third.error().code, grpc::StatusCode::RESOURCE_EXHAUSTED);

  stubborn->release.store(true);
  auto r2 = second.get();
  ASSERT_TRUE(r2) << r2.error().to_string();
  EXPECT_GE(queued_events.load(), 1);
  ASSERT_TRUE(ts.server().service().wait_idle(5s));
  EXPECT_EQ(stubborn->running.load(), 0);
  EXPECT_EQ(ts.server().service().queued(), 0);
}

TEST(HostileClients, AfterA50msDeadlineTheNextCallStartsWithin200ms) {
  auto probe = std::make_shared<BlockingProbe>();
  std::atomic<std::int64_t> second_start{0};
  auto grid = testing::fake_grid_adapt(2);
  AdaptFn fn = by_domain(
      testing::blocking_adapt(probe),
      [&](const AdaptInput& i, const AdaptOptions& o, const ProgressFn& p, const CancelFn& c) {
        second_start.store(testing::steady_ns());
        return grid(i, o, p, c);
      });
  TestServer ts(testing::service_options(fn, 1, 1));
  auto c = ts.client();
  const std::int64_t t0 = testing::steady_ns();
  auto r = c.adapt(testing::square_job(), {}, in(50ms));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::DEADLINE_EXCEEDED);
  auto next = c.adapt(big_square_job(), {}, in(10s));
  ASSERT_TRUE(next) << next.error().to_string();
  const double start_ms = static_cast<double>(second_start.load() - t0) / 1e6 - 50.0;
  EXPECT_LT(start_ms, 200.0) << "the next call started " << start_ms << " ms after the deadline";
  std::cout << "next call started " << start_ms << " ms after the 50 ms deadline\n";
}

}  // namespace
}  // namespace amesh::server
