// The solver workflow over the wire (in-process server, real generator): fields sent with the
// mesh, the metric derived from one field or from the intersection of several, and fields
// carried back onto the new mesh in P1 or conservative mode; bad fields are INVALID_ARGUMENT
// with a google.rpc.BadRequest naming the field.
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "amesh/client/client.h"
#include "support/test_support.h"

namespace amesh {
namespace {

using namespace std::chrono_literals;
using testing::TestServer;

std::chrono::system_clock::time_point in(std::chrono::seconds s) {
  return std::chrono::system_clock::now() + s;
}

// Exact integral of a P1 field over a wire mesh (triangles, quads as (v0 v1 v2) + (v0 v2 v3)).
double integral(const client::MeshData& m, const std::vector<double>& u) {
  auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const double ax = m.xy[2 * a], ay = m.xy[2 * a + 1];
    const double area = 0.5 * ((m.xy[2 * b] - ax) * (m.xy[2 * c + 1] - ay) -
                               (m.xy[2 * b + 1] - ay) * (m.xy[2 * c] - ax));
    return area * (u[a] + u[b] + u[c]) / 3.0;
  };
  double s = 0.0;
  for (std::size_t t = 0; t + 2 < m.triangles.size(); t += 3)
    s += tri(m.triangles[t], m.triangles[t + 1], m.triangles[t + 2]);
  for (std::size_t q = 0; q + 3 < m.quads.size(); q += 4) {
    s += tri(m.quads[q], m.quads[q + 1], m.quads[q + 2]);
    s += tri(m.quads[q], m.quads[q + 2], m.quads[q + 3]);
  }
  return s;
}

double layer_x(double x, double y) { return std::tanh(15.0 * (x - 0.4 - 0.1 * y)); }
double layer_y(double x, double y) { return std::tanh(15.0 * (y - 0.6 + 0.2 * x)); }

// A 24 x 24 grid of the unit square with the fields u (a layer across x) and v (across y), the
// metric from u.
client::Job field_job() {
  client::Job job = testing::grid_job(24, 0.1);
  job.metric.clear();
  client::Field u{"u", {}}, v{"v", {}};
  for (std::size_t i = 0; i < job.mesh.num_vertices(); ++i) {
    const double x = job.mesh.xy[2 * i], y = job.mesh.xy[2 * i + 1];
    u.values.push_back(layer_x(x, y));
    v.values.push_back(2.0 + layer_y(x, y));
  }
  job.fields = {u, v};
  v1::FieldMetric* fm = job.header.mutable_metric()->mutable_from_field();
  fm->set_field("u");
  fm->set_complexity(300);
  fm->set_hmin(1e-3);
  fm->set_hmax(0.2);
  return job;
}

v1::FieldMetric field_metric(const std::string& name, double complexity) {
  v1::FieldMetric f;
  f.set_field(name);
  f.set_complexity(complexity);
  f.set_hmin(1e-3);
  f.set_hmax(0.2);
  return f;
}

void expect_bad(const client::Result<client::AdaptOutput>& r, const std::string& field,
                const std::string& words) {
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, grpc::StatusCode::INVALID_ARGUMENT) << r.error().to_string();
  EXPECT_THAT(r.error().message, ::testing::HasSubstr(field));
  EXPECT_THAT(r.error().message, ::testing::HasSubstr(words));
  ASSERT_EQ(r.error().violations.size(), 1u) << r.error().to_string();
  EXPECT_EQ(r.error().violations[0].field, field);
}

class TransferService : public ::testing::Test {
 protected:
  TestServer ts{testing::service_options()};
  client::Result<client::AdaptOutput> adapt(const client::Job& job) {
    return ts.client().adapt(job, {}, in(60s));
  }
};

// ---- Refused fields ----------------------------------------------------------------------------

TEST_F(TransferService, FieldOfTheWrongLengthIsInvalidArgument) {
  client::Job job = field_job();
  job.fields[1].values.pop_back();
  client::set_transfer(job, {"v"});
  expect_bad(adapt(job), "fields['v']", "received 624 values for 625 vertices");
  job = field_job();
  job.fields[0].values.push_back(1.0);
  expect_bad(adapt(job), "fields['u']", "more values than header.num_vertices = 625");
}

TEST_F(TransferService, NonFiniteFieldValuesAreInvalidArgument) {
  client::Job job = field_job();
  client::set_transfer(job, {"v"}, v1::TRANSFER_MODE_CONSERVATIVE);
  job.fields[1].values[17] = std::nan("");
  expect_bad(adapt(job), "fields['v'].values[17]", "not finite");
  job.fields[1].values[17] = 1.0;
  job.fields[0].values[3] = -INFINITY;
  expect_bad(adapt(job), "fields['u'].values[3]", "not finite");
}

TEST_F(TransferService, UnknownNamesAndModesAreInvalidArgument) {
  client::Job job = field_job();
  client::set_transfer(job, {"v", "w"});
  expect_bad(adapt(job), "header.transfer_fields[1]", "'w' is not one of header.field_names");
  job = field_job();
  client::set_transfer(job, {"v"}, static_cast<v1::TransferMode>(7));
  expect_bad(adapt(job), "header.transfer_mode", "unknown transfer mode 7");
  job = field_job();
  job.header.mutable_metric()->mutable_from_field()->set_gradation(0.5);
  expect_bad(adapt(job), "header.metric.from_field.gradation", "ratio > 1");
}

TEST_F(TransferService, BadMultiFieldMetricsAreInvalidArgument) {
  client::Job job = field_job();
  client::set_metric_from_fields(job, {});
  expect_bad(adapt(job), "header.metric.from_fields.fields", "at least one");
  client::set_metric_from_fields(job, {field_metric("u", 200), field_metric("p", 200)});
  expect_bad(adapt(job), "header.metric.from_fields.fields[1].field", "'p' is not one of");
  client::set_metric_from_fields(job, {field_metric("u", 200), field_metric("u", 300)});
  expect_bad(adapt(job), "header.metric.from_fields.fields[1].field", "listed twice");
  v1::FieldMetric neg = field_metric("v", 200);
  neg.set_complexity(-1);
  client::set_metric_from_fields(job, {field_metric("u", 200), neg});
  expect_bad(adapt(job), "header.metric.from_fields.fields[1].complexity", "-1");
  client::set_metric_from_fields(job, {field_metric("u", 200)});
  job.header.mutable_metric()->mutable_from_fields()->set_complexity(NAN);
  expect_bad(adapt(job), "header.metric.from_fields.complexity", "finite");
  client::set_metric_from_fields(job, {field_metric("u", 200)}, 0.9);
  expect_bad(adapt(job), "header.metric.from_fields.gradation", "ratio > 1");
}

// ---- Transfer over the wire --------------------------------------------------------------------

TEST_F(TransferService, ConservativeTransferKeepsTheIntegral) {
  client::Job job = field_job();
  client::set_transfer(job, {"v", "u"}, v1::TRANSFER_MODE_CONSERVATIVE);
  job.header.mutable_options()->set_quad_dominant(true);  // quads count as two triangles
  auto r = adapt(job);
  ASSERT_TRUE(r) << r.error().to_string();
  ASSERT_TRUE(r->report.validity().ok()) << r->report.validity().first_problem();
  EXPECT_GT(r->mesh.num_quads(), 0u);
  ASSERT_EQ(r->fields.size(), 2u);
  EXPECT_EQ(r->fields[0].name, "v");
  EXPECT_EQ(r->fields[1].name, "u");
  for (int f = 0; f < 2; ++f) {
    const std::vector<double>& sent = job.fields[f == 0 ? 1 : 0].values;
    ASSERT_EQ(r->fields[f].values.size(), r->mesh.num_vertices());
    const double before = integral(job.mesh, sent);
    const double after = integral(r->mesh, r->fields[f].values);
    EXPECT_LT(std::abs(after - before), 1e-12 * std::abs(before))
        << f << ": " << before << " -> " << after;
  }
  EXPECT_TRUE(r->warnings.empty()) << r->warnings[0];  // the domains coincide
  // P1 interpolation of the same fields: close, but not conservative to 1e-12.
  client::set_transfer(job, {"v"}, v1::TRANSFER_MODE_P1);
  auto p = adapt(job);
  ASSERT_TRUE(p) << p.error().to_string();
  EXPECT_EQ(p->mesh, r->mesh);  // the transfer mode does not change the mesh
  const double before = integral(job.mesh, job.fields[1].values);
  const double p1 = integral(p->mesh, p->fields[0].values);
  EXPECT_NEAR(p1, before, 1e-2 * before);
  EXPECT_GT(std::abs(p1 - before), 1e-10 * before);
}

TEST_F(TransferService, P1TransferIsExactAtKeptVertices) {
  // The square's corners are kept by the generator: their values come back bitwise.
  client::Job job = field_job();
  client::set_transfer(job, {"u"});
  auto r = adapt(job);
  ASSERT_TRUE(r) << r.error().to_string();
  int matched = 0;
  for (std::size_t i = 0; i < r->mesh.num_vertices(); ++i)
    for (std::size_t j = 0; j < job.mesh.num_vertices(); ++j)
      if (r->mesh.xy[2 * i] == job.mesh.xy[2 * j] &&
          r->mesh.xy[2 * i + 1] == job.mesh.xy[2 * j + 1]) {
        EXPECT_EQ(r->fields[0].values[i], job.fields[0].values[j]) << i << " " << j;
        ++matched;
      }
  EXPECT_GE(matched, 4);
}

TEST_F(TransferService, ConservativeTransferWarnsWhenTheNewMeshCutsTheSentOne) {
  // A disk as a 96-gon fan (the boundary: the triangles' free edges), per-vertex metric of size
  // 0.15: the new boundary has fewer points, its chords cut slivers off the sent disk.
  client::Job job;
  job.mesh.xy = {0.0, 0.0};
  const int n = 96;
  for (int i = 0; i < n; ++i) {
    job.mesh.xy.push_back(std::cos(2 * M_PI * i / n));
    job.mesh.xy.push_back(std::sin(2 * M_PI * i / n));
    job.mesh.triangles.insert(
        job.mesh.triangles.end(),
        {0u, 1u + static_cast<std::uint32_t>(i), 1u + static_cast<std::uint32_t>((i + 1) % n)});
  }
  job.header.mutable_metric()->mutable_per_vertex();
  for (int v = 0; v <= n; ++v) job.metric.insert(job.metric.end(), {1 / 0.0225, 0.0, 1 / 0.0225});
  job.fields = {{"one", std::vector<double>(n + 1, 1.0)}};
  client::set_transfer(job, {"one"}, v1::TRANSFER_MODE_CONSERVATIVE);
  auto r = adapt(job);
  ASSERT_TRUE(r) << r.error().to_string();
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_THAT(r->warnings[0], ::testing::HasSubstr("of the sent mesh's area lies outside the new "
                                                   "mesh"));
  // What is kept: the integral over the new mesh (its area, for the constant 1).
  for (double x : r->fields[0].values) EXPECT_NEAR(x, 1.0, 1e-12);
}

// ---- Metric from several fields ----------------------------------------------------------------

TEST_F(TransferService, IntersectionOfTwoFieldsMetricsRefinesForBoth) {
  client::Job ju = field_job();
  client::set_metric_from_fields(ju, {field_metric("u", 300)});
  auto only_u = adapt(ju);
  ASSERT_TRUE(only_u) << only_u.error().to_string();
  client::Job jv = field_job();
  client::set_metric_from_fields(jv, {field_metric("v", 300)});
  auto only_v = adapt(jv);
  ASSERT_TRUE(only_v) << only_v.error().to_string();
  client::Job both = field_job();
  client::set_metric_from_fields(both, {field_metric("u", 300), field_metric("v", 300)});
  auto uv = adapt(both);
  ASSERT_TRUE(uv) << uv.error().to_string();
  EXPECT_TRUE(uv->report.validity().ok());
  const auto nu = only_u->mesh.num_vertices(), nv = only_v->mesh.num_vertices();
  const auto n = uv->mesh.num_vertices();
  // The intersection is finer than each (here, with orthogonal anisotropy away from the layers'
  // crossing, much finer than both together).
  EXPECT_GT(n, std::max(nu, nv) * 5 / 4) << nu << " " << nv << " " << n;
  // A total complexity bounds it: 600 is about the vertex count of each single field at 300,
  // times two.
  client::set_metric_from_fields(both, {field_metric("u", 300), field_metric("v", 300)}, 0, 600);
  auto bounded = adapt(both);
  ASSERT_TRUE(bounded) << bounded.error().to_string();
  const auto nb = bounded->mesh.num_vertices();
  std::printf("  u alone %zu, v alone %zu, both %zu, both at complexity 600: %zu vertices\n",
              static_cast<std::size_t>(nu), static_cast<std::size_t>(nv),
              static_cast<std::size_t>(n), static_cast<std::size_t>(nb));
  EXPECT_GT(nb, (nu + nv) * 7 / 10);
  EXPECT_LT(nb, (nu + nv) * 13 / 10);
  // One entry is the same as from_field.
  auto single = adapt(field_job());
  ASSERT_TRUE(single);
  EXPECT_EQ(single->mesh, only_u->mesh);
}

TEST_F(TransferService, GradationOfAFieldMetric) {
  client::Job job = field_job();
  auto plain = adapt(job);
  ASSERT_TRUE(plain) << plain.error().to_string();
  job.header.mutable_metric()->mutable_from_field()->set_gradation(1.2);
  auto graded = adapt(job);
  ASSERT_TRUE(graded) << graded.error().to_string();
  EXPECT_TRUE(graded->report.validity().ok());
  // Grading only shrinks sizes: more vertices.
  EXPECT_GT(graded->mesh.num_vertices(), plain->mesh.num_vertices() * 11 / 10)
      << plain->mesh.num_vertices() << " " << graded->mesh.num_vertices();
}

}  // namespace
}  // namespace amesh
