// MeshAdapterService: admission, upload, worker hand-off, cancellation, streaming, logging.
#include "amesh/server/service.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <new>
#include <random>
#include <thread>

#include <fmt/format.h>

#include "amesh/metric/analytic_field.h"
#include "amesh/server/grpc_status.h"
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

// Constant-time comparison (the token must not leak through timing).
bool equal_ct(std::string_view a, std::string_view b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff = static_cast<unsigned char>(diff | (x ^ y));
  }
  return diff == 0;
}

Clock::time_point steady_deadline(const grpc::ServerContext* ctx) {
  const auto dl = ctx->deadline();
  const auto now = std::chrono::system_clock::now();
  if (dl >= now + std::chrono::hours(24 * 365)) return Clock::time_point::max();
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(dl - now);
}

// What the handler and the worker share for one call.
struct Job {
  std::mutex mu;
  std::condition_variable cv;
  bool started = false, done = false, abandoned = false;
  std::deque<v1::Progress> progress;
  std::string last_stage;
  Clock::time_point last_progress{};
  std::atomic<bool> cancel{false};
  Clock::time_point deadline = Clock::time_point::max();
  Clock::time_point accepted = Clock::now();
  Clock::time_point cancel_requested{}, finished{};
  Upload upload;
  grpc::Status status;
  JobOutput out;
};

}  // namespace

struct MeshAdapterService::CallInfo {
  std::string method;
  std::string request_id;
  std::string peer;
  Clock::time_point start = Clock::now();
  std::uint64_t bytes_in = 0, bytes_out = 0, vertices_in = 0, vertices_out = 0;
  double cancel_ms = -1.0;
};

MeshAdapterService::MeshAdapterService(ServiceOptions options) : opt_(std::move(options)) {
  workers_ = opt_.workers > 0 ? opt_.workers
                              : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  queue_ = opt_.queue >= 0 ? opt_.queue : 2 * workers_;
  if (!opt_.logger) opt_.logger = null_logger();
  if (!opt_.adapt)
    opt_.adapt = [](const AdaptInput& in, const AdaptOptions& o, const ProgressFn& p,
                    const CancelFn& c) { return amesh::adapt(in, o, p, c); };
  pool_ = std::make_unique<WorkerPool>(workers_);
  std::random_device rd;
  id_prefix_ = fmt::format("{:08x}", rd());
}

MeshAdapterService::~MeshAdapterService() = default;

std::string MeshAdapterService::next_request_id() {
  return fmt::format("{}-{}", id_prefix_, counter_.fetch_add(1) + 1);
}

grpc::Status MeshAdapterService::check_auth(const grpc::ServerContext* ctx) const {
  if (opt_.auth_token.empty()) return grpc::Status::OK;
  const auto& md = ctx->client_metadata();
  const auto it = md.find("authorization");
  if (it == md.end())
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                        "missing 'authorization: Bearer <token>' metadata");
  const std::string_view v(it->second.data(), it->second.size());
  constexpr std::string_view kBearer = "Bearer ";
  if (v.substr(0, kBearer.size()) != kBearer)
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                        "the authorization metadata must be 'Bearer <token>'");
  if (!equal_ct(v.substr(kBearer.size()), opt_.auth_token))
    return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "invalid bearer token");
  return grpc::Status::OK;
}

void MeshAdapterService::finish_call(const CallInfo& info, const grpc::Status& st) const {
  const double seconds = std::chrono::duration<double>(Clock::now() - info.start).count();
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

grpc::Status MeshAdapterService::Adapt(
    grpc::ServerContext* context,
    grpc::ServerReaderWriter<v1::AdaptEvent, v1::AdaptRequest>* stream) {
  CallInfo info;
  info.method = "Adapt";
  grpc::Status st;
  try {
    info.peer = context->peer();
    info.request_id = next_request_id();
    st = adapt_call(context, stream, info);
  } catch (const std::bad_alloc&) {
    st = quota_failure("memory", "the server ran out of memory for this request");
  } catch (const std::exception& e) {
    st = grpc::Status(grpc::StatusCode::INTERNAL, fmt::format("internal error: {}", e.what()));
  } catch (...) {
    st = grpc::Status(grpc::StatusCode::INTERNAL, "internal error (unknown exception)");
  }
  try {
    context->AddTrailingMetadata("amesh-request-id", info.request_id);
    finish_call(info, st);
  } catch (...) {
  }
  return st;
}

grpc::Status MeshAdapterService::adapt_call(
    grpc::ServerContext* context,
    grpc::ServerReaderWriter<v1::AdaptEvent, v1::AdaptRequest>* stream, CallInfo& info) {
  AMESH_GRPC_RETURN_IF_ERROR(check_auth(context));
  if (draining_.load())
    return grpc::Status(grpc::StatusCode::UNAVAILABLE,
                        "the server is draining (shutting down): retry on another replica");

  // Admission: workers + queue calls at most, the next one is refused at once.
  const int capacity = workers_ + queue_;
  if (admitted_.fetch_add(1) >= capacity) {
    admitted_.fetch_sub(1);
    return quota_failure(
        "max_concurrent",
        fmt::format("server busy: {} adaptations running or queued, the limit is {} workers + {} "
                    "queue slots (--max-concurrent, --queue); retry later",
                    capacity, workers_, queue_));
  }
  struct Admitted {
    MeshAdapterService* s;
    bool held = true;
    void release() {
      if (!held) return;
      held = false;
      s->admitted_.fetch_sub(1);
      if (s->opt_.metrics) s->opt_.metrics->in_flight_add(-1);
    }
    ~Admitted() { release(); }
  } admitted{this};
  if (opt_.metrics) opt_.metrics->in_flight_add(1);

  // Upload.
  const auto t_receive = Clock::now();
  UploadAssembler assembler(opt_.limits);
  {
    v1::AdaptRequest msg;
    while (stream->Read(&msg)) {
      grpc::Status s = assembler.add(msg);
      info.bytes_in = assembler.upload().bytes;
      if (!s.ok()) return s;
    }
  }
  const Clock::time_point deadline = steady_deadline(context);
  if (Clock::now() >= deadline)
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "deadline passed during the upload");
  if (context->IsCancelled())
    return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client during the upload");
  AMESH_GRPC_RETURN_IF_ERROR(assembler.finish());
  const double receive_s = std::chrono::duration<double>(Clock::now() - t_receive).count();

  auto job = std::make_shared<Job>();
  job->upload = assembler.take();
  if (job->upload.header.request_id().empty())
    job->upload.header.set_request_id(info.request_id);
  else
    info.request_id = job->upload.header.request_id();
  info.vertices_in = job->upload.num_vertices();
  job->deadline = deadline;

  // Hand over to a worker.
  queued_.fetch_add(1);
  if (opt_.metrics) opt_.metrics->queue_depth_add(1);
  const auto t_queue = Clock::now();
  auto left_queue = [this] {
    queued_.fetch_sub(1);
    if (opt_.metrics) opt_.metrics->queue_depth_add(-1);
  };
  const Limits limits = opt_.limits;
  const AdaptFn adapt = opt_.adapt;
  const auto interval = opt_.progress_interval;
  pool_->submit([job, limits, adapt, interval, left_queue, t_queue] {
    Upload up;
    {
      std::lock_guard<std::mutex> lk(job->mu);
      left_queue();
      if (job->abandoned) return;  // the handler gave up while we were queued
      job->started = true;
      up = std::move(job->upload);
    }
    job->out.server_timings.push_back(
        {"server.queue", std::chrono::duration<double>(Clock::now() - t_queue).count()});
    const CancelFn cancel = [j = job.get()] {
      return j->cancel.load(std::memory_order_relaxed) || Clock::now() >= j->deadline;
    };
    const ProgressFn progress = [j = job.get(), interval](const Progress& p) {
      const auto now = Clock::now();
      std::lock_guard<std::mutex> lk(j->mu);
      const bool same_stage = p.stage == j->last_stage;
      if (same_stage && now - j->last_progress < interval && p.fraction < 1.0) return;
      v1::Progress ev;
      ev.set_stage(std::string(p.stage));
      ev.set_fraction(p.fraction);
      ev.set_vertices(static_cast<std::uint64_t>(std::max<std::int64_t>(0, p.vertices)));
      ev.set_elapsed_seconds(std::chrono::duration<double>(now - j->accepted).count());
      if (j->progress.size() >= 64) j->progress.pop_front();
      j->progress.push_back(std::move(ev));
      j->last_stage = std::string(p.stage);
      j->last_progress = now;
      j->cv.notify_all();
    };
    grpc::Status st;
    try {
      st = execute(std::move(up), limits, adapt, progress, cancel, &job->out);
    } catch (const std::bad_alloc&) {
      st = quota_failure("memory", "the server ran out of memory for this request");
    } catch (const std::exception& e) {
      st = grpc::Status(grpc::StatusCode::INTERNAL, fmt::format("internal error: {}", e.what()));
    } catch (...) {
      st = grpc::Status(grpc::StatusCode::INTERNAL, "internal error (unknown exception)");
    }
    std::lock_guard<std::mutex> lk(job->mu);
    job->status = std::move(st);
    job->done = true;
    job->finished = Clock::now();
    job->cv.notify_all();
  });

  // Relay progress while the worker runs; watch for cancellation and the deadline.
  bool client_cancelled = false, sent_queued = false;
  for (;;) {
    std::deque<v1::Progress> events;
    bool done = false, started = false;
    {
      std::unique_lock<std::mutex> lk(job->mu);
      job->cv.wait_for(lk, opt_.poll, [&] { return job->done || !job->progress.empty(); });
      events.swap(job->progress);
      done = job->done;
      started = job->started;
    }
    if (!started && !sent_queued && !client_cancelled) {
      sent_queued = true;
      v1::Progress q;
      q.set_stage("queued");
      q.set_elapsed_seconds(std::chrono::duration<double>(Clock::now() - job->accepted).count());
      events.push_front(q);
    }
    for (v1::Progress& p : events) {
      if (client_cancelled) break;
      v1::AdaptEvent ev;
      *ev.mutable_progress() = std::move(p);
      info.bytes_out += ev.ByteSizeLong();
      if (!stream->Write(ev)) client_cancelled = true;
    }
    if (done) break;
    const auto now = Clock::now();
    if (!client_cancelled && context->IsCancelled()) client_cancelled = true;
    if ((client_cancelled || now >= deadline) && !job->cancel.load()) {
      job->cancel_requested = now;
      job->cancel.store(true);
      // The client already has its answer and may retry at once: free the slot now (the
      // worker stops within the core's polling interval, the next job waits that long).
      admitted.release();
    }
    if (job->cancel.load()) {
      std::lock_guard<std::mutex> lk(job->mu);
      if (!job->started) {  // still queued: drop it, and its memory, right away
        job->abandoned = true;
        job->upload = Upload();
        break;
      }
      if (now - job->cancel_requested > opt_.cancel_wait) break;  // the core did not stop
    }
  }

  auto ms_between = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  if (job->cancel.load()) {
    {
      std::lock_guard<std::mutex> lk(job->mu);
      if (job->done && job->started)
        info.cancel_ms = ms_between(job->cancel_requested, job->finished);
    }
    if (client_cancelled)
      return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client");
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                        "the deadline passed; the meshing was stopped");
  }
  grpc::Status st;
  {
    std::lock_guard<std::mutex> lk(job->mu);
    st = job->status;
  }
  if (!st.ok()) {
    if (st.error_code() == grpc::StatusCode::CANCELLED && Clock::now() >= deadline) {
      info.cancel_ms = std::max(0.0, ms_between(deadline, job->finished));
      return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                          "the deadline passed; the meshing was stopped");
    }
    return st;
  }

  // Stream the answer from this thread (the worker is already free for the next call).
  info.vertices_out = job->out.result.mesh.xy.size();
  job->out.server_timings.insert(job->out.server_timings.begin(), {"server.receive", receive_s});
  const bool ok =
      emit_events(job->out, [&](const v1::AdaptEvent& ev) { return stream->Write(ev); });
  info.bytes_out += job->out.bytes_out;
  if (!ok)
    return grpc::Status(grpc::StatusCode::CANCELLED,
                        "the client went away while the result was streamed");
  return grpc::Status::OK;
}

grpc::Status MeshAdapterService::GetCapabilities(grpc::ServerContext* context,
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
  } catch (const std::exception& e) {
    st = grpc::Status(grpc::StatusCode::INTERNAL, fmt::format("internal error: {}", e.what()));
  } catch (...) {
    st = grpc::Status(grpc::StatusCode::INTERNAL, "internal error (unknown exception)");
  }
  try {
    finish_call(info, st);
  } catch (...) {
  }
  return st;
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
  for (const char* s : {"queued", "boundary", "triangulate", "scaffold", "insert", "fill",
                        "reconnect", "smooth", "quads", "report"})
    caps->add_output_stages(s);
}

}  // namespace amesh::server
