// File: amesh/server/server.h
//
// AmeshServer: a running gRPC server with the MeshAdapter service, grpc.health.v1.Health
// (gRPC's default health service: "" and "amesh.v1.MeshAdapter"), server reflection
// (grpc.reflection.v1alpha, amesh's own), optional TLS / mTLS, and an optional Prometheus
// endpoint. Used by the amesh-server binary and, in process, by the tests.
//  - Threads: every service is on gRPC's callback API, so an open stream (idle upload, idle
//    reflection stream, health Watch) holds no thread; the threads are gRPC's own, the
//    service's workers and one timer thread, whatever the number of clients.
//  - Auth: with a token (ServiceOptions::auth_token) MeshAdapter and reflection need it
//    (UNAUTHENTICATED at once otherwise); health stays open for probes.
//  - reflection = false: the reflection service is not registered (UNIMPLEMENTED).
//
//   ServerOptions opt;
//   opt.listen = "127.0.0.1:0";              // port 0: pick a free one
//   AMESH_ASSIGN_OR_RETURN(auto server, AmeshServer::start(opt));
//   std::cout << server->port();
//   ...
//   server->drain(std::chrono::seconds(30)); // NOT_SERVING, refuse new calls, let running ones
//                                            // finish (up to the grace period), then stop
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include <grpcpp/channel.h>
#include <grpcpp/server.h>

#include "amesh/common/status.h"
#include "amesh/server/service.h"

namespace prometheus {
class Exposer;
}

namespace amesh::server {

struct ServerOptions {
  std::string listen = "0.0.0.0:50051";
  ServiceOptions service;
  // TLS: certificate chain and key (PEM text); with client_ca_pem, clients must present a
  // certificate signed by that CA (mTLS). All empty: plaintext.
  std::string tls_cert_pem, tls_key_pem, client_ca_pem;
  std::string metrics_listen;  // "host:port" for /metrics; empty: no endpoint
  bool reflection = true;
};

class ReflectionService;

class AmeshServer {
 public:
  // Builds and starts the server. FAILED_PRECONDITION for inconsistent TLS options, IO_ERROR
  // when an address cannot be bound.
  static Expected<std::unique_ptr<AmeshServer>> start(ServerOptions options);
  ~AmeshServer();
  AmeshServer(const AmeshServer&) = delete;
  AmeshServer& operator=(const AmeshServer&) = delete;

  int port() const { return port_; }                  // the bound gRPC port
  int metrics_port() const { return metrics_port_; }  // 0 without --metrics-listen
  MeshAdapterService& service() { return *service_; }
  const std::shared_ptr<Metrics>& metrics() const { return metrics_; }
  // A channel to this server that bypasses the network stack (plaintext, no TLS).
  std::shared_ptr<grpc::Channel> in_process_channel();

  // Health NOT_SERVING, new Adapt calls refused (UNAVAILABLE), running calls given up to
  // `grace` to finish; then the server stops, cancelling whatever is left. Returns the number
  // of Adapt calls that were still running when the grace period ended.
  int drain(std::chrono::milliseconds grace);
  // Ends a drain's grace period now (from another thread, e.g. on a second signal).
  void end_grace_now() { cut_grace_.store(true); }
  // Stops at once (running calls are cancelled and answered; returns when their workers have
  // stopped, or after ServiceOptions::cancel_wait). Idempotent.
  void shutdown();

 private:
  AmeshServer() = default;

  std::unique_ptr<MeshAdapterService> service_;
  std::unique_ptr<ReflectionService> reflection_;
  std::unique_ptr<grpc::Server> server_;
  std::shared_ptr<Metrics> metrics_;
  std::unique_ptr<prometheus::Exposer> exposer_;
  std::shared_ptr<spdlog::logger> logger_;
  LogFormat log_format_ = LogFormat::kText;
  int port_ = 0, metrics_port_ = 0;
  std::atomic<bool> cut_grace_{false};
  std::mutex stop_mu_;
  bool stopped_ = false;
};

}  // namespace amesh::server
