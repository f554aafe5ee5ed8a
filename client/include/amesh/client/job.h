// File: amesh/client/job.h
//
// What the client sends (Job) and what it gets back (AdaptOutput), as plain arrays in the wire's
// layout (packed xy, 0-based uint32 connectivity), plus the two halves of the streaming protocol
// that Client::adapt runs over gRPC and that can also be run without a network (the CLI's
// --local path feeds the same messages to the server's pipeline in-process):
//   for_each_request(job, sink)  the header and the chunked upload, in order
//   ResultAssembler              the answer's events back into an AdaptOutput
//
//   amesh::client::Job job;
//   job.mesh.xy = {0, 0, 1, 0, 1, 1, 0, 1};                  // the unit square as a PSLG
//   job.mesh.boundary_edges = {0, 1, 1, 2, 2, 3, 3, 0};
//   job.mesh.boundary_edge_refs = {1, 2, 3, 4};
//   job.mesh.corners = {0, 1, 2, 3};
//   job.header.mutable_metric()->mutable_analytic()->set_name("chi");
//   auto out = client.adapt(job);                            // see client.h
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "amesh/client/error.h"
#include "amesh/v1/mesh_adapter.pb.h"

namespace amesh::client {

// A mesh (or a bare boundary) in the wire's layout. Every `*_refs` array is empty or has one
// entry per element.
struct MeshData {
  std::vector<double> xy;  // x0 y0 x1 y1 ...
  std::vector<std::int32_t> vertex_refs;
  std::vector<std::uint32_t> triangles;  // 3 per triangle, counter-clockwise
  std::vector<std::int32_t> triangle_refs;
  std::vector<std::uint32_t> quads;  // 4 per quad
  std::vector<std::int32_t> quad_refs;
  std::vector<std::uint32_t> boundary_edges;  // 2 per edge
  std::vector<std::int32_t> boundary_edge_refs;
  std::vector<std::uint32_t> corners;

  std::size_t num_vertices() const { return xy.size() / 2; }
  std::size_t num_triangles() const { return triangles.size() / 3; }
  std::size_t num_quads() const { return quads.size() / 4; }
  std::size_t num_boundary_edges() const { return boundary_edges.size() / 2; }
  bool operator==(const MeshData&) const = default;
};

// A named per-vertex scalar field.
struct Field {
  std::string name;
  std::vector<double> values;
  bool operator==(const Field&) const = default;
};

inline constexpr std::size_t kDefaultUploadChunkBytes = 256 * 1024;

struct Job {
  // Metric source, options, transfer_fields, output_chunk_bytes and request_id are the caller's;
  // the counts and field_names are filled from the arrays below when the job is sent.
  v1::AdaptHeader header;
  MeshData mesh;               // quads are not sent (the input mesh is triangles only)
  std::vector<double> metric;  // m11 m12 m22 per vertex, with header.metric.per_vertex
  std::vector<Field> fields;   // per-vertex scalar fields (for from_field and transfer_fields)
  std::size_t upload_chunk_bytes = kDefaultUploadChunkBytes;  // per message, well under 4 MiB
};

// Shorthands for job.header (which may as well be edited directly):
// carry the fields `names` (of job.fields) onto the new mesh, by P1 interpolation or by the
// conservative L2 projection (v1::TRANSFER_MODE_CONSERVATIVE: integrals preserved);
//   set_transfer(job, {"rho", "e"}, v1::TRANSFER_MODE_CONSERVATIVE);
void set_transfer(Job& job, const std::vector<std::string>& names,
                  v1::TransferMode mode = v1::TRANSFER_MODE_P1);
// the metric: the intersection of the Lp metrics of several fields (each with its own norm,
// complexity and bounds), scaled to a total `complexity` when > 0, graded on the sent mesh when
// gradation > 1 (v1::FieldsMetric; replaces any metric source set before).
//   v1::FieldMetric a;  a.set_field("u");  a.set_complexity(4000);
//   v1::FieldMetric b = a;  b.set_field("v");
//   set_metric_from_fields(job, {a, b}, 1.5, 6000);
void set_metric_from_fields(Job& job, const std::vector<v1::FieldMetric>& fields,
                            double gradation = 0.0, double complexity = 0.0);

struct TransferStats {
  std::uint64_t messages_sent = 0, bytes_sent = 0;
  std::uint64_t messages_received = 0, bytes_received = 0;
  double seconds = 0.0;  // wall time of the whole call
};

struct AdaptOutput {
  std::string request_id;
  MeshData mesh;
  std::vector<Field> fields;  // the transferred fields, in the order of the result header
  v1::QualityReport report;
  std::vector<std::string> warnings;
  TransferStats stats;
};

// Calls sink(message) with the header and then the chunks of `job`, each message at most about
// job.upload_chunk_bytes; stops early (returning false) when sink returns false.
bool for_each_request(const Job& job, const std::function<bool(const v1::AdaptRequest&)>& sink);

// Rebuilds an AdaptOutput from the server's events, checking that what arrives matches what the
// result header announced.
class ResultAssembler {
 public:
  using ProgressFn = std::function<void(const v1::Progress&)>;
  explicit ResultAssembler(ProgressFn progress = {}) : progress_(std::move(progress)) {}

  // Takes the next event; an Error (DATA_LOSS) when the stream is out of order or inconsistent.
  Result<bool> add(const v1::AdaptEvent& event);
  // After the last event: the output, or DATA_LOSS when it is incomplete.
  Result<AdaptOutput> finish();

 private:
  ProgressFn progress_;
  AdaptOutput out_;
  v1::AdaptResult header_;
  bool have_header_ = false, have_report_ = false;
};

}  // namespace amesh::client
