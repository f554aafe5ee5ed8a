// UploadAssembler: every wire-level bad-input class gives the right code and names the field
// (message and google.rpc details); a good upload survives chunking unchanged.
#include "amesh/server/upload.h"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "amesh/client/error.h"
#include "amesh/client/geometry_text.h"
#include "amesh/client/job.h"
#include "amesh/generate/adapt.h"
#include "amesh/server/pipeline.h"
#include "support/test_support.h"

namespace amesh::server {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::vector<v1::AdaptRequest> messages_of(const client::Job& job) {
  std::vector<v1::AdaptRequest> out;
  client::for_each_request(job, [&](const v1::AdaptRequest& m) {
    out.push_back(m);
    return true;
  });
  return out;
}

grpc::Status assemble(const std::vector<v1::AdaptRequest>& msgs, const Limits& limits = {},
                      Upload* up = nullptr) {
  UploadAssembler a(limits);
  for (const auto& m : msgs) {
    grpc::Status s = a.add(m);
    if (!s.ok()) return s;
  }
  grpc::Status s = a.finish();
  if (s.ok() && up) *up = a.take();
  return s;
}

grpc::Status assemble(const client::Job& job, const Limits& limits = {}) {
  return assemble(messages_of(job), limits);
}

// INVALID_ARGUMENT whose message starts with `field` and whose BadRequest names it.
void expect_bad(const grpc::Status& s, const std::string& field, const std::string& words = {}) {
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
  EXPECT_THAT(s.error_message(), StartsWith(field + ":"));
  if (!words.empty()) {
    EXPECT_THAT(s.error_message(), HasSubstr(words));
  }
  const client::Error e = client::Error::from_status(s);
  ASSERT_EQ(e.violations.size(), 1u) << s.error_message();
  EXPECT_EQ(e.violations[0].field, field);
}

TEST(Upload, GoodUploadSurvivesSmallChunks) {
  client::Job job = testing::grid_job(20, 0.1);
  job.mesh.vertex_refs.assign(job.mesh.num_vertices(), 7);
  job.mesh.triangle_refs.assign(job.mesh.num_triangles(), -3);
  job.fields.push_back({"u", std::vector<double>(job.mesh.num_vertices(), 0.25)});
  job.header.add_transfer_fields("u");
  job.upload_chunk_bytes = 1024;  // many chunks per array
  const auto msgs = messages_of(job);
  EXPECT_GT(msgs.size(), 20u);
  for (const auto& m : msgs) EXPECT_LE(m.ByteSizeLong(), 1024u + 64u);
  Upload up;
  ASSERT_TRUE(assemble(msgs, {}, &up).ok());
  EXPECT_EQ(up.xy, job.mesh.xy);
  EXPECT_EQ(up.triangles, job.mesh.triangles);
  EXPECT_EQ(up.boundary_edges, job.mesh.boundary_edges);
  EXPECT_EQ(up.boundary_edge_refs, job.mesh.boundary_edge_refs);
  EXPECT_EQ(up.corners, job.mesh.corners);
  EXPECT_EQ(up.vertex_refs, job.mesh.vertex_refs);
  EXPECT_EQ(up.triangle_refs, job.mesh.triangle_refs);
  EXPECT_EQ(up.metric, job.metric);
  ASSERT_EQ(up.fields.size(), 1u);
  EXPECT_EQ(up.fields[0], job.fields[0].values);
  EXPECT_EQ(up.output_chunk_bytes, Limits{}.default_output_chunk_bytes);
}

TEST(Upload, NoHeader) {
  expect_bad(assemble(std::vector<v1::AdaptRequest>{}), "header", "no header");
}

TEST(Upload, HeaderNotFirst) {
  auto msgs = messages_of(testing::square_job());
  std::swap(msgs[0], msgs[1]);
  expect_bad(assemble(msgs), "header", "first message must be the header, got vertices");
}

TEST(Upload, TwoHeaders) {
  auto msgs = messages_of(testing::square_job());
  msgs.push_back(msgs[0]);
  expect_bad(assemble(msgs), "header", "second header");
}

TEST(Upload, EmptyMessage) {
  auto msgs = messages_of(testing::square_job());
  msgs.insert(msgs.begin() + 1, v1::AdaptRequest());
  expect_bad(assemble(msgs), "payload", "message 2");
}

TEST(Upload, FewerVerticesThanAnnounced) {
  auto msgs = messages_of(testing::square_job());
  msgs[0].mutable_header()->set_num_vertices(5);
  expect_bad(assemble(msgs), "vertices", "received 4 but header.num_vertices = 5");
}

TEST(Upload, MoreVerticesThanAnnounced) {
  auto msgs = messages_of(testing::square_job());
  msgs[0].mutable_header()->set_num_vertices(3);
  expect_bad(assemble(msgs), "vertices", "more vertices than header.num_vertices = 3");
}

TEST(Upload, TrianglesDisagree) {
  client::Job job = testing::grid_job(3, 0.5);
  auto msgs = messages_of(job);
  msgs[0].mutable_header()->set_num_triangles(job.mesh.num_triangles() + 1);
  expect_bad(assemble(msgs), "triangles", "received 18 but header.num_triangles = 19");
}

TEST(Upload, OddCoordinateCount) {
  auto msgs = messages_of(testing::square_job());
  msgs[1].mutable_vertices()->add_xy(0.5);
  expect_bad(assemble(msgs), "vertices.xy", "odd number of coordinates (9)");
}

TEST(Upload, NaNCoordinate) {
  client::Job job = testing::square_job();
  job.mesh.xy[5] = std::nan("");
  expect_bad(assemble(job), "vertices.xy[5]", "NaN (vertex 2, y)");
}

TEST(Upload, InfiniteCoordinate) {
  client::Job job = testing::square_job();
  job.mesh.xy[2] = std::numeric_limits<double>::infinity();
  expect_bad(assemble(job), "vertices.xy[2]", "infinite (vertex 1, x)");
}

TEST(Upload, TriangleIndexOutOfRange) {
  client::Job job = testing::grid_job(2, 0.5);  // 9 vertices
  job.mesh.triangles[7] = 9;
  expect_bad(assemble(job), "triangles.vertices[7]",
             "vertex index 9 out of range [0, 9) (triangle 2)");
}

TEST(Upload, DegenerateTriangle) {
  client::Job job = testing::grid_job(2, 0.5);
  job.mesh.triangles[4] = job.mesh.triangles[3];
  expect_bad(assemble(job), "triangles.vertices[3]", "repeats a vertex");
}

TEST(Upload, BoundaryEdgeIndexOutOfRange) {
  client::Job job = testing::square_job();
  job.mesh.boundary_edges[3] = 4;
  expect_bad(assemble(job), "boundary_edges.vertices[3]",
             "vertex index 4 out of range [0, 4) (edge 1)");
}

TEST(Upload, ZeroLengthEdge) {
  client::Job job = testing::square_job();
  job.mesh.boundary_edges[1] = 0;
  expect_bad(assemble(job), "boundary_edges.vertices[0]", "edge 0 starts and ends at vertex 0");
}

TEST(Upload, CornerOutOfRange) {
  client::Job job = testing::square_job();
  job.mesh.corners[2] = 40;
  expect_bad(assemble(job), "corners.vertices[2]", "vertex index 40 out of range");
}

TEST(Upload, RefsCountMismatch) {
  client::Job job = testing::square_job();
  job.mesh.boundary_edge_refs.pop_back();
  expect_bad(assemble(job), "boundary_edges.refs", "3 refs for 4 elements");
}

TEST(Upload, RefsInSomeChunksOnly) {
  auto msgs = messages_of(testing::square_job());
  // Split the vertex chunk in two: the first with refs, the second without.
  v1::AdaptRequest a, b;
  for (int i = 0; i < 4; ++i) a.mutable_vertices()->add_xy(msgs[1].vertices().xy(i));
  a.mutable_vertices()->add_refs(1);
  a.mutable_vertices()->add_refs(1);
  for (int i = 4; i < 8; ++i) b.mutable_vertices()->add_xy(msgs[1].vertices().xy(i));
  msgs[1] = a;
  msgs.insert(msgs.begin() + 2, b);
  expect_bad(assemble(msgs), "vertices.refs", "no refs but earlier chunks had");
}

TEST(Upload, NonSpdTensor) {
  client::Job job = testing::grid_job(2, 0.5);
  job.metric[3 * 4 + 0] = 1.0;
  job.metric[3 * 4 + 1] = 2.0;  // det = 1 * 4 - 4 = 0... make it indefinite
  job.metric[3 * 4 + 2] = 1.0;
  const grpc::Status s = assemble(job);
  expect_bad(s, "metric.m[12]", "vertex 4");
}

TEST(Upload, NonFiniteTensor) {
  client::Job job = testing::grid_job(2, 0.5);
  job.metric[3 * 6 + 2] = std::numeric_limits<double>::infinity();
  expect_bad(assemble(job), "metric.m[20]", "vertex 6");
}

TEST(Upload, TensorCountMismatch) {
  client::Job job = testing::grid_job(2, 0.5);
  job.metric.resize(job.metric.size() - 3);
  expect_bad(assemble(job), "metric", "received 8 tensors for 9 vertices");
}

TEST(Upload, TensorsWithAnalyticMetric) {
  client::Job job = testing::square_job();
  job.metric = {1, 0, 1, 1, 0, 1, 1, 0, 1, 1, 0, 1};
  expect_bad(assemble(job), "metric", "not per_vertex");
}

TEST(Upload, PerVertexMetricNeedsTriangles) {
  client::Job job = testing::square_job();
  job.header.mutable_metric()->mutable_per_vertex();
  job.metric = {1, 0, 1, 1, 0, 1, 1, 0, 1, 1, 0, 1};
  expect_bad(assemble(job), "header.num_triangles", "per-vertex metric");
}

TEST(Upload, NoMetricSource) {
  client::Job job = testing::square_job();
  job.header.clear_metric();
  expect_bad(assemble(job), "header.metric", "no metric source");
}

TEST(Upload, EmptyAnalyticName) {
  expect_bad(assemble(testing::square_job("")), "header.metric.analytic.name");
}

TEST(Upload, FromFieldUnknownField) {
  client::Job job = testing::grid_job(2, 0.5);
  job.metric.clear();
  job.header.mutable_metric()->mutable_from_field()->set_field("u");
  expect_bad(assemble(job), "header.metric.from_field.field", "'u' is not one of");
}

TEST(Upload, FieldChunkOfUndeclaredField) {
  client::Job job = testing::square_job();
  auto msgs = messages_of(job);
  v1::AdaptRequest f;
  f.mutable_field()->set_name("w");
  f.mutable_field()->add_values(1.0);
  msgs.push_back(f);
  expect_bad(assemble(msgs), "field.name", "'w'");
}

TEST(Upload, NonFiniteFieldValue) {
  client::Job job = testing::grid_job(2, 0.5);
  job.fields.push_back({"u", std::vector<double>(9, 1.0)});
  job.fields[0].values[5] = std::nan("");
  expect_bad(assemble(job), "fields['u'].values[5]", "not finite");
}

TEST(Upload, TransferOfUnknownField) {
  client::Job job = testing::grid_job(2, 0.5);
  job.header.add_transfer_fields("p");
  expect_bad(assemble(job), "header.transfer_fields[0]", "'p'");
}

TEST(Upload, TransferNeedsTriangles) {
  client::Job job = testing::square_job();
  job.fields.push_back({"u", {1, 2, 3, 4}});
  job.header.add_transfer_fields("u");
  expect_bad(assemble(job), "header.transfer_fields", "triangles");
}

TEST(Upload, CoordinatesTooLargeOrADomainTooFarFromTheOriginAreInvalid) {
  client::Job job = testing::square_job();
  for (double& c : job.mesh.xy) c *= 1e200;
  expect_bad(assemble(job), "vertices.xy", "scale the domain");
  job = testing::square_job();
  for (std::size_t k = 0; k < job.mesh.xy.size(); ++k) job.mesh.xy[k] += 1e12;
  expect_bad(assemble(job), "vertices.xy", "translate it nearer the origin");
  job = testing::square_job();  // small, or far, but both in proportion: accepted
  for (double& c : job.mesh.xy) c = c * 1e-30 + 1e-25;
  EXPECT_TRUE(assemble(job).ok());
  job = testing::square_job();
  for (double& c : job.mesh.xy) c = c * 1e6 + 1e12;
  EXPECT_TRUE(assemble(job).ok());
}

TEST(Upload, DuplicateFieldNames) {
  client::Job job = testing::grid_job(2, 0.5);
  job.fields.push_back({"u", std::vector<double>(9, 1.0)});
  job.fields.push_back({"u", std::vector<double>(9, 1.0)});
  expect_bad(assemble(job), "header.field_names[1]", "duplicate");
}

TEST(Upload, BadOptions) {
  client::Job job = testing::square_job();
  job.header.mutable_options()->set_gradation(0.5);
  expect_bad(assemble(job), "header.options.gradation");
  job = testing::square_job();
  job.header.mutable_options()->set_hmin(0.2);
  job.header.mutable_options()->set_hmax(0.1);
  expect_bad(assemble(job), "header.options.hmin", "hmin 0.2 > hmax 0.1");
  job = testing::square_job();
  job.header.mutable_options()->set_placement(static_cast<v1::Placement>(7));
  expect_bad(assemble(job), "header.options.placement");
  job = testing::square_job();
  job.header.mutable_options()->set_corner_angle_deg(200);
  expect_bad(assemble(job), "header.options.corner_angle_deg");
  for (double bad : {-1.0, std::numeric_limits<double>::infinity()}) {
    job = testing::square_job();
    job.header.mutable_options()->set_equilateral_below(bad);
    expect_bad(assemble(job), "header.options.equilateral_below");
  }
  job = testing::square_job();
  job.header.set_request_id("has space");
  expect_bad(assemble(job), "header.request_id");
}

TEST(Upload, BadMetricInterpolationAndSampleGradation) {
  client::Job job = testing::grid_job(2, 0.5);
  job.header.mutable_metric()->set_interpolation(static_cast<v1::MetricInterpolation>(9));
  expect_bad(assemble(job), "header.metric.interpolation", "unknown");
  for (double bad : {0.5, 1.0, -2.0, std::numeric_limits<double>::quiet_NaN()}) {
    job = testing::grid_job(2, 0.5);
    job.header.mutable_metric()->set_sample_gradation(bad);
    expect_bad(assemble(job), "header.metric.sample_gradation", "ratio > 1");
  }
  for (double good : {0.0, 1.5}) {
    job = testing::grid_job(2, 0.5);
    job.header.mutable_metric()->set_sample_gradation(good);
    job.header.mutable_metric()->set_interpolation(v1::METRIC_INTERPOLATION_LOG_EUCLIDEAN);
    EXPECT_TRUE(assemble(job).ok()) << good;
  }
}

TEST(Upload, TooManyVerticesIsResourceExhausted) {
  Limits limits;
  limits.max_vertices = 3;
  const grpc::Status s = assemble(testing::square_job(), limits);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(s.error_message(), HasSubstr("header.num_vertices: 4 vertices"));
  const client::Error e = client::Error::from_status(s);
  ASSERT_EQ(e.quota_violations.size(), 1u);
  EXPECT_EQ(e.quota_violations[0].field, "max_vertices");
}

TEST(Upload, AnnouncedSizeOverByteLimit) {
  Limits limits;
  limits.max_request_bytes = 10'000;
  client::Job job = testing::grid_job(40, 0.1);  // 1681 vertices: ~27 kB of coordinates alone
  const grpc::Status s = assemble(job, limits);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(client::Error::from_status(s).quota_violations.at(0).field, "max_request_bytes");
}

TEST(Upload, ReceivedBytesOverLimit) {
  Limits limits;
  limits.max_request_bytes = 4'000;
  auto msgs = messages_of(testing::square_job());
  // An honest header, then a flood of oversized field chunks of a declared field.
  msgs[0].mutable_header()->add_field_names("u");
  v1::AdaptRequest junk;
  junk.mutable_field()->set_name("u");
  for (int i = 0; i < 1000; ++i) junk.mutable_field()->add_values(1.0);
  msgs.insert(msgs.begin() + 1, junk);
  const grpc::Status s = assemble(msgs, limits);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_THAT(s.error_message(), HasSubstr("exceeds the server limit"));
}

TEST(Upload, OutputChunkClamped) {
  client::Job job = testing::square_job();
  job.header.set_output_chunk_bytes(10);
  Upload up;
  ASSERT_TRUE(assemble(messages_of(job), {}, &up).ok());
  EXPECT_EQ(up.output_chunk_bytes, Limits{}.min_output_chunk_bytes);
  job.header.set_output_chunk_bytes(100u << 20);
  ASSERT_TRUE(assemble(messages_of(job), {}, &up).ok());
  EXPECT_EQ(up.output_chunk_bytes, Limits{}.max_output_chunk_bytes);
}

// The unit square (refs 1-4) with a hole of radius 0.3 (an arc, ref 5) and a spline bump-free
// top edge given as a spline through collinear points (ref 3).
v1::Geometry hole_geometry_proto() {
  v1::Geometry g;
  auto* outer = g.add_loops();
  const auto seg = [&](double x0, double y0, double x1, double y1, int ref) {
    auto* c = outer->add_curves();
    c->set_ref(ref);
    auto* s = c->mutable_segment();
    s->set_x0(x0);
    s->set_y0(y0);
    s->set_x1(x1);
    s->set_y1(y1);
  };
  seg(0, 0, 1, 0, 1);
  seg(1, 0, 1, 1, 2);
  auto* top = outer->add_curves();
  top->set_ref(3);
  for (double v : {1.0, 1.0, 0.6, 1.0, 0.5, 1.0, 0.0, 1.0}) top->mutable_spline()->add_xy(v);
  seg(0, 1, 0, 0, 4);
  auto* hole = g.add_loops()->add_curves();
  hole->set_ref(5);
  auto* a = hole->mutable_arc();
  a->set_cx(0.5);
  a->set_cy(0.5);
  a->set_radius(0.3);
  a->set_start(0.0);
  a->set_sweep(2 * 3.141592653589793);
  return g;
}

TEST(Geometry, RoundTripsThroughTheUploadIntoTheCoreDomain) {
  client::Job job = testing::square_job();
  *job.header.mutable_geometry() = hole_geometry_proto();
  job.header.mutable_options()->set_hausd(0.004);
  job.header.mutable_options()->set_reconstruct(true);
  job.header.mutable_options()->set_ridge_angle_deg(60);
  Upload up;
  ASSERT_TRUE(assemble(messages_of(job), {}, &up).ok());
  EXPECT_EQ(up.header.geometry().SerializeAsString(), job.header.geometry().SerializeAsString());
  const AdaptOptions o = to_core_options(up.header.options(), Limits{});
  EXPECT_EQ(o.hausd, 0.004);
  EXPECT_TRUE(o.reconstruct);
  EXPECT_EQ(o.ridge_angle_deg, 60);
  const AdaptOptions d = to_core_options(v1::AdaptOptions(), Limits{});
  EXPECT_LT(d.hausd, 0);  // unset: automatic
  EXPECT_FALSE(d.reconstruct);
  EXPECT_EQ(d.ridge_angle_deg, 45);

  Domain dom;
  ASSERT_TRUE(to_core_domain(up.header.geometry(), &dom).ok());
  ASSERT_EQ(dom.loops.size(), 2u);
  ASSERT_EQ(dom.loops[0].curves.size(), 4u);
  EXPECT_EQ(dom.loops[0].curves[2].kind(), geometry::Curve::Kind::kSpline);
  EXPECT_EQ(dom.loops[0].curves[2].ref(), 3);
  ASSERT_EQ(dom.loops[1].curves.size(), 1u);
  EXPECT_EQ(dom.loops[1].curves[0].kind(), geometry::Curve::Kind::kArc);
  EXPECT_TRUE(dom.loops[1].curves[0].closed());
  EXPECT_EQ(dom.loops[1].curves[0].ref(), 5);
}

TEST(Geometry, TheTextFormatGivesTheSameMessage) {
  auto g = client::parse_geometry(
      "# the square, a top edge through 4 points, and a hole\n"
      "point 1 0 0\npoint 2 1 0\npoint 3 1 1\npoint 4 0 1\npoint m 0.6 1\npoint n 0.5 1\n"
      "segment 1 2 1\nsegment 2 3 2\nspline 3 m n 4 3\nsegment 4 1 4\n"
      "circle 0.5 0.5 0.3 5\n",
      "hole.geom");
  ASSERT_TRUE(g.has_value()) << g.error().to_string();
  v1::Geometry want = hole_geometry_proto();
  want.mutable_loops(0)->mutable_curves(2)->mutable_spline()->set_parametrization(
      v1::SPLINE_PARAMETRIZATION_CENTRIPETAL);
  want.mutable_loops(1)->mutable_curves(0)->mutable_arc()->set_sweep(2 * std::acos(-1.0));
  EXPECT_EQ(g->SerializeAsString(), want.SerializeAsString()) << g->DebugString();
}

TEST(Geometry, BadGeometryNamesTheField) {
  v1::Geometry g = hole_geometry_proto();
  g.mutable_loops(1)->mutable_curves(0)->mutable_arc()->set_radius(0);
  Domain d;
  expect_bad(to_core_domain(g, &d), "header.geometry.loops[1].curves[0].arc", "radius");
  g = hole_geometry_proto();
  g.mutable_loops(0)->mutable_curves(2)->mutable_spline()->add_xy(7);
  expect_bad(to_core_domain(g, &d), "header.geometry.loops[0].curves[2].spline.xy");
  g = hole_geometry_proto();
  g.mutable_loops(0)->mutable_curves(1)->mutable_segment()->set_y1(0.9);
  expect_bad(to_core_domain(g, &d), "header.geometry", "loop 0 curve 1");
  g = hole_geometry_proto();
  g.mutable_loops(0)->add_curves()->set_ref(9);
  expect_bad(to_core_domain(g, &d), "header.geometry.loops[0].curves[4]", "no shape");
  g = hole_geometry_proto();
  g.add_loops();
  expect_bad(to_core_domain(g, &d), "header.geometry.loops[2].curves");
  // The hole moved outside the square.
  g = hole_geometry_proto();
  g.mutable_loops(1)->mutable_curves(0)->mutable_arc()->set_cx(3);
  expect_bad(to_core_domain(g, &d), "header.geometry", "outside");
}

TEST(Geometry, BadGeometryOptions) {
  client::Job job = testing::square_job();
  job.header.mutable_options()->set_hausd(std::numeric_limits<double>::quiet_NaN());
  expect_bad(assemble(job), "header.options.hausd");
  job = testing::square_job();
  job.header.mutable_options()->set_ridge_angle_deg(200);
  expect_bad(assemble(job), "header.options.ridge_angle_deg");
}

// A limit the generator hits (not the upload) is a QuotaFailure naming the limit, not "request".
TEST(Upload, GeneratorLimitIsAQuotaFailureNamingMaxVertices) {
  client::Job job = testing::square_job("uniform", {{"h", 0.01}});
  Upload up;
  ASSERT_TRUE(assemble(messages_of(job), {}, &up).ok());
  Limits limits;
  limits.max_vertices = 500;
  JobOutput out;
  const grpc::Status st = execute(std::move(up), limits, amesh::adapt, {}, {}, &out);
  ASSERT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
  const client::Error e = client::Error::from_status(st);
  ASSERT_EQ(e.quota_violations.size(), 1u) << st.error_message();
  EXPECT_EQ(e.quota_violations[0].field, "max_vertices");
}

TEST(Geometry, ExecutePutsTheBoundaryOnTheCurves) {
  client::Job job = testing::square_job("uniform", {{"h", 0.1}});
  *job.header.mutable_geometry() = hole_geometry_proto();
  Upload up;
  ASSERT_TRUE(assemble(messages_of(job), {}, &up).ok());
  JobOutput out;
  const grpc::Status st = execute(std::move(up), Limits{}, amesh::adapt, {}, {}, &out);
  ASSERT_TRUE(st.ok()) << st.error_message();
  const Mesh& m = out.result.mesh;
  int hole = 0;
  for (std::size_t e = 0; e < m.edge.size(); ++e) {
    if (m.edge_ref[e] != 5) continue;
    ++hole;
    for (Index v : m.edge[e]) EXPECT_NEAR(norm(m.xy[v] - Vec2{0.5, 0.5}), 0.3, 1e-12);
  }
  EXPECT_GT(hole, 15);
  EXPECT_EQ(m.corners.size(), 4u);
}

}  // namespace
}  // namespace amesh::server
