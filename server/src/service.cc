// MeshAdapterService: options, admission counters, auth, the per-call log and metrics, and
// GetCapabilities; one Adapt call is an AdaptCall (adapt_call.cc).
#include "amesh/server/service.h"

#include <algorithm>
#include <new>
#include <random>
#include <thread>

#include <fmt/format.h>

#include "adapt_call.h"
#include "amesh/metric/analytic_field.h"
#include "amesh/server/grpc_status.h"
#include "auth.h"
#include "call_timer.h"
#include "worker_pool.h"

#ifndef AMESH_VERSION
#define AMESH_VERSION "0.0.0"
#endif

namespace amesh::server {
namespace {

using Clock = std::chrono::steady_clock;

const char* code_name(grpc::StatusCode c) {
  switch (c) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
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

}  // namespace

MeshAdapterService::MeshAdapterService(ServiceOptions options) : opt_(std::move(options)) {
  workers_ = opt_.workers > 0 ? opt_.workers
                              : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  queue_ = opt_.queue >= 0 ? opt_.queue : 2 * workers_;
  if (!opt_.logger) opt_.logger = null_logger();
  if (!opt_.adapt)
    opt_.adapt = [](const AdaptInput& in, const AdaptOptions& o, const ProgressFn& p,
                    const CancelFn& c) { return amesh::adapt(in, o, p, c); };
  timer_ = std::make_unique<CallTimer>();
  pool_ = std::make_unique<WorkerPool>(workers_);
  std::random_device rd;
  id_prefix_ = fmt::format("{:08x}", rd());
}

MeshAdapterService::~MeshAdapterService() {
  // Workers first (the calls they still hold use the timer and the counters), then the timer.
  pool_.reset();
  timer_.reset();
}

std::string MeshAdapterService::next_request_id() {
  return fmt::format("{}-{}", id_prefix_, counter_.fetch_add(1) + 1);
}

grpc::Status MeshAdapterService::check_auth(const grpc::CallbackServerContext* ctx) const {
  return check_bearer(ctx->client_metadata(), opt_.auth_token);
}

bool MeshAdapterService::try_admit() {
  // Admission: workers + queue calls at most, the next one is refused at once.
  if (admitted_.fetch_add(1) >= workers_ + queue_) {
    release_slot_count();
    return false;
  }
  if (opt_.metrics) opt_.metrics->in_flight_add(1);
  return true;
}

void MeshAdapterService::release_slot() {
  if (opt_.metrics) opt_.metrics->in_flight_add(-1);
  release_slot_count();
}

void MeshAdapterService::release_slot_count() {
  std::lock_guard<std::mutex> lk(idle_mu_);
  if (admitted_.fetch_sub(1) == 1) idle_cv_.notify_all();
}

void MeshAdapterService::leave_queue() {
  queued_.fetch_sub(1);
  if (opt_.metrics) opt_.metrics->queue_depth_add(-1);
}

bool MeshAdapterService::wait_idle(std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lk(idle_mu_);
  return idle_cv_.wait_for(lk, timeout, [this] { return admitted_.load() == 0; });
}

void MeshAdapterService::finish_call(const CallInfo& info, const grpc::Status& st) const {
  const auto end = info.answered != Clock::time_point{} ? info.answered : Clock::now();
  const double seconds = std::chrono::duration<double>(end - info.start).count();
  const char* outcome = code_name(st.error_code());
  if (opt_.metrics)
    opt_.metrics->request_done(info.method, outcome, seconds, info.vertices_out, info.bytes_in,
                               info.bytes_out);
  std::vector<LogField> fields = {{"request_id", info.request_id},
                                  {"method", info.method},
                                  {"peer", info.peer},
                                  {"outcome", outcome},
                                  {"duration_ms", seconds * 1e3},
                                  {"bytes_in", info.bytes_in},
                                  {"bytes_out", info.bytes_out},
                                  {"vertices_in", info.vertices_in},
                                  {"vertices_out", info.vertices_out}};
  if (info.cancel_ms >= 0) fields.emplace_back("cancel_stop_ms", info.cancel_ms);
  if (!st.ok()) fields.emplace_back("message", st.error_message());
  const auto level = st.ok()                                         ? spdlog::level::info
                     : st.error_code() == grpc::StatusCode::INTERNAL ? spdlog::level::err
                                                                     : spdlog::level::warn;
  log_event(*opt_.logger, opt_.log_format, level, "request", fields);
}

grpc::ServerBidiReactor<v1::AdaptRequest, v1::AdaptEvent>* MeshAdapterService::Adapt(
    grpc::CallbackServerContext* context) {
  return AdaptCall::start(*this, context);
}

grpc::ServerUnaryReactor* MeshAdapterService::GetCapabilities(grpc::CallbackServerContext* context,
                                                              const v1::GetCapabilitiesRequest*,
                                                              v1::Capabilities* response) {
  CallInfo info;
  info.method = "GetCapabilities";
  grpc::Status st;
  try {
    info.peer = context->peer();
    info.request_id = next_request_id();
    st = check_auth(context);
    if (st.ok()) capabilities(response);
  } catch (const std::bad_alloc&) {
    st = quota_failure("memory", "the server ran out of memory for this request");
  } catch (const std::exception& e) {
    st = grpc::Status(grpc::StatusCode::INTERNAL, fmt::format("internal error: {}", e.what()));
  } catch (...) {
    st = grpc::Status(grpc::StatusCode::INTERNAL, "internal error (unknown exception)");
  }
  try {
    info.answered = Clock::now();
    finish_call(info, st);
  } catch (...) {
  }
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(st);
  return reactor;
}

void MeshAdapterService::capabilities(v1::Capabilities* caps) const {
  caps->set_api_version("amesh.v1");
  caps->set_server_version(AMESH_VERSION);
  for (const std::string& n : analytic_field_names()) caps->add_analytic_metrics(n);
  for (const char* s : {"analytic", "per_vertex", "from_field", "from_fields"})
    caps->add_metric_sources(s);
  caps->add_transfer_modes(v1::TRANSFER_MODE_P1);
  caps->add_transfer_modes(v1::TRANSFER_MODE_CONSERVATIVE);
  caps->add_placements(v1::PLACEMENT_ADVANCING_POINT);
  caps->add_placements(v1::PLACEMENT_ADVANCING_FRONT);
  caps->set_field_transfer(true);
  caps->set_max_vertices(opt_.limits.max_vertices);
  caps->set_max_request_bytes(opt_.limits.max_request_bytes);
  caps->set_max_message_bytes(opt_.limits.max_message_bytes);
  caps->set_default_output_chunk_bytes(opt_.limits.default_output_chunk_bytes);
  caps->set_max_output_chunk_bytes(opt_.limits.max_output_chunk_bytes);
  caps->set_workers(static_cast<std::uint32_t>(workers_));
  caps->set_queue(static_cast<std::uint32_t>(queue_));
  caps->set_auth_required(!opt_.auth_token.empty());
  const auto seconds = [](std::chrono::milliseconds d) { return d.count() / 1000.0; };
  caps->set_upload_idle_timeout_seconds(seconds(opt_.upload_idle_timeout));
  caps->set_download_stall_timeout_seconds(seconds(opt_.download_stall_timeout));
  caps->set_max_call_duration_seconds(seconds(opt_.max_call_duration));
  for (const char* s : {"queued", "boundary", "triangulate", "scaffold", "insert", "fill",
                        "reconnect", "smooth", "quads", "report"})
    caps->add_output_stages(s);
}

}  // namespace amesh::server
