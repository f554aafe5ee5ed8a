// Error: decoding a gRPC status and its google.rpc.Status details.
#include "amesh/client/error.h"

#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"

namespace amesh::client {

const char* status_code_name(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::UNKNOWN:
      return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS:
      return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED:
      return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE:
      return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED:
      return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS:
      return "DATA_LOSS";
    default:
      return "UNKNOWN";
  }
}

Error Error::from_status(const grpc::Status& status) {
  Error e(status.error_code(), status.error_message());
  if (status.error_details().empty()) return e;
  e.details = status.error_details();
  google::rpc::Status rich;
  if (!rich.ParseFromString(e.details)) return e;
  for (const auto& any : rich.details()) {
    if (any.Is<google::rpc::BadRequest>()) {
      google::rpc::BadRequest br;
      if (any.UnpackTo(&br)) {
        for (const auto& v : br.field_violations())
          e.violations.push_back({v.field(), v.description()});
      }
    } else if (any.Is<google::rpc::QuotaFailure>()) {
      google::rpc::QuotaFailure qf;
      if (any.UnpackTo(&qf)) {
        for (const auto& v : qf.violations())
          e.quota_violations.push_back({v.subject(), v.description()});
      }
    }
  }
  return e;
}

std::string Error::code_name() const { return status_code_name(code); }

std::string Error::to_string() const {
  std::string s = code_name();
  if (!message.empty()) s += ": " + message;
  return s;
}

}  // namespace amesh::client
