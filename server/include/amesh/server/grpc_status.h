// File: amesh/server/grpc_status.h
//
// Building gRPC statuses with rich details, and the one mapping from amesh::Status to
// grpc::Status. INVALID_ARGUMENT carries a google.rpc.BadRequest naming the field, and the
// message starts with the same path; RESOURCE_EXHAUSTED carries a google.rpc.QuotaFailure.
//
//   return bad_request("triangles.vertices[37]", "vertex index 912 out of range [0, 900)");
//   //  -> INVALID_ARGUMENT "triangles.vertices[37]: vertex index 912 out of range [0, 900)"
//   AMESH_GRPC_RETURN_IF_ERROR(assembler.add(msg));
#pragma once

#include <cstddef>
#include <string>

#include <grpcpp/support/status.h>

#include "amesh/common/status.h"

namespace amesh::server {

// `text` cut to at most max_bytes (at a UTF-8 boundary) and "... (N more bytes)" added.
std::string clip_text(const std::string& text, std::size_t max_bytes);

// INVALID_ARGUMENT "field: description" with BadRequest{field, description}. Each text is cut
// (field to 256 bytes, the rest to 1 KiB) so that the status fits the trailing metadata.
grpc::Status bad_request(const std::string& field, const std::string& description);
// RESOURCE_EXHAUSTED "message" with QuotaFailure{subject, message}.
grpc::Status quota_failure(const std::string& subject, const std::string& message);

// The gRPC code of a core status code (PARSE_ERROR and INVALID_ARGUMENT -> INVALID_ARGUMENT,
// CANCELLED -> CANCELLED, IO_ERROR -> INTERNAL, ...).
grpc::StatusCode to_grpc_code(StatusCode code);
// A core status as a gRPC status. INVALID_ARGUMENT / PARSE_ERROR become bad_request(field, ...)
// and RESOURCE_EXHAUSTED quota_failure(field, ...) (field: where in the request it came from).
grpc::Status to_grpc(const Status& status, const std::string& field = "request");

}  // namespace amesh::server

#define AMESH_GRPC_RETURN_IF_ERROR(expr)     \
  do {                                       \
    ::grpc::Status amesh_gst_ = (expr);      \
    if (!amesh_gst_.ok()) return amesh_gst_; \
  } while (0)
