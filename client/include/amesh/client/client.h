// File: amesh/client/client.h
//
// Client: a thin C++ API over the amesh.v1.MeshAdapter stub. One channel per Client (cheap to
// share between threads: every call is independent). Targets are gRPC target strings:
// "localhost:50051", "dns:///amesh.example:50051", "ipv4:10.0.0.1:50051,10.0.0.2:50051"; with
// several addresses the calls are balanced round-robin (service config).
// Retries: the channel's service config carries a gRPC retry policy (ClientOptions::
// retry_unavailable, on by default): a call answered UNAVAILABLE before any of its answer arrived
// (a draining server, a replica that is gone or unreachable) is re-sent by gRPC with exponential
// backoff, to another replica under round-robin. gRPC cannot retry a call whose answer had
// started (a replica killed mid-stream); Client::adapt re-issues such a call from the start when
// the caller opts in with ClientOptions::adapt_attempts > 1 (Adapt has no side effects). Nothing
// else is retried: RESOURCE_EXHAUSTED "busy" is the caller's decision.
//
//   amesh::client::ClientOptions opt;
//   opt.bearer_token = "s3cret";                        // sent as "authorization: Bearer ..."
//   opt.credentials = amesh::client::tls_credentials(ca_pem);   // null = plaintext
//   opt.adapt_attempts = 3;                             // re-issue Adapt lost mid-stream
//   amesh::client::Client client("ipv4:127.0.0.1:50051,127.0.0.1:50052", opt);
//   auto out = client.adapt(job, [](const amesh::v1::Progress& p) { show(p); },
//                           std::chrono::system_clock::now() + std::chrono::seconds(30));
//   if (!out) { std::cerr << out.error().to_string(); return 1; }
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <grpcpp/channel.h>
#include <grpcpp/security/credentials.h>

#include "amesh/client/error.h"
#include "amesh/client/job.h"
#include "amesh/v1/mesh_adapter.grpc.pb.h"

namespace amesh::client {

struct ClientOptions {
  std::shared_ptr<grpc::ChannelCredentials> credentials;  // null: insecure (plaintext)
  std::string bearer_token;                               // empty: no authorization metadata
  bool round_robin = true;  // balance over every address of the target
  // TLS: the name to check the server certificate against, when it differs from the target's
  // host (tests: "localhost" while connecting to 127.0.0.1).
  std::string tls_server_name;
  int max_receive_message_bytes = 64 * 1024 * 1024;
  // gRPC retry policy for UNAVAILABLE (the MeshAdapter methods; health() is not retried): up to
  // retry_max_attempts attempts in all (gRPC caps it at 5), backoff 0.1 s doubling up to 2 s,
  // randomised. Applies only while no answer was received and the upload still fits gRPC's
  // per-call retry buffer (grpc.per_rpc_retry_buffer_size, 256 KiB by default).
  bool retry_unavailable = true;
  int retry_max_attempts = 5;
  // Opt-in: Client::adapt re-issues the whole call (upload included) when it ends UNAVAILABLE,
  // e.g. after its answer had started and the replica died; up to adapt_attempts calls in all,
  // 0.1 s backoff doubling up to 2 s between them, within the deadline and the cancel predicate.
  // 1 = one call (gRPC's own retries only).
  int adapt_attempts = 1;
};

// TLS channel credentials from PEM text: the CA to trust (empty: the system roots) and, for
// mTLS, the client's certificate chain and key.
std::shared_ptr<grpc::ChannelCredentials> tls_credentials(const std::string& root_ca_pem,
                                                          const std::string& client_cert_pem = {},
                                                          const std::string& client_key_pem = {});
// The whole content of a file (PEM, token), or NOT_FOUND naming the path.
Result<std::string> read_text_file(const std::string& path);

using Deadline = std::optional<std::chrono::system_clock::time_point>;

enum class HealthStatus { kUnknown = 0, kServing = 1, kNotServing = 2, kServiceUnknown = 3 };
const char* health_status_name(HealthStatus status);

class Client {
 public:
  using ProgressFn = std::function<void(const v1::Progress&)>;
  using CancelFn = std::function<bool()>;  // polled every few ms; true = cancel the call

  Client(const std::string& target, const ClientOptions& options = {});
  // Over an existing channel (in-process servers, custom credentials).
  explicit Client(std::shared_ptr<grpc::Channel> channel, std::string bearer_token = {});

  // Uploads the job in chunks, streams the answer back and reassembles it. Errors carry the
  // server's status and details; a cancelled call gives CANCELLED, an expired one
  // DEADLINE_EXCEEDED.
  Result<AdaptOutput> adapt(const Job& job, const ProgressFn& progress = {}, Deadline deadline = {},
                            const CancelFn& cancel = {}) const;

  Result<v1::Capabilities> capabilities(Deadline deadline = {}) const;
  // grpc.health.v1.Health/Check of `service` ("" = the server as a whole).
  Result<HealthStatus> health(const std::string& service = "", Deadline deadline = {}) const;

  const std::shared_ptr<grpc::Channel>& channel() const { return channel_; }

 private:
  Result<AdaptOutput> adapt_once(const Job& job, const ProgressFn& progress, Deadline deadline,
                                 const CancelFn& cancel) const;

  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::MeshAdapter::Stub> stub_;
  std::string token_;
  int adapt_attempts_ = 1;
};

}  // namespace amesh::client
