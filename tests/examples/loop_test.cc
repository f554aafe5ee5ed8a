// adapt_loop against a fake server: the complexity schedule, what each Adapt job carries, the
// iteration reports, the settle rule, the transferred fields, and the error paths.
#include "amesh/client/loop.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace amesh::client {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// A fake server: answers each job with a structured grid whose cell count grows with the
// requested complexity (n = round(sqrt(C)) - 1, so N = (n + 1)^2 ~ C) and a transferred copy of
// every field named in transfer_fields (constant 7).
struct FakeServer {
  std::vector<Job> jobs;
  int fail_at = -1;
  Result<AdaptOutput> operator()(const Job& job) {
    jobs.push_back(job);
    if (static_cast<int>(jobs.size()) - 1 == fail_at)
      return Error(grpc::StatusCode::RESOURCE_EXHAUSTED, "busy");
    const double c = job.header.metric().from_field().complexity();
    const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(c))) - 1);
    AdaptOutput out;
    out.mesh = structured_rectangle(n, n);
    for (const std::string& t : job.header.transfer_fields())
      out.fields.push_back({t, std::vector<double>(out.mesh.num_vertices(), 7.0)});
    out.warnings.push_back("fake " + std::to_string(jobs.size()));
    out.report.set_vertices(out.mesh.num_vertices());
    return out;
  }
};

// A solver returning u = x + y and an error of 1 / N.
SolveFn linear_solver(std::vector<std::vector<Field>>* seen = nullptr) {
  return [seen](const SolveInput& in) -> Result<SolveOutput> {
    if (seen) seen->push_back(*in.transferred);
    SolveOutput out;
    Field u{"u", {}};
    for (std::size_t v = 0; v < in.mesh->num_vertices(); ++v)
      u.values.push_back(in.mesh->xy[2 * v] + in.mesh->xy[2 * v + 1]);
    out.fields.push_back(std::move(u));
    out.fields.push_back({"w", std::vector<double>(in.mesh->num_vertices(), 1.0)});
    out.error_estimate = 1.0 / static_cast<double>(in.mesh->num_vertices());
    return out;
  };
}

TEST(StructuredRectangle, CountsBoundaryAndOrientation) {
  const MeshData m = structured_rectangle(3, 2, 0.0, 0.0, 3.0, 1.0);
  EXPECT_EQ(m.num_vertices(), 12u);
  EXPECT_EQ(m.num_triangles(), 12u);
  EXPECT_EQ(m.num_boundary_edges(), 10u);
  EXPECT_THAT(m.corners, ElementsAre(0u, 3u, 11u, 8u));
  EXPECT_THAT(m.boundary_edge_refs, ElementsAre(1, 1, 1, 2, 2, 3, 3, 3, 4, 4));
  EXPECT_DOUBLE_EQ(m.xy[2 * 11], 3.0);
  EXPECT_DOUBLE_EQ(m.xy[2 * 11 + 1], 1.0);
  double area = 0.0;
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const auto* v = &m.triangles[3 * t];
    const double ax = m.xy[2 * v[0]], ay = m.xy[2 * v[0] + 1];
    const double a2 = (m.xy[2 * v[1]] - ax) * (m.xy[2 * v[2] + 1] - ay) -
                      (m.xy[2 * v[2]] - ax) * (m.xy[2 * v[1] + 1] - ay);
    EXPECT_GT(a2, 0.0) << "triangle " << t;
    area += 0.5 * a2;
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
  // The boundary edges form one counter-clockwise loop.
  for (std::size_t e = 0; e + 1 < m.num_boundary_edges(); ++e)
    EXPECT_EQ(m.boundary_edges[2 * e + 1], m.boundary_edges[2 * e + 2]);
  EXPECT_EQ(m.boundary_edges.back(), m.boundary_edges.front());
  EXPECT_EQ(structured_rectangle(0, 4).num_vertices(), 0u);
}

TEST(LoopComplexity, FactorAndSchedule) {
  LoopOptions o;
  o.complexity = 500;
  o.complexity_factor = 2;
  EXPECT_DOUBLE_EQ(loop_complexity(o, 0), 500);
  EXPECT_DOUBLE_EQ(loop_complexity(o, 3), 4000);
  o.complexity_schedule = {100, 300};
  EXPECT_DOUBLE_EQ(loop_complexity(o, 1), 300);
  EXPECT_DOUBLE_EQ(loop_complexity(o, 2), 2000);  // past the schedule: the formula again
}

TEST(AdaptLoop, RunsTheScheduleAndReportsEachIteration) {
  FakeServer server;
  LoopOptions o;
  o.iterations = 4;
  o.complexity = 100;
  o.complexity_factor = 4;
  o.metric.set_norm(2);
  o.metric.set_hmin(1e-5);
  o.metric.set_hmax(0.3);
  o.adapt.set_gradation(1.5);
  o.transfer_fields = {"w"};
  std::vector<IterationReport> reports;
  std::vector<std::vector<Field>> transferred;
  auto r = adapt_loop([&](const Job& j) { return server(j); }, structured_rectangle(4, 4),
                      linear_solver(&transferred), o,
                      [&](const IterationReport& it) { reports.push_back(it); });
  ASSERT_TRUE(r) << r.error().to_string();
  EXPECT_EQ(r->stop_reason, "iterations");
  ASSERT_EQ(server.jobs.size(), 3u);  // 4 solves, 3 adaptations
  ASSERT_EQ(reports.size(), 4u);
  ASSERT_EQ(r->history.size(), 4u);
  // Complexities 100, 400, 1600 -> grids 9x9 (100 vertices), 19x19 (400), 39x39 (1600).
  EXPECT_EQ(reports[0].vertices, 25u);
  EXPECT_EQ(reports[1].vertices, 100u);
  EXPECT_EQ(reports[2].vertices, 400u);
  EXPECT_EQ(reports[3].vertices, 1600u);
  EXPECT_EQ(reports[3].triangles, 2u * 39 * 39);
  EXPECT_DOUBLE_EQ(reports[0].complexity, 0.0);
  EXPECT_DOUBLE_EQ(reports[1].complexity, 100.0);
  EXPECT_DOUBLE_EQ(reports[3].complexity, 1600.0);
  EXPECT_DOUBLE_EQ(reports[2].error_estimate, 1.0 / 400);
  EXPECT_EQ(reports[0].adapt_seconds, 0.0);
  EXPECT_GE(reports[1].adapt_seconds, 0.0);
  EXPECT_THAT(reports[2].warnings, ElementsAre("fake 2"));
  EXPECT_EQ(reports[2].quality.vertices(), 400u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(reports[static_cast<std::size_t>(k)].iteration, k);
  EXPECT_EQ(r->mesh.num_vertices(), 1600u);
  ASSERT_EQ(r->fields.size(), 2u);
  EXPECT_EQ(r->fields[0].values.size(), 1600u);

  // Job k: the mesh solved on k as the background, both fields, the metric from "u".
  const Job& j1 = server.jobs[1];
  EXPECT_EQ(j1.mesh.num_vertices(), 100u);
  EXPECT_EQ(j1.mesh.num_triangles(), 2u * 9 * 9);
  EXPECT_EQ(j1.mesh.num_boundary_edges(), 36u);
  EXPECT_EQ(j1.mesh.corners.size(), 4u);
  ASSERT_EQ(j1.fields.size(), 2u);
  EXPECT_EQ(j1.fields[0].name, "u");
  EXPECT_EQ(j1.fields[0].values.size(), 100u);
  const v1::FieldMetric& fm = j1.header.metric().from_field();
  EXPECT_EQ(fm.field(), "u");
  EXPECT_DOUBLE_EQ(fm.complexity(), 400);
  EXPECT_DOUBLE_EQ(fm.norm(), 2);
  EXPECT_DOUBLE_EQ(fm.hmin(), 1e-5);
  EXPECT_DOUBLE_EQ(fm.hmax(), 0.3);
  EXPECT_DOUBLE_EQ(j1.header.options().gradation(), 1.5);
  EXPECT_THAT(j1.header.transfer_fields(), ElementsAre("w"));
  EXPECT_EQ(j1.header.request_id(), "adapt-loop-1");

  // The solver saw the transferred field from the previous mesh (none the first time).
  ASSERT_EQ(transferred.size(), 4u);
  EXPECT_TRUE(transferred[0].empty());
  ASSERT_EQ(transferred[2].size(), 1u);
  EXPECT_EQ(transferred[2][0].name, "w");
  EXPECT_EQ(transferred[2][0].values.size(), 400u);
  EXPECT_DOUBLE_EQ(transferred[2][0].values[0], 7.0);
}

TEST(AdaptLoop, StopsWhenVerticesAndErrorSettle) {
  FakeServer server;
  LoopOptions o;
  o.iterations = 10;
  o.complexity = 400;
  o.complexity_factor = 1;  // a fixed complexity: the same grid comes back each time
  auto r = adapt_loop([&](const Job& j) { return server(j); }, structured_rectangle(4, 4),
                      linear_solver(), o);
  ASSERT_TRUE(r) << r.error().to_string();
  EXPECT_EQ(r->stop_reason, "settled");
  // 25 -> 400 vertices, then 400 again: settled at the third solve.
  ASSERT_EQ(r->history.size(), 3u);
  EXPECT_EQ(server.jobs.size(), 2u);

  // With the rule off, every iteration runs.
  FakeServer s2;
  o.iterations = 4;
  o.settle_vertices = 0;
  auto all = adapt_loop([&](const Job& j) { return s2(j); }, structured_rectangle(4, 4),
                        linear_solver(), o);
  ASSERT_TRUE(all);
  EXPECT_EQ(all->stop_reason, "iterations");
  EXPECT_EQ(all->history.size(), 4u);
}

TEST(AdaptLoop, UsesTheScheduleAndTheNamedMetricField) {
  FakeServer server;
  LoopOptions o;
  o.iterations = 3;
  o.complexity_schedule = {64, 256};
  o.metric_field = "w";
  auto r = adapt_loop([&](const Job& j) { return server(j); }, structured_rectangle(2, 2),
                      linear_solver(), o);
  ASSERT_TRUE(r);
  ASSERT_EQ(server.jobs.size(), 2u);
  EXPECT_EQ(server.jobs[0].header.metric().from_field().field(), "w");
  EXPECT_DOUBLE_EQ(server.jobs[1].header.metric().from_field().complexity(), 256);
  EXPECT_EQ(r->history.back().vertices, 256u);
}

TEST(AdaptLoop, ErrorsEndTheLoop) {
  FakeServer server;
  server.fail_at = 1;
  LoopOptions o;
  o.iterations = 5;
  int solves = 0;
  auto counting = [&](const SolveInput& in) {
    ++solves;
    return linear_solver()(in);
  };
  auto busy =
      adapt_loop([&](const Job& j) { return server(j); }, structured_rectangle(2, 2), counting, o);
  ASSERT_FALSE(busy);
  EXPECT_EQ(busy.error().code, grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(solves, 2);

  auto failing = [](const SolveInput&) -> Result<SolveOutput> {
    return Error(grpc::StatusCode::INTERNAL, "singular");
  };
  auto bad_solve =
      adapt_loop([&](const Job& j) { return server(j); }, structured_rectangle(2, 2), failing, o);
  ASSERT_FALSE(bad_solve);
  EXPECT_EQ(bad_solve.error().message, "singular");

  auto short_field = [](const SolveInput&) -> Result<SolveOutput> {
    SolveOutput out;
    out.fields.push_back({"u", {1.0, 2.0}});
    return out;
  };
  auto bad_size = adapt_loop([&](const Job& j) { return server(j); }, structured_rectangle(2, 2),
                             short_field, o);
  ASSERT_FALSE(bad_size);
  EXPECT_EQ(bad_size.error().code, grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(bad_size.error().message, HasSubstr("'u' has 2 values for 9 vertices"));

  o.metric_field = "nope";
  auto no_field = adapt_loop([&](const Job& j) { return server(j); }, structured_rectangle(2, 2),
                             linear_solver(), o);
  ASSERT_FALSE(no_field);
  EXPECT_THAT(no_field.error().message, HasSubstr("no solver field named 'nope'"));
  o.metric_field.clear();

  o.transfer_fields = {"v"};
  auto no_transfer = adapt_loop([&](const Job& j) { return server(j); }, structured_rectangle(2, 2),
                                linear_solver(), o);
  ASSERT_FALSE(no_transfer);
  EXPECT_THAT(no_transfer.error().message, HasSubstr("transfer field 'v'"));
  o.transfer_fields.clear();

  o.iterations = 0;
  auto zero = adapt_loop([&](const Job& j) { return server(j); }, structured_rectangle(2, 2),
                         linear_solver(), o);
  ASSERT_FALSE(zero);
  EXPECT_EQ(zero.error().code, grpc::StatusCode::INVALID_ARGUMENT);

  o.iterations = 2;
  auto empty = adapt_loop([&](const Job& j) { return server(j); }, MeshData{}, linear_solver(), o);
  ASSERT_FALSE(empty);
  EXPECT_THAT(empty.error().message, HasSubstr("no triangles"));

  o.complexity = -1;
  auto negative = adapt_loop([&](const Job& j) { return server(j); }, structured_rectangle(2, 2),
                             linear_solver(), o);
  ASSERT_FALSE(negative);
  EXPECT_THAT(negative.error().message, HasSubstr("not a positive number"));
}

TEST(AdaptLoop, OneIterationOnlySolves) {
  FakeServer server;
  LoopOptions o;
  o.iterations = 1;
  auto r = adapt_loop([&](const Job& j) { return server(j); }, structured_rectangle(3, 3),
                      linear_solver(), o);
  ASSERT_TRUE(r);
  EXPECT_TRUE(server.jobs.empty());
  EXPECT_EQ(r->history.size(), 1u);
  EXPECT_EQ(r->mesh.num_vertices(), 16u);
}

}  // namespace
}  // namespace amesh::client
