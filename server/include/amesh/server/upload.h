// File: amesh/server/upload.h
//
// UploadAssembler: turns the AdaptRequest messages of one Adapt call into an Upload (the header
// and the concatenated arrays), checking everything that can be checked on the wire without
// geometry: one header and first, counts that agree with the header, whole elements per chunk,
// index ranges, NaN / infinite coordinates, non-finite or non-SPD tensors (Metric2::validate),
// names of fields (sent, transferred, used for the metric), field lengths (num_vertices each) and
// NaN / infinite field values ("fields['u'].values[7]"), option ranges (metric from fields,
// transfer mode), and the server's limits (vertices, bytes). Errors are
// INVALID_ARGUMENT naming the field and index (google.rpc.BadRequest), or RESOURCE_EXHAUSTED
// (google.rpc.QuotaFailure) for limits. Closedness and self-intersection of the boundary are the
// core's business (Domain::validate, called by the pipeline).
//
//   UploadAssembler a(limits);
//   while (stream->Read(&msg)) AMESH_GRPC_RETURN_IF_ERROR(a.add(msg));
//   AMESH_GRPC_RETURN_IF_ERROR(a.finish());
//   Upload up = a.take();
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <grpcpp/support/status.h>

#include "amesh/v1/mesh_adapter.pb.h"

namespace amesh::server {

struct Limits {
  std::uint64_t max_vertices = 10'000'000;          // input and output
  std::uint64_t max_request_bytes = 1024ull << 20;  // one upload, all messages
  std::uint32_t max_message_bytes = 4u << 20;       // one message (gRPC receive limit)
  std::uint32_t default_output_chunk_bytes = 256u << 10;
  std::uint32_t min_output_chunk_bytes = 4u << 10;
  std::uint32_t max_output_chunk_bytes = 3u << 20;
  std::uint32_t max_fields = 64;
};

struct Upload {
  v1::AdaptHeader header;
  std::vector<double> xy;  // x0 y0 x1 y1 ...
  std::vector<std::int32_t> vertex_refs;
  std::vector<std::uint32_t> triangles;
  std::vector<std::int32_t> triangle_refs;
  std::vector<std::uint32_t> boundary_edges;
  std::vector<std::int32_t> boundary_edge_refs;
  std::vector<std::uint32_t> corners;
  std::vector<double> metric;               // m11 m12 m22 per vertex (per_vertex source)
  std::vector<std::vector<double>> fields;  // parallel to header.field_names()
  std::uint64_t bytes = 0;                  // encoded size of every message received
  std::uint64_t messages = 0;
  std::uint32_t output_chunk_bytes = 0;  // header's request, clamped to the limits

  std::uint64_t num_vertices() const { return xy.size() / 2; }
};

class UploadAssembler {
 public:
  explicit UploadAssembler(const Limits& limits) : limits_(limits) {}

  // Takes the next message (checks the header, chunk shapes, counts so far, limits).
  grpc::Status add(const v1::AdaptRequest& message);
  // After the last message: completeness and content (ranges, finiteness, SPD tensors).
  grpc::Status finish();

  bool has_header() const { return have_header_; }
  const Upload& upload() const { return up_; }
  Upload take() { return std::move(up_); }

 private:
  grpc::Status add_header(const v1::AdaptHeader& h);
  int field_index(const std::string& name) const;

  Limits limits_;
  Upload up_;
  bool have_header_ = false;
  // Per array: have chunks come with refs / without refs so far (all chunks must agree).
  bool vertex_refs_seen_ = false, triangle_refs_seen_ = false, edge_refs_seen_ = false;
  bool vertex_norefs_ = false, triangle_norefs_ = false, edge_norefs_ = false;
};

}  // namespace amesh::server
