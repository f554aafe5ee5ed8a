// The client library alone (it links amesh_client, the proto and gRPC only, no mesher): chunked
// upload shapes, reassembly and its consistency checks, rich error decoding, connect() from
// files, and round-robin over two addresses against a small fake MeshAdapter service.
#include "amesh/client/client.h"

#include <atomic>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <grpcpp/server.h>
#include <grpcpp/server_builder.h>
#include <gtest/gtest.h>

#include "amesh/client/connection.h"
#include "amesh/client/geometry_text.h"
#include "amesh/client/loop.h"
#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"

namespace amesh::client {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

Job square() {
  Job job;
  job.mesh.xy = {0, 0, 1, 0, 1, 1, 0, 1};
  job.mesh.boundary_edges = {0, 1, 1, 2, 2, 3, 3, 0};
  job.mesh.boundary_edge_refs = {1, 2, 3, 4};
  job.mesh.corners = {0, 1, 2, 3};
  job.header.mutable_metric()->mutable_analytic()->set_name("uniform");
  return job;
}

std::vector<v1::AdaptRequest> messages(const Job& job) {
  std::vector<v1::AdaptRequest> out;
  for_each_request(job, [&](const v1::AdaptRequest& m) {
    out.push_back(m);
    return true;
  });
  return out;
}

TEST(Upload, HeaderCountsAndOrder) {
  Job job = square();
  job.fields.push_back({"u", {1, 2, 3, 4}});
  job.header.set_num_vertices(999);  // overwritten from the arrays
  const auto m = messages(job);
  ASSERT_EQ(m.size(), 5u);
  ASSERT_TRUE(m[0].has_header());
  EXPECT_EQ(m[0].header().num_vertices(), 4u);
  EXPECT_EQ(m[0].header().num_triangles(), 0u);
  EXPECT_EQ(m[0].header().num_boundary_edges(), 4u);
  EXPECT_EQ(m[0].header().num_corners(), 4u);
  ASSERT_EQ(m[0].header().field_names_size(), 1);
  EXPECT_EQ(m[0].header().field_names(0), "u");
  EXPECT_EQ(m[0].header().metric().analytic().name(), "uniform");
  EXPECT_TRUE(m[1].has_vertices());
  EXPECT_TRUE(m[2].has_boundary_edges());
  EXPECT_EQ(m[2].boundary_edges().refs_size(), 4);
  EXPECT_TRUE(m[3].has_corners());
  EXPECT_TRUE(m[4].has_field());
  EXPECT_EQ(m[4].field().values_size(), 4);
}

TEST(Upload, ChunksStayUnderTheBudget) {
  Job job;
  const std::size_t n = 100'000;
  for (std::size_t i = 0; i < n; ++i) {
    job.mesh.xy.push_back(static_cast<double>(i));
    job.mesh.xy.push_back(-static_cast<double>(i));
  }
  job.mesh.vertex_refs.assign(n, -7);  // negative refs: 10-byte varints, the worst case
  job.metric.assign(3 * n, 1.0);
  job.fields.push_back({"p", std::vector<double>(n, 0.5)});
  job.upload_chunk_bytes = 64 * 1024;
  std::size_t vertices = 0, tensors = 0, values = 0, count = 0, bytes = 0;
  const bool ok = for_each_request(job, [&](const v1::AdaptRequest& m) {
    ++count;
    bytes += m.ByteSizeLong();
    EXPECT_LE(m.ByteSizeLong(), 64u * 1024 + 64) << "message " << count;
    if (m.has_vertices()) {
      EXPECT_EQ(m.vertices().refs_size() * 2, m.vertices().xy_size());
      vertices += static_cast<std::size_t>(m.vertices().xy_size()) / 2;
    }
    if (m.has_metric()) tensors += static_cast<std::size_t>(m.metric().m_size()) / 3;
    if (m.has_field()) values += static_cast<std::size_t>(m.field().values_size());
    return true;
  });
  EXPECT_TRUE(ok);
  EXPECT_EQ(vertices, n);
  EXPECT_EQ(tensors, n);
  EXPECT_EQ(values, n);
  // Well filled: ~5.8 MB in about 5.8 MB / 64 KiB messages, not thousands of small ones.
  EXPECT_GT(bytes, 5'000'000u);
  EXPECT_LT(count, 2 * bytes / (64 * 1024) + 8);
}

TEST(Upload, StopsWhenTheSinkRefuses) {
  int calls = 0;
  EXPECT_FALSE(for_each_request(square(), [&](const v1::AdaptRequest&) { return ++calls < 2; }));
  EXPECT_EQ(calls, 2);
}

// A well-formed answer: header, one mesh chunk, report.
std::vector<v1::AdaptEvent> answer() {
  std::vector<v1::AdaptEvent> ev(4);
  auto* r = ev[0].mutable_result();
  r->set_request_id("id-1");
  r->set_num_vertices(3);
  r->set_num_triangles(1);
  r->set_num_boundary_edges(3);
  r->add_field_names("u");
  r->add_warnings("w");
  auto* m = ev[1].mutable_mesh();
  for (double v : {0.0, 0.0, 1.0, 0.0, 0.0, 1.0}) m->add_xy(v);
  for (std::uint32_t v : {0u, 1u, 2u}) m->add_triangles(v);
  for (std::uint32_t v : {0u, 1u, 1u, 2u, 2u, 0u}) m->add_boundary_edges(v);
  auto* f = ev[2].mutable_field();
  f->set_name("u");
  for (double v : {1.0, 2.0, 3.0}) f->add_values(v);
  ev[3].mutable_report()->set_vertices(3);
  return ev;
}

TEST(Reassembly, RebuildsTheOutput) {
  int progress = 0;
  ResultAssembler a([&](const v1::Progress&) { ++progress; });
  v1::AdaptEvent p;
  p.mutable_progress()->set_stage("insert");
  ASSERT_TRUE(a.add(p));
  for (const auto& e : answer()) ASSERT_TRUE(a.add(e));
  auto out = a.finish();
  ASSERT_TRUE(out) << out.error().to_string();
  EXPECT_EQ(progress, 1);
  EXPECT_EQ(out->request_id, "id-1");
  EXPECT_EQ(out->mesh.xy, (std::vector<double>{0, 0, 1, 0, 0, 1}));
  EXPECT_EQ(out->mesh.triangles, (std::vector<std::uint32_t>{0, 1, 2}));
  ASSERT_EQ(out->fields.size(), 1u);
  EXPECT_EQ(out->fields[0].values, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(out->warnings, std::vector<std::string>{"w"});
  EXPECT_EQ(out->report.vertices(), 3u);
}

TEST(Reassembly, InconsistentAnswersAreDataLoss) {
  auto ev = answer();
  {  // a chunk before the header
    ResultAssembler a;
    auto r = a.add(ev[1]);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, grpc::StatusCode::DATA_LOSS);
  }
  {  // more vertices than announced
    ResultAssembler a;
    ASSERT_TRUE(a.add(ev[0]));
    ASSERT_TRUE(a.add(ev[1]));
    auto r = a.add(ev[1]);
    ASSERT_FALSE(r);
    EXPECT_THAT(r.error().message, HasSubstr("more vertices"));
  }
  {  // no report
    ResultAssembler a;
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(a.add(ev[static_cast<std::size_t>(i)]));
    auto r = a.finish();
    ASSERT_FALSE(r);
    EXPECT_THAT(r.error().message, HasSubstr("quality report"));
  }
  {  // a field that was not announced
    ResultAssembler a;
    ASSERT_TRUE(a.add(ev[0]));
    v1::AdaptEvent f;
    f.mutable_field()->set_name("v");
    EXPECT_FALSE(a.add(f));
  }
  {  // too few triangles
    ResultAssembler a;
    ev[0].mutable_result()->set_num_triangles(2);
    for (const auto& e : ev) ASSERT_TRUE(a.add(e));
    auto r = a.finish();
    ASSERT_FALSE(r);
    EXPECT_THAT(r.error().message, HasSubstr("triangles: received 3 values, announced 6"));
  }
  {  // anything after the report
    ResultAssembler a;
    for (const auto& e : answer()) ASSERT_TRUE(a.add(e));
    EXPECT_FALSE(a.add(answer()[3]));
  }
}

TEST(Errors, DecodesBadRequestAndQuotaFailure) {
  google::rpc::BadRequest br;
  auto* v = br.add_field_violations();
  v->set_field("vertices.xy[3]");
  v->set_description("NaN");
  google::rpc::QuotaFailure qf;
  auto* q = qf.add_violations();
  q->set_subject("max_vertices");
  q->set_description("too many");
  google::rpc::Status rich;
  rich.set_code(3);
  rich.add_details()->PackFrom(br);
  rich.add_details()->PackFrom(qf);
  const grpc::Status st(grpc::StatusCode::INVALID_ARGUMENT, "vertices.xy[3]: NaN",
                        rich.SerializeAsString());
  const Error e = Error::from_status(st);
  EXPECT_EQ(e.code, grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(e.to_string(), "INVALID_ARGUMENT: vertices.xy[3]: NaN");
  ASSERT_EQ(e.violations.size(), 1u);
  EXPECT_EQ(e.violations[0].field, "vertices.xy[3]");
  ASSERT_EQ(e.quota_violations.size(), 1u);
  EXPECT_EQ(e.quota_violations[0].field, "max_vertices");
  // Garbage details are ignored, not fatal.
  const Error g = Error::from_status(grpc::Status(grpc::StatusCode::INTERNAL, "x", "\xff\xfe"));
  EXPECT_TRUE(g.violations.empty());
  EXPECT_EQ(g.code_name(), "INTERNAL");
}

TEST(Connect, FileProblemsAreReported) {
  Connection c;
  c.token_file = "/nonexistent/token";
  auto r = connect(c);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(r.error().message, HasSubstr("/nonexistent/token"));

  const auto dir = std::filesystem::temp_directory_path() / "amesh-client-test";
  std::filesystem::create_directories(dir);
  std::ofstream((dir / "empty").string()) << "  \n";
  c.token_file = (dir / "empty").string();
  r = connect(c);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::INVALID_ARGUMENT);

  Connection d;
  d.tls_cert = "cert.pem";
  r = connect(d);
  ASSERT_FALSE(r);
  EXPECT_THAT(r.error().message, HasSubstr("--tls-key"));
  std::filesystem::remove_all(dir);
}

// A minimal MeshAdapter that answers every Adapt with a fixed triangle, counting its calls and
// checking the token.
class FakeAdapter final : public v1::MeshAdapter::Service {
 public:
  std::atomic<int> calls{0};
  grpc::Status Adapt(grpc::ServerContext* ctx,
                     grpc::ServerReaderWriter<v1::AdaptEvent, v1::AdaptRequest>* stream) override {
    ++calls;
    const auto md = ctx->client_metadata();
    auto it = md.find("authorization");
    last_auth = it == md.end() ? "" : std::string(it->second.data(), it->second.size());
    v1::AdaptRequest req;
    while (stream->Read(&req)) {
    }
    for (const auto& e : answer()) stream->Write(e);
    return grpc::Status::OK;
  }
  std::string last_auth;
};

struct FakeServer {
  FakeAdapter service;
  std::unique_ptr<grpc::Server> server;
  int port = 0;
  FakeServer() {
    grpc::ServerBuilder b;
    b.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
    b.RegisterService(&service);
    server = b.BuildAndStart();
  }
  ~FakeServer() { server->Shutdown(std::chrono::system_clock::now()); }
};

TEST(Client, RoundRobinOverTwoAddresses) {
  FakeServer a, b;
  ASSERT_GT(a.port, 0);
  ASSERT_GT(b.port, 0);
  ClientOptions o;
  o.bearer_token = "tok";
  Client c("ipv4:127.0.0.1:" + std::to_string(a.port) + ",127.0.0.1:" + std::to_string(b.port), o);
  for (int i = 0; i < 10; ++i) {
    auto r = c.adapt(square(), {}, std::chrono::system_clock::now() + 10s);
    ASSERT_TRUE(r) << r.error().to_string();
    EXPECT_EQ(r->mesh.num_vertices(), 3u);
    EXPECT_GT(r->stats.bytes_sent, 0u);
    EXPECT_GT(r->stats.bytes_received, 0u);
  }
  EXPECT_EQ(a.service.calls + b.service.calls, 10);
  EXPECT_GE(a.service.calls.load(), 3);
  EXPECT_GE(b.service.calls.load(), 3);
  EXPECT_EQ(a.service.last_auth, "Bearer tok");
}

TEST(Client, UnreachableServerIsUnavailable) {
  Client c("127.0.0.1:1");
  auto r = c.adapt(square(), {}, std::chrono::system_clock::now() + 2s);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::UNAVAILABLE) << r.error().to_string();
  auto h = c.health("", std::chrono::system_clock::now() + 2s);
  ASSERT_FALSE(h);
}

TEST(GeometryText, ParsesEveryStatement) {
  auto g = parse_geometry(
      "point a 0 0   # corners\n"
      "point b 2 0\npoint c 2 1\npoint d 0 1\npoint m 1 1.5\n"
      "point p 0.5 0.4\npoint q 0.7 0.6\npoint r 0.6 0.7\n"
      "\n"
      "segment a b 1\nsegment b c 2\narc c m d 3\nsegment d a 4\n"
      "circle 1.5 0.5 0.2 5\n"
      "spline p q r p 6\n",
      "x.geom");
  ASSERT_TRUE(g.has_value()) << g.error().to_string();
  ASSERT_EQ(g->loops_size(), 3);
  ASSERT_EQ(g->loops(0).curves_size(), 4);
  const v1::GeometryCurve::Arc& arc = g->loops(0).curves(2).arc();
  EXPECT_EQ(g->loops(0).curves(2).ref(), 3);
  // The circle through (2, 1), (1, 1.5), (0, 1): centre (1, 0.25), radius 1.25, counter-clockwise.
  EXPECT_NEAR(arc.cx(), 1.0, 1e-15);
  EXPECT_NEAR(arc.cy(), 0.25, 1e-15);
  EXPECT_NEAR(arc.radius(), 1.25, 1e-15);
  EXPECT_GT(arc.sweep(), 0);
  EXPECT_NEAR(arc.cx() + arc.radius() * std::cos(arc.start() + arc.sweep()), 0.0, 1e-15);
  EXPECT_EQ(g->loops(1).curves(0).arc().radius(), 0.2);
  const v1::GeometryCurve::Spline& sp = g->loops(2).curves(0).spline();
  EXPECT_TRUE(sp.closed());
  EXPECT_EQ(sp.xy_size(), 6);  // the repeated first point is dropped
  EXPECT_EQ(g->loops(2).curves(0).ref(), 6);
}

TEST(GeometryText, ErrorsNameTheFileAndLine) {
  const std::string pts = "point 1 0 0\npoint 2 1 0\npoint 3 1 1\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"point 1 0 0\nbogus 1 2\n", "f.geom:2: unknown statement 'bogus'"},
      {"point 1 0 zero\n", "f.geom:1: point 1: coordinates must be finite numbers"},
      {"point 1 0 0\npoint 1 1 1\n", "f.geom:2: point '1' is defined twice"},
      {pts + "segment 1 9 1\n", "f.geom:4: unknown point '9'"},
      {pts + "segment 1 2 x\n", "f.geom:4: segment: ref 'x' is not a 32-bit integer"},
      {pts + "segment 1 2 1\nsegment 3 1 2\n", "f.geom:5: the curve starts at point '3'"},
      {pts + "segment 1 2 1\nsegment 2 3 2\n",
       "f.geom:5: the loop started at line 4 is not closed"},
      {pts + "segment 1 2 1\ncircle 0 0 1 2\n", "f.geom:5: circle: a circle is a loop by itself"},
      {pts + "circle 0 0 -1 2\n", "f.geom:4: circle: the radius must be > 0"},
      {pts + "point 4 2 0\narc 1 2 4 1\n", "f.geom:5: arc: the three points are collinear"},
      {pts + "spline 1 2 2 3 1\n", "f.geom:4: spline: points '2' and '2' coincide"},
      {pts + "segment 1 1 1\n", "f.geom:4: segment: its two points coincide"},
      {"# nothing\n", "f.geom:1: no curves"},
  };
  for (const auto& [text, want] : cases) {
    auto g = parse_geometry(text, "f.geom");
    ASSERT_FALSE(g.has_value()) << text;
    EXPECT_EQ(g.error().code, grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(g.error().message, HasSubstr(want)) << text;
  }
  auto missing = read_geometry_file("/nonexistent/x.geom");
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().code, grpc::StatusCode::NOT_FOUND);
}

TEST(GeometryText, TheLoopSendsTheGeometryWithEveryCall) {
  LoopOptions opt;
  auto g = parse_geometry("circle 0.5 0.5 0.3 5\n", "c.geom");
  ASSERT_TRUE(g.has_value());
  opt.geometry = *g;
  MeshData mesh = structured_rectangle(2, 2, 0, 0, 1, 1);
  const std::vector<Field> fields = {{"u", std::vector<double>(mesh.num_vertices(), 1.0)}};
  for (int k = 0; k < 3; ++k) {
    auto job = make_adapt_job(mesh, fields, opt, 100.0, k);
    ASSERT_TRUE(job.has_value()) << job.error().to_string();
    EXPECT_EQ(job->header.geometry().SerializeAsString(), g->SerializeAsString());
    const auto msgs = messages(*job);
    ASSERT_FALSE(msgs.empty());
    EXPECT_EQ(msgs[0].header().geometry().SerializeAsString(), g->SerializeAsString());
  }
  opt.geometry.Clear();
  auto bare = make_adapt_job(mesh, fields, opt, 100.0, 0);
  ASSERT_TRUE(bare.has_value());
  EXPECT_FALSE(bare->header.has_geometry());
}

}  // namespace
}  // namespace amesh::client
