// File: amesh/server/pipeline.h
//
// The server's work on one request, without any transport: an Upload (already checked on the
// wire) is converted to the core's input (Domain::from_mesh_boundary + Domain::validate, the
// metric field: analytic, background tensors, the Lp metric of a field, or the intersection of
// the Lp metrics of several fields, each optionally graded on the sent mesh), meshed by
// amesh::adapt, the requested fields are carried onto the new mesh by amesh::FieldTransfer
// (header.transfer_mode: P1 interpolation, or the conservative L2 projection), and the answer
// is cut into AdaptEvent messages; header.geometry, when given, is the domain instead
// (to_core_domain). No geometry here: all of it is the core's. The gRPC handler runs
// execute() on a worker and emit_events() on its own thread; the CLI's --local path runs both
// in-process, so a local result is the same bytes as a remote one.
//
//   JobOutput out;
//   AMESH_GRPC_RETURN_IF_ERROR(execute(std::move(upload), limits, amesh::adapt, progress,
//                                      cancel, &out));
//   emit_events(out, [&](const v1::AdaptEvent& e) { return stream->Write(e); });
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <grpcpp/support/status.h>

#include "amesh/generate/adapt.h"
#include "amesh/quality/quality_report.h"
#include "amesh/server/upload.h"
#include "amesh/v1/mesh_adapter.pb.h"

namespace amesh::server {

// The generator entry point (amesh::adapt; tests substitute their own).
using AdaptFn = std::function<Expected<AdaptResult>(const AdaptInput&, const AdaptOptions&,
                                                    const ProgressFn&, const CancelFn&)>;

struct TransferredField {
  std::string name;
  std::vector<double> values;  // one per vertex of the new mesh
};

struct JobOutput {
  std::string request_id;
  AdaptResult result;
  std::vector<TransferredField> fields;
  std::vector<StageTiming> server_timings;  // "server.prepare", "server.adapt", ...
  std::uint32_t output_chunk_bytes = 256u << 10;
  bool skip_report = false;
  std::uint64_t bytes_out = 0;  // filled by emit_events
};

// The core's options for a request's header (max_vertices: the smaller of the request's and
// the server's limit).
AdaptOptions to_core_options(const v1::AdaptOptions& o, const Limits& limits);

// header.geometry as the core's Domain (curves, and the polylines through them), validated.
// INVALID_ARGUMENT naming the field ("header.geometry.loops[1].curves[0].arc: radius must be
// > 0", "header.geometry: loop 0 curve 2 ends at ... (the chain is not closed)").
grpc::Status to_core_domain(const v1::Geometry& geometry, Domain* out);

// Converts, meshes and transfers. Errors: INVALID_ARGUMENT naming the field (e.g. a boundary
// that is not closed or crosses itself: "boundary_edges: ..."; an unknown analytic metric:
// "header.metric.analytic: ..."), RESOURCE_EXHAUSTED over the output vertex limit, CANCELLED
// when `cancel` said stop, or what the core returned.
grpc::Status execute(Upload&& upload, const Limits& limits, const AdaptFn& adapt,
                     const ProgressFn& progress, const CancelFn& cancel, JobOutput* out);

// Sends AdaptResult, MeshChunk*, FieldChunk* and the QualityReport (last) to `sink`; false as
// soon as the sink returns false (the client went away).
bool emit_events(JobOutput& out, const std::function<bool(const v1::AdaptEvent&)>& sink);

// amesh::QualityReport -> its proto, field by field, and back (from_proto(to_proto(r)) == r).
void to_proto(const QualityReport& report, v1::QualityReport* out);
QualityReport from_proto(const v1::QualityReport& report);

}  // namespace amesh::server
