// File: amesh/client/error.h
//
// Error and Result<T>: what the amesh client library returns instead of throwing. An Error is a
// gRPC status (code and message) plus the rich details the server attached: the
// google.rpc.BadRequest field violations of an INVALID_ARGUMENT ("triangles.vertices[37]") and
// the google.rpc.QuotaFailure violations of a RESOURCE_EXHAUSTED ("max_vertices").
//
//   amesh::client::Result<amesh::client::AdaptOutput> r = client.adapt(job);
//   if (!r) {
//     std::cerr << r.error().to_string() << "\n";     // "INVALID_ARGUMENT: vertices.xy[7]: ..."
//     for (auto& v : r.error().violations) std::cerr << v.field << "\n";
//     return 1;
//   }
//   use(r->mesh);
//
// The client library depends on the proto and gRPC only, not on the mesher (amesh_core).
#pragma once

#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <grpcpp/support/status.h>

namespace amesh::client {

struct Violation {
  std::string field;  // BadRequest: the request path; QuotaFailure: the limit's subject
  std::string description;
};

struct Error {
  grpc::StatusCode code = grpc::StatusCode::UNKNOWN;
  std::string message;
  std::vector<Violation> violations;        // from google.rpc.BadRequest details
  std::vector<Violation> quota_violations;  // from google.rpc.QuotaFailure details
  std::string details;                      // the raw serialized google.rpc.Status, if any

  Error() = default;
  Error(grpc::StatusCode c, std::string m) : code(c), message(std::move(m)) {}
  // From a gRPC status, decoding its google.rpc.Status details.
  static Error from_status(const grpc::Status& status);

  // "INVALID_ARGUMENT: vertices.xy[7]: coordinate is NaN (vertex 3, y)".
  std::string to_string() const;
  // "INVALID_ARGUMENT", "RESOURCE_EXHAUSTED", ...
  std::string code_name() const;
};

// The gRPC name of a status code ("DEADLINE_EXCEEDED").
const char* status_code_name(grpc::StatusCode code);

// A value or the Error that explains why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(const T& value) : v_(value) {}          // NOLINT(google-explicit-constructor)
  Result(T&& value) : v_(std::move(value)) {}    // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool has_value() const { return v_.index() == 0; }
  explicit operator bool() const { return has_value(); }
  const Error& error() const { return std::get<1>(v_); }

  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, Error> v_;
};

}  // namespace amesh::client
