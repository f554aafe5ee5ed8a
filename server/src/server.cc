// AmeshServer: gRPC server assembly (credentials, health, reflection, metrics) and draining.
#include "amesh/server/server.h"

#include <thread>

#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/resource_quota.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>
#include <prometheus/exposer.h>
#include <prometheus/registry.h>

#include "grpc/health/v1/health.pb.h"
#include "reflection_service.h"

namespace amesh::server {
namespace {
constexpr const char* kServiceName = "amesh.v1.MeshAdapter";
constexpr int kMaxSyncThreads = 16;

}  // namespace

Expected<std::unique_ptr<AmeshServer>> AmeshServer::start(ServerOptions o) {
  std::unique_ptr<AmeshServer> s(new AmeshServer());
  if (!o.metrics_listen.empty() && !o.service.metrics)
    o.service.metrics = std::make_shared<Metrics>();
  s->metrics_ = o.service.metrics;
  s->logger_ = o.service.logger ? o.service.logger : null_logger();
  s->log_format_ = o.service.log_format;

  std::shared_ptr<grpc::ServerCredentials> creds;
  if (!o.tls_cert_pem.empty() || !o.tls_key_pem.empty()) {
    if (o.tls_cert_pem.empty() || o.tls_key_pem.empty())
      return failed_precondition("TLS needs both a certificate (--tls-cert) and a key (--tls-key)");
    grpc::SslServerCredentialsOptions so(
        o.client_ca_pem.empty() ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
                                : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
    so.pem_root_certs = o.client_ca_pem;
    so.pem_key_cert_pairs.push_back({o.tls_key_pem, o.tls_cert_pem});
    creds = grpc::SslServerCredentials(so);
  } else if (!o.client_ca_pem.empty()) {
    return failed_precondition("--client-ca (mTLS) needs --tls-cert and --tls-key");
  } else {
    creds = grpc::InsecureServerCredentials();
  }

  s->service_ = std::make_unique<MeshAdapterService>(o.service);
  grpc::EnableDefaultHealthCheckService(true);

  grpc::ServerBuilder b;
  b.AddListeningPort(o.listen, creds, &s->port_);
  b.RegisterService(s->service_.get());
  if (o.reflection) {
    // Referenced so that the health descriptors are linked in and reflection can describe them.
    (void)grpc::health::v1::HealthCheckRequest::descriptor();
    s->reflection_ = std::make_unique<ReflectionService>(
        o.service.auth_token, std::vector<std::string>{kServiceName, "grpc.health.v1.Health"});
    b.RegisterService(s->reflection_.get());
  }
  b.SetMaxReceiveMessageSize(static_cast<int>(o.service.limits.max_message_bytes));
  // Every service here (MeshAdapter, reflection, gRPC's default health service) is on the
  // callback API and takes no thread from this quota; it bounds any sync-API method added later.
  grpc::ResourceQuota quota("amesh-server");
  quota.SetMaxThreads(kMaxSyncThreads);
  b.SetResourceQuota(quota);
  s->server_ = b.BuildAndStart();
  if (!s->server_ || s->port_ == 0) {
    // gRPC says only that the port could not be added; with TLS a certificate and key that
    // do not parse or do not go together fail the same way, and are the likelier cause.
    if (creds != nullptr && (!o.tls_cert_pem.empty() || !o.tls_key_pem.empty()))
      return io_error("cannot listen on '" + o.listen +
                      "' with TLS: the certificate and key do not parse or do not go together "
                      "(--tls-cert, --tls-key, --client-ca), or the address is in use or invalid");
    return io_error("cannot listen on '" + o.listen + "' (address in use or invalid)");
  }
  if (auto* health = s->server_->GetHealthCheckService()) {
    health->SetServingStatus(true);
    health->SetServingStatus(kServiceName, true);
  }

  if (!o.metrics_listen.empty()) {
    try {
      // Short civetweb timeouts: a scrape is one small request, and stopping waits for them.
      s->exposer_ = std::make_unique<prometheus::Exposer>(
          std::vector<std::string>{"listening_ports", o.metrics_listen, "num_threads", "2",
                                   "request_timeout_ms", "250", "linger_timeout_ms", "0"});
      s->exposer_->RegisterCollectable(s->metrics_->registry());
      const auto ports = s->exposer_->GetListeningPorts();
      s->metrics_port_ = ports.empty() ? 0 : ports.front();
    } catch (const std::exception& e) {
      s->shutdown();
      return io_error("cannot serve metrics on '" + o.metrics_listen + "': " + e.what());
    }
  }
  return s;
}

AmeshServer::~AmeshServer() { shutdown(); }

std::shared_ptr<grpc::Channel> AmeshServer::in_process_channel() {
  return server_->InProcessChannel(grpc::ChannelArguments());
}

int AmeshServer::drain(std::chrono::milliseconds grace) {
  {
    std::lock_guard<std::mutex> lk(stop_mu_);
    if (stopped_) return 0;
  }
  if (auto* health = server_->GetHealthCheckService()) {
    health->SetServingStatus(false);
    health->SetServingStatus(kServiceName, false);
  }
  service_->begin_drain();
  log_event(*logger_, log_format_, spdlog::level::info, "draining",
            {{"in_flight", service_->in_flight()},
             {"grace_ms", static_cast<std::int64_t>(grace.count())}});
  const auto end = std::chrono::steady_clock::now() + grace;
  while (service_->in_flight() > 0 && std::chrono::steady_clock::now() < end && !cut_grace_.load())
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const int left = service_->in_flight();
  if (left > 0)
    log_event(*logger_, log_format_, spdlog::level::warn, "grace period over",
              {{"cancelling", left}});
  shutdown();
  return left;
}

void AmeshServer::shutdown() {
  std::lock_guard<std::mutex> lk(stop_mu_);
  if (stopped_) return;
  stopped_ = true;
  if (server_) {
    // Cancels what is still running: every call is answered at once and its worker sees the
    // cancellation on its next poll; wait for the workers too (their slots come back then).
    server_->Shutdown(std::chrono::system_clock::now() + std::chrono::milliseconds(50));
    server_->Wait();
    if (!service_->wait_idle(service_->options().cancel_wait))
      log_event(*logger_, log_format_, spdlog::level::warn, "workers still running at exit",
                {{"in_flight", service_->in_flight()}});
    log_event(*logger_, log_format_, spdlog::level::debug, "grpc stopped", {});
  }
  exposer_.reset();
  log_event(*logger_, log_format_, spdlog::level::debug, "metrics stopped", {});
}

}  // namespace amesh::server
