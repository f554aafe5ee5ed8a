// File: amesh/common/status.h
//
// Status and Expected<T>: how every fallible amesh function reports failure. The core never
// throws, exits or aborts on bad input; it returns a Status naming what is wrong and where.
//
//   amesh::Expected<Mesh> m = amesh::io::read_mesh("in.mesh");
//   if (!m) { std::cerr << m.status().to_string(); return 1; }
//   use(*m);
//
//   AMESH_RETURN_IF_ERROR(check(x));             // propagate a Status
//   AMESH_ASSIGN_OR_RETURN(Mesh mesh, read(p));  // unwrap an Expected or propagate
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace amesh {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // the caller's input is wrong (bad value, bad index, non-SPD tensor)
  kParseError,          // a file or buffer is malformed (message names the line or byte offset)
  kNotFound,            // a file, case or name does not exist
  kIoError,             // the operating system refused a read or write
  kOutOfRange,          // a point is outside the domain, an index past the end
  kResourceExhausted,   // a limit was hit (vertex cap, memory guard)
  kCancelled,           // the caller's cancellation predicate said stop
  kFailedPrecondition,  // the operation cannot run in this state (e.g. invalid mesh)
  kUnimplemented,       // a feature that this build does not have
  kInternal,            // a bug: an invariant of amesh itself is broken
};

const char* status_code_name(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status ok_status() { return {}; }
  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "INVALID_ARGUMENT: triangle 12: vertex index 40 out of range [0, 30)".
  std::string to_string() const;
  // Returns a copy whose message is "context: message" (the code is kept).
  Status with_context(const std::string& context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status invalid_argument(std::string m) {
  return {StatusCode::kInvalidArgument, std::move(m)};
}
inline Status parse_error(std::string m) { return {StatusCode::kParseError, std::move(m)}; }
inline Status not_found(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status io_error(std::string m) { return {StatusCode::kIoError, std::move(m)}; }
inline Status out_of_range(std::string m) { return {StatusCode::kOutOfRange, std::move(m)}; }
inline Status resource_exhausted(std::string m) {
  return {StatusCode::kResourceExhausted, std::move(m)};
}
inline Status cancelled(std::string m) { return {StatusCode::kCancelled, std::move(m)}; }
inline Status failed_precondition(std::string m) {
  return {StatusCode::kFailedPrecondition, std::move(m)};
}
inline Status unimplemented(std::string m) { return {StatusCode::kUnimplemented, std::move(m)}; }
inline Status internal_error(std::string m) { return {StatusCode::kInternal, std::move(m)}; }

// A value or the Status that explains why there is none (a small std::expected for C++20).
template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(const T& value) : v_(value) {}        // NOLINT(google-explicit-constructor)
  Expected(T&& value) : v_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  // Must be a non-OK status; an OK status becomes an internal error.
  Expected(Status status)  // NOLINT(google-explicit-constructor)
      : v_(status.ok() ? internal_error("Expected built from an OK status") : std::move(status)) {}

  bool has_value() const { return v_.index() == 0; }
  explicit operator bool() const { return has_value(); }
  // The error; OK when a value is held.
  Status status() const { return has_value() ? Status() : std::get<1>(v_); }

  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, Status> v_;
};

}  // namespace amesh

#define AMESH_CONCAT_INNER_(a, b) a##b
#define AMESH_CONCAT_(a, b) AMESH_CONCAT_INNER_(a, b)

#define AMESH_RETURN_IF_ERROR(expr)        \
  do {                                     \
    ::amesh::Status amesh_st_ = (expr);    \
    if (!amesh_st_.ok()) return amesh_st_; \
  } while (0)

#define AMESH_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                 \
  if (!tmp) return tmp.status();                     \
  lhs = std::move(*tmp)

#define AMESH_ASSIGN_OR_RETURN(lhs, expr) \
  AMESH_ASSIGN_OR_RETURN_IMPL_(AMESH_CONCAT_(amesh_exp_, __LINE__), lhs, expr)
