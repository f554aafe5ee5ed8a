// Slow (ctest label "slow"; about a minute in a release build): a real ~1M-vertex result — chi
// with eps/170 — streamed through the server in chunks, bit-identical to the in-process
// pipeline. Skipped unless AMESH_SLOW_TESTS=1, so that the default suite stays fast:
//   AMESH_SLOW_TESTS=1 ctest --test-dir build -L slow
#include <cstdlib>

#include <gtest/gtest.h>

#include "amesh/server/local.h"
#include "support/test_support.h"

namespace amesh::server {
namespace {

TEST(ServiceSlow, MillionVertexChiStreamsAndMatchesLocal) {
  const char* slow = std::getenv("AMESH_SLOW_TESTS");
  if (slow == nullptr || std::string(slow) != "1")
    GTEST_SKIP() << "slow test: set AMESH_SLOW_TESTS=1 to run it";
  auto opt = testing::service_options({}, 1, 0);
  opt.limits.max_vertices = 5'000'000;
  testing::TestServer ts(opt);
  const client::Job job = testing::square_job("chi", {{"scale", 170}});
  auto remote =
      ts.client().adapt(job, {}, std::chrono::system_clock::now() + std::chrono::minutes(10));
  ASSERT_TRUE(remote) << remote.error().to_string();
  EXPECT_GT(remote->mesh.num_vertices(), 800'000u);
  EXPECT_TRUE(remote->report.validity().ok()) << remote->report.validity().first_problem();
  // Chunked: every message well under gRPC's 4 MiB limit.
  EXPECT_GT(remote->stats.messages_received, 100u);
  EXPECT_LT(remote->stats.bytes_received / remote->stats.messages_received, 1u << 20);
  LocalOptions lo;
  lo.limits = opt.limits;
  auto local = adapt_in_process(job, lo);
  ASSERT_TRUE(local) << local.error().to_string();
  EXPECT_EQ(remote->mesh, local->mesh);
  RecordProperty("vertices", std::to_string(remote->mesh.num_vertices()));
  RecordProperty("remote_seconds", std::to_string(remote->stats.seconds));
}

}  // namespace
}  // namespace amesh::server
