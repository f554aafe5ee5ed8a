// Client: the MeshAdapter stub with chunked upload, reassembly, deadlines and cancellation.
#include "amesh/client/client.h"

#include <algorithm>
#include <atomic>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include <grpcpp/create_channel.h>
#include <grpcpp/support/channel_arguments.h>

#include "grpc/health/v1/health.grpc.pb.h"

namespace amesh::client {
namespace {

void prepare_context(grpc::ClientContext& ctx, const std::string& token, const Deadline& deadline) {
  if (deadline) ctx.set_deadline(*deadline);
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
}

// The channel's default service config: the load-balancing policy and the retry policy.
std::string service_config_json(const ClientOptions& o) {
  std::string cfg = "{";
  if (o.round_robin) cfg += R"("loadBalancingConfig": [{"round_robin": {}}])";
  if (o.retry_unavailable && o.retry_max_attempts > 1) {
    if (o.round_robin) cfg += ", ";
    // MeshAdapter only: a health check reports what it sees at once, it does not retry.
    cfg += R"("methodConfig": [{"name": [{"service": "amesh.v1.MeshAdapter"}],)"
           R"( "retryPolicy": {"maxAttempts": )" +
           std::to_string(std::min(o.retry_max_attempts, 5)) +
           R"(, "initialBackoff": "0.1s", "maxBackoff": "2s", "backoffMultiplier": 2,)"
           R"( "retryableStatusCodes": ["UNAVAILABLE"]}}])";
  }
  return cfg + "}";
}

// Sleeps `d` in small steps; false when the deadline would pass or the caller cancels first.
bool backoff_sleep(std::chrono::milliseconds d, const Deadline& deadline,
                   const Client::CancelFn& cancel) {
  const auto end = std::chrono::steady_clock::now() + d;
  if (deadline && std::chrono::system_clock::now() + d >= *deadline) return false;
  while (std::chrono::steady_clock::now() < end) {
    if (cancel && cancel()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace

std::shared_ptr<grpc::ChannelCredentials> tls_credentials(const std::string& root_ca_pem,
                                                          const std::string& client_cert_pem,
                                                          const std::string& client_key_pem) {
  grpc::SslCredentialsOptions o;
  o.pem_root_certs = root_ca_pem;
  o.pem_cert_chain = client_cert_pem;
  o.pem_private_key = client_key_pem;
  return grpc::SslCredentials(o);
}

Result<std::string> read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error(grpc::StatusCode::NOT_FOUND, "cannot open '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* health_status_name(HealthStatus status) {
  switch (status) {
    case HealthStatus::kServing:
      return "SERVING";
    case HealthStatus::kNotServing:
      return "NOT_SERVING";
    case HealthStatus::kServiceUnknown:
      return "SERVICE_UNKNOWN";
    default:
      return "UNKNOWN";
  }
}

Client::Client(const std::string& target, const ClientOptions& options)
    : token_(options.bearer_token), adapt_attempts_(std::max(1, options.adapt_attempts)) {
  grpc::ChannelArguments args;
  const std::string config = service_config_json(options);
  if (config != "{}") args.SetServiceConfigJSON(config);
  // On by default since gRPC 1.42; explicit so that an older library honours the policy too.
  if (options.retry_unavailable) args.SetInt(GRPC_ARG_ENABLE_RETRIES, 1);
  args.SetMaxReceiveMessageSize(options.max_receive_message_bytes);
  if (!options.tls_server_name.empty()) args.SetSslTargetNameOverride(options.tls_server_name);
  std::shared_ptr<grpc::ChannelCredentials> creds =
      options.credentials ? options.credentials : grpc::InsecureChannelCredentials();
  channel_ = grpc::CreateCustomChannel(target, creds, args);
  stub_ = v1::MeshAdapter::NewStub(channel_);
}

Client::Client(std::shared_ptr<grpc::Channel> channel, std::string bearer_token)
    : channel_(std::move(channel)),
      stub_(v1::MeshAdapter::NewStub(channel_)),
      token_(std::move(bearer_token)) {}

Result<AdaptOutput> Client::adapt(const Job& job, const ProgressFn& progress, Deadline deadline,
                                  const CancelFn& cancel) const {
  std::chrono::milliseconds backoff(100);
  std::minstd_rand jitter(std::random_device{}());
  for (int attempt = 1;; ++attempt) {
    Result<AdaptOutput> out = adapt_once(job, progress, deadline, cancel);
    if (out || out.error().code != grpc::StatusCode::UNAVAILABLE || attempt >= adapt_attempts_)
      return out;
    // Jittered: a wait between half the backoff and the backoff, so callers do not retry in step.
    const auto wait = std::chrono::milliseconds(
        backoff.count() / 2 + static_cast<long>(jitter() % (backoff.count() / 2 + 1)));
    if (!backoff_sleep(wait, deadline, cancel)) return out;
    backoff = std::min(backoff * 2, std::chrono::milliseconds(2000));
  }
}

Result<AdaptOutput> Client::adapt_once(const Job& job, const ProgressFn& progress,
                                       Deadline deadline, const CancelFn& cancel) const {
  const auto t0 = std::chrono::steady_clock::now();
  grpc::ClientContext ctx;
  prepare_context(ctx, token_, deadline);

  // Cancellation: a watcher polls the caller's predicate and cancels the call.
  std::atomic<bool> finished{false};
  std::thread watcher;
  if (cancel) {
    watcher = std::thread([&] {
      while (!finished.load(std::memory_order_acquire)) {
        if (cancel()) {
          ctx.TryCancel();
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    });
  }
  struct Joiner {
    std::atomic<bool>& f;
    std::thread& t;
    ~Joiner() {
      f.store(true, std::memory_order_release);
      if (t.joinable()) t.join();
    }
  } joiner{finished, watcher};

  TransferStats stats;
  auto stream = stub_->Adapt(&ctx);
  const bool sent = for_each_request(job, [&](const v1::AdaptRequest& m) {
    ++stats.messages_sent;
    stats.bytes_sent += m.ByteSizeLong();
    return stream->Write(m);
  });
  if (sent) stream->WritesDone();

  ResultAssembler assembler(progress);
  std::optional<Error> local_error;
  v1::AdaptEvent ev;
  while (stream->Read(&ev)) {
    ++stats.messages_received;
    stats.bytes_received += ev.ByteSizeLong();
    Result<bool> r = assembler.add(ev);
    if (!r) {
      local_error = r.error();
      ctx.TryCancel();
      break;
    }
  }
  const grpc::Status status = stream->Finish();
  if (local_error) return *local_error;
  if (!status.ok()) return Error::from_status(status);
  Result<AdaptOutput> out = assembler.finish();
  if (out) {
    out->stats = stats;
    out->stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return out;
}

Result<v1::Capabilities> Client::capabilities(Deadline deadline) const {
  grpc::ClientContext ctx;
  prepare_context(ctx, token_, deadline);
  v1::Capabilities caps;
  const grpc::Status st = stub_->GetCapabilities(&ctx, v1::GetCapabilitiesRequest(), &caps);
  if (!st.ok()) return Error::from_status(st);
  return caps;
}

Result<HealthStatus> Client::health(const std::string& service, Deadline deadline) const {
  auto stub = grpc::health::v1::Health::NewStub(channel_);
  grpc::ClientContext ctx;
  prepare_context(ctx, token_, deadline);
  grpc::health::v1::HealthCheckRequest req;
  req.set_service(service);
  grpc::health::v1::HealthCheckResponse resp;
  const grpc::Status st = stub->Check(&ctx, req, &resp);
  if (!st.ok()) return Error::from_status(st);
  return static_cast<HealthStatus>(resp.status());
}

}  // namespace amesh::client
