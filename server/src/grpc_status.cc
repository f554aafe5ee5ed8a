// gRPC statuses with google.rpc details; the core -> gRPC status mapping.
#include "amesh/server/grpc_status.h"

#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"

namespace amesh::server {
namespace {

// A status travels in trailing metadata (8 KiB by default, message and details together): an
// echoed name of thousands of characters made the answer RESOURCE_EXHAUSTED instead of its code.
constexpr std::size_t kMaxText = 1024;

template <typename Detail>
grpc::Status with_detail(grpc::StatusCode code, const std::string& message, const Detail& d) {
  google::rpc::Status rich;
  rich.set_code(static_cast<int>(code));
  rich.set_message(message);
  rich.add_details()->PackFrom(d);
  return grpc::Status(code, message, rich.SerializeAsString());
}

}  // namespace

std::string clip_text(const std::string& text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return text;
  std::size_t cut = max_bytes;
  // Not inside a UTF-8 sequence: back up over continuation bytes (10xxxxxx).
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return text.substr(0, cut) + "... (" + std::to_string(text.size() - cut) + " more bytes)";
}

grpc::Status bad_request(const std::string& field, const std::string& description) {
  google::rpc::BadRequest br;
  auto* v = br.add_field_violations();
  const std::string f = clip_text(field, 256), d = clip_text(description, kMaxText);
  v->set_field(f);
  v->set_description(d);
  return with_detail(grpc::StatusCode::INVALID_ARGUMENT, f + ": " + d, br);
}

grpc::Status quota_failure(const std::string& subject, const std::string& message) {
  google::rpc::QuotaFailure qf;
  auto* v = qf.add_violations();
  const std::string m = clip_text(message, kMaxText);
  v->set_subject(clip_text(subject, 256));
  v->set_description(m);
  return with_detail(grpc::StatusCode::RESOURCE_EXHAUSTED, m, qf);
}

grpc::StatusCode to_grpc_code(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return grpc::StatusCode::OK;
    case StatusCode::kInvalidArgument:
    case StatusCode::kParseError:
      return grpc::StatusCode::INVALID_ARGUMENT;
    case StatusCode::kNotFound:
      return grpc::StatusCode::NOT_FOUND;
    case StatusCode::kOutOfRange:
      return grpc::StatusCode::OUT_OF_RANGE;
    case StatusCode::kResourceExhausted:
      return grpc::StatusCode::RESOURCE_EXHAUSTED;
    case StatusCode::kCancelled:
      return grpc::StatusCode::CANCELLED;
    case StatusCode::kFailedPrecondition:
      return grpc::StatusCode::FAILED_PRECONDITION;
    case StatusCode::kUnimplemented:
      return grpc::StatusCode::UNIMPLEMENTED;
    case StatusCode::kIoError:
    case StatusCode::kInternal:
      return grpc::StatusCode::INTERNAL;
  }
  return grpc::StatusCode::UNKNOWN;
}

grpc::Status to_grpc(const Status& status, const std::string& field) {
  if (status.ok()) return grpc::Status::OK;
  const grpc::StatusCode code = to_grpc_code(status.code());
  if (code == grpc::StatusCode::INVALID_ARGUMENT) return bad_request(field, status.message());
  if (code == grpc::StatusCode::RESOURCE_EXHAUSTED) return quota_failure(field, status.message());
  return grpc::Status(code, clip_text(status.message(), kMaxText));
}

}  // namespace amesh::server
