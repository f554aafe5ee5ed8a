// AdaptCall: admission, upload, worker hand-off, progress relay, flow-controlled download,
// timers, and the end of a call (see adapt_call.h for the locking and lifetime rules).
#include "adapt_call.h"

#include <algorithm>
#include <new>
#include <utility>

#include <fmt/format.h>

#include "amesh/server/grpc_status.h"
#include "worker_pool.h"

namespace amesh::server {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kMaxQueuedResult = 4;     // result messages waiting behind the one in flight
constexpr std::size_t kMaxQueuedProgress = 16;  // a client that reads no progress loses the oldest
// Without a stall timeout, how long an answered stream may stay open before it is cancelled.
constexpr auto kHangUpDefault = std::chrono::seconds(60);

Clock::time_point steady_deadline(const grpc::CallbackServerContext* ctx) {
  const auto dl = ctx->deadline();
  const auto now = std::chrono::system_clock::now();
  if (dl >= now + std::chrono::hours(24 * 365)) return Clock::time_point::max();
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(dl - now);
}

std::string duration_text(std::chrono::milliseconds d) {
  if (d.count() % 1000 == 0) return fmt::format("{} s", d.count() / 1000);
  return fmt::format("{} ms", d.count());
}

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

class AdaptReactor final : public AdaptCall::Reactor {
 public:
  explicit AdaptReactor(std::shared_ptr<AdaptCall> call) : call_(std::move(call)) {}
  void OnReadDone(bool ok) override { call_->on_read_done(ok); }
  void OnWriteDone(bool ok) override { call_->on_write_done(ok); }
  void OnCancel() override { call_->on_cancel(); }
  void OnDone() override {
    call_->on_done();
    delete this;
  }

 private:
  std::shared_ptr<AdaptCall> call_;
};

// Runs f (with mu_ held); whatever it throws ends the call instead of escaping.
template <typename Finish, typename F>
void guarded(Finish&& finish, F&& f) noexcept {
  try {
    f();
    return;
  } catch (const std::bad_alloc&) {
    try {
      finish(quota_failure("memory", "the server ran out of memory for this request"));
    } catch (...) {
    }
  } catch (const std::exception& e) {
    try {
      finish(grpc::Status(grpc::StatusCode::INTERNAL, fmt::format("internal error: {}", e.what())));
    } catch (...) {
    }
  } catch (...) {
    try {
      finish(grpc::Status(grpc::StatusCode::INTERNAL, "internal error (unknown exception)"));
    } catch (...) {
    }
  }
}

}  // namespace

template <typename F>
void AdaptCall::guard(F&& f) noexcept {
  guarded([this](grpc::Status why) { finish(std::move(why)); }, std::forward<F>(f));
}

AdaptCall::AdaptCall(MeshAdapterService& service, grpc::CallbackServerContext* context)
    : s_(service), ctx_(context) {}

AdaptCall::Reactor* AdaptCall::start(MeshAdapterService& service,
                                     grpc::CallbackServerContext* context) {
  std::shared_ptr<AdaptCall> call(new AdaptCall(service, context));
  auto* reactor = new AdaptReactor(call);
  Lock lk(call->mu_);
  call->reactor_ = reactor;
  call->guard([c = call.get()] { c->begin(); });
  return reactor;
}

AdaptCall::~AdaptCall() {
  // Normally settled already; this covers a queued task that outlived its reactor.
  if (!over_) {
    try {
      settle();
    } catch (...) {
    }
  }
}

void AdaptCall::begin() {
  info_.method = "Adapt";
  info_.peer = ctx_->peer();
  info_.request_id = s_.next_request_id();
  if (grpc::Status st = s_.check_auth(ctx_); !st.ok()) return finish(std::move(st));
  if (s_.draining())
    return finish(grpc::Status(grpc::StatusCode::UNAVAILABLE,
                               "the server is draining (shutting down): retry on another replica"));
  if (!s_.try_admit()) {
    const int w = s_.workers(), q = s_.queue_capacity();
    return finish(quota_failure(
        "max_concurrent",
        fmt::format("server busy: {} adaptations running or queued, the limit is {} workers + {} "
                    "queue slots (--max-concurrent, --queue); retry later",
                    w + q, w, q)));
  }
  admitted_ = true;

  const auto now = Clock::now();
  client_deadline_ = steady_deadline(ctx_);
  deadline_ = client_deadline_;
  const auto cap = s_.opt_.max_call_duration;
  if (cap.count() > 0 && now + cap < deadline_) {
    deadline_ = now + cap;
    server_capped_ = true;
  }
  if (deadline_ != Clock::time_point::max()) {
    std::weak_ptr<AdaptCall> weak = weak_from_this();
    deadline_timer_ = s_.timer_->schedule(deadline_, [weak] {
      if (auto c = weak.lock()) {
        Lock lk(c->mu_);
        c->guard([p = c.get()] { p->on_deadline(); });
      }
    });
  }
  last_read_ = now;
  assembler_ = std::make_unique<UploadAssembler>(s_.opt_.limits);
  if (s_.opt_.upload_idle_timeout.count() > 0) arm_watchdog(now + s_.opt_.upload_idle_timeout);
  reactor_->StartRead(&in_);
}

void AdaptCall::on_read_done(bool ok) {
  Lock lk(mu_);
  guard([this, ok] { read_done(ok); });
}

void AdaptCall::read_done(bool ok) {
  if (finished_ || phase_ != Phase::kUpload) return;
  if (ok) {
    last_read_ = Clock::now();
    grpc::Status st = assembler_->add(in_);
    info_.bytes_in = assembler_->upload().bytes;
    if (!st.ok()) return finish(std::move(st));
    reactor_->StartRead(&in_);
    return;
  }
  in_ = v1::AdaptRequest();  // no read is outstanding any more
  if (ctx_->IsCancelled())
    return finish(
        grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client during the upload"));
  const auto now = Clock::now();
  if (now >= deadline_) return finish(deadline_status());
  if (grpc::Status st = assembler_->finish(); !st.ok()) return finish(std::move(st));
  receive_s_ = std::chrono::duration<double>(now - info_.start).count();
  upload_ = assembler_->take();
  assembler_.reset();
  if (upload_.header.request_id().empty())
    upload_.header.set_request_id(info_.request_id);
  else
    info_.request_id = upload_.header.request_id();
  info_.vertices_in = upload_.num_vertices();
  s_.timer_->cancel(watchdog_);
  watchdog_ = {};
  submit();
}

void AdaptCall::submit() {
  phase_ = Phase::kQueued;
  accepted_ = Clock::now();
  in_queue_ = true;
  worker_active_ = true;
  s_.queued_.fetch_add(1);
  if (s_.opt_.metrics) s_.opt_.metrics->queue_depth_add(1);
  // The task holds a weak_ptr while queued and a shared_ptr while it runs; mu_ is held here, so
  // the worker cannot start before the "queued" event is in out_.
  std::weak_ptr<AdaptCall> weak = weak_from_this();
  const WorkerPool::Ticket t = s_.pool_->submit([weak] {
    if (auto c = weak.lock()) c->work();
  });
  ticket_ = t.id;
  if (t.waits) {
    v1::Progress q;
    q.set_stage("queued");
    q.set_elapsed_seconds(0.0);
    push_progress(std::move(q));
  }
}

void AdaptCall::work() {
  Lock lk(mu_);
  if (in_queue_) {
    in_queue_ = false;
    s_.leave_queue();
  }
  if (finished_ || cancel_.load()) {
    worker_active_ = false;
    maybe_over();
    return;
  }
  worker_started_ = true;
  phase_ = Phase::kRunning;
  Upload up = std::move(upload_);
  upload_ = Upload();
  const double queue_s = std::chrono::duration<double>(Clock::now() - accepted_).count();
  lk.unlock();

  grpc::Status st;
  bool thrown = false, streamed = false, stream_ok = false;
  std::uint64_t bytes_out = 0;
  {
    JobOutput out;
    out.server_timings.push_back({"server.queue", queue_s});
    const CancelFn cancel = [this] {
      return cancel_.load(std::memory_order_relaxed) || Clock::now() >= deadline_;
    };
    const ProgressFn progress = [this](const Progress& p) {
      Lock l(mu_);
      if (finished_) return;
      const auto now = Clock::now();
      const bool same_stage = p.stage == last_stage_;
      if (same_stage && now - last_progress_ < s_.opt_.progress_interval && p.fraction < 1.0)
        return;
      v1::Progress ev;
      ev.set_stage(std::string(p.stage));
      ev.set_fraction(p.fraction);
      ev.set_vertices(static_cast<std::uint64_t>(std::max<std::int64_t>(0, p.vertices)));
      ev.set_elapsed_seconds(std::chrono::duration<double>(now - accepted_).count());
      last_stage_ = std::string(p.stage);
      last_progress_ = now;
      push_progress(std::move(ev));
    };
    try {
      st = execute(std::move(up), s_.opt_.limits, s_.opt_.adapt, progress, cancel, &out);
      if (st.ok() && !cancel()) {
        lk.lock();
        streamed = !finished_;
        if (streamed) {
          phase_ = Phase::kStreaming;
          info_.vertices_out = out.result.mesh.xy.size();
          out.server_timings.insert(out.server_timings.begin(), {"server.receive", receive_s_});
        }
        lk.unlock();
        if (streamed)
          stream_ok = emit_events(out, [this](const v1::AdaptEvent& ev) {
            Lock l(mu_);
            return sink(l, ev);
          });
        bytes_out = out.bytes_out;
      }
    } catch (const std::bad_alloc&) {
      thrown = true;
      st = quota_failure("memory", "the server ran out of memory for this request");
    } catch (const std::exception& e) {
      thrown = true;
      st = grpc::Status(grpc::StatusCode::INTERNAL, fmt::format("internal error: {}", e.what()));
    } catch (...) {
      thrown = true;
      st = grpc::Status(grpc::StatusCode::INTERNAL, "internal error (unknown exception)");
    }
    if (lk.owns_lock()) lk.unlock();
  }  // the upload and the result are freed here, before the slot can be given back

  lk.lock();
  worker_finished_ = Clock::now();
  worker_active_ = false;
  info_.bytes_out += bytes_out;
  if (cancel_requested_ != Clock::time_point{})
    info_.cancel_ms = ms_between(cancel_requested_, worker_finished_);
  guard([&] {
    if (finished_) return;
    if (thrown) return finish(std::move(st));
    if (streamed)
      return finish(stream_ok ? grpc::Status::OK
                              : grpc::Status(grpc::StatusCode::CANCELLED,
                                             "the client went away while the result was streamed"));
    if ((st.ok() || st.error_code() == grpc::StatusCode::CANCELLED) &&
        worker_finished_ >= deadline_) {
      info_.cancel_ms = std::max(0.0, ms_between(deadline_, worker_finished_));
      return finish(deadline_status());
    }
    if (st.ok())  // the call was cancelled while the result was being made
      return finish(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client"));
    finish(std::move(st));
  });
  maybe_over();
}

bool AdaptCall::sink(Lock& lk, const v1::AdaptEvent& ev) {
  room_.wait(lk, [this] { return finished_ || out_.size() < kMaxQueuedResult; });
  if (finished_) return false;
  out_.push_back(ev);
  start_write();
  return true;
}

void AdaptCall::push_progress(v1::Progress p) {
  if (finished_) return;
  v1::AdaptEvent ev;
  *ev.mutable_progress() = std::move(p);
  if (out_.size() >= kMaxQueuedProgress) out_.pop_front();
  out_.push_back(std::move(ev));
  start_write();
}

void AdaptCall::start_write() {
  if (writing_ || finished_ || out_.empty() || reactor_ == nullptr) return;
  writing_msg_ = std::move(out_.front());
  out_.pop_front();
  // Result messages are counted by emit_events.
  if (writing_msg_.has_progress()) info_.bytes_out += writing_msg_.ByteSizeLong();
  writing_ = true;
  write_started_ = Clock::now();
  room_.notify_all();
  const auto stall = s_.opt_.download_stall_timeout;
  if (stall.count() > 0 && watchdog_.id == 0) arm_watchdog(write_started_ + stall);
  reactor_->StartWrite(&writing_msg_);
}

void AdaptCall::on_write_done(bool ok) {
  Lock lk(mu_);
  guard([this, ok] {
    writing_ = false;
    room_.notify_all();
    if (finished_) return;
    if (!ok) {
      return finish(grpc::Status(grpc::StatusCode::CANCELLED,
                                 phase_ == Phase::kStreaming
                                     ? "the client went away while the result was streamed"
                                     : "cancelled by the client"));
    }
    start_write();
    finish_if_ready();
  });
}

void AdaptCall::on_cancel() {
  Lock lk(mu_);
  guard([this] {
    if (finished_) return;
    const bool expired =
        std::chrono::system_clock::now() + std::chrono::milliseconds(2) >= ctx_->deadline();
    if (expired) return finish(deadline_status());
    finish(grpc::Status(grpc::StatusCode::CANCELLED,
                        phase_ == Phase::kUpload ? "cancelled by the client during the upload"
                                                 : "cancelled by the client"));
  });
}

void AdaptCall::on_done() {
  Lock lk(mu_);
  done_ = true;
  reactor_ = nullptr;
  s_.timer_->cancel(hang_up_);
  hang_up_ = {};
}

void AdaptCall::on_deadline() {
  deadline_timer_ = {};
  if (finished_) return;
  finish(deadline_status());
}

void AdaptCall::arm_watchdog(Clock::time_point at) {
  s_.timer_->cancel(watchdog_);
  std::weak_ptr<AdaptCall> weak = weak_from_this();
  watchdog_ = s_.timer_->schedule(at, [weak] {
    if (auto c = weak.lock()) {
      Lock lk(c->mu_);
      c->guard([p = c.get()] { p->on_watchdog(); });
    }
  });
}

void AdaptCall::on_watchdog() {
  watchdog_ = {};
  if (finished_) return;
  const auto now = Clock::now();
  if (phase_ == Phase::kUpload) {
    const auto idle = s_.opt_.upload_idle_timeout;
    if (idle.count() <= 0) return;
    if (now - last_read_ >= idle)
      return finish(grpc::Status(
          grpc::StatusCode::DEADLINE_EXCEEDED,
          fmt::format("no upload message for {} (--upload-idle-timeout): the upload is abandoned",
                      duration_text(idle))));
    return arm_watchdog(last_read_ + idle);
  }
  const auto stall = s_.opt_.download_stall_timeout;
  if (!writing_ || stall.count() <= 0) return;
  if (now - write_started_ >= stall)
    return finish(
        grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                     fmt::format("the client took no message for {} (--download-stall-timeout)",
                                 duration_text(stall))));
  arm_watchdog(write_started_ + stall);
}

grpc::Status AdaptCall::deadline_status() const {
  const bool upload = phase_ == Phase::kUpload;
  if (server_capped_ && Clock::now() >= deadline_)
    return grpc::Status(
        grpc::StatusCode::DEADLINE_EXCEEDED,
        fmt::format("the call ran longer than the server's maximum call duration of {} "
                    "(--max-call-duration){}",
                    duration_text(s_.opt_.max_call_duration),
                    upload ? " during the upload" : "; the meshing was stopped"));
  return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                      upload ? "deadline passed during the upload"
                             : "the deadline passed; the meshing was stopped");
}

void AdaptCall::finish_if_ready() {
  if (!finished_ && status_ && status_->ok() && !writing_ && out_.empty()) finish(*status_);
}

void AdaptCall::finish(grpc::Status st) {
  if (finished_) return;
  const auto now = Clock::now();
  if (st.ok() && (writing_ || !out_.empty())) {  // sent after the last message
    status_ = std::move(st);
    return;
  }
  status_ = std::move(st);
  if (!status_->ok()) {
    if (!cancel_.exchange(true) && worker_started_ && worker_active_) {
      cancel_requested_ = now;
      std::weak_ptr<AdaptCall> weak = weak_from_this();
      cancel_watch_ = s_.timer_->schedule(now + s_.opt_.cancel_wait, [weak] {
        auto c = weak.lock();
        if (!c) return;
        Lock lk(c->mu_);
        if (!c->worker_active_) return;
        log_event(*c->s_.opt_.logger, c->s_.opt_.log_format, spdlog::level::warn,
                  "cancelled adaptation still running",
                  {{"request_id", c->info_.request_id},
                   {"waited_ms", ms_between(c->cancel_requested_, Clock::now())}});
      });
    }
    if (in_queue_ && s_.pool_->take_back(ticket_)) {  // never started: dropped at once
      in_queue_ = false;
      s_.leave_queue();
      worker_active_ = false;
    }
    upload_ = Upload();
    out_.clear();
  }
  s_.timer_->cancel(deadline_timer_);
  s_.timer_->cancel(watchdog_);
  deadline_timer_ = watchdog_ = {};
  try {
    ctx_->AddTrailingMetadata("amesh-request-id", info_.request_id);
  } catch (...) {
  }
  info_.answered = now;
  finished_ = true;
  room_.notify_all();
  maybe_over();
  if (reactor_ == nullptr) return;
  reactor_->Finish(*status_);
  // A client that takes not even the status (it stopped reading) is hung up on.
  const auto stall = s_.opt_.download_stall_timeout;
  std::weak_ptr<AdaptCall> weak = weak_from_this();
  hang_up_ = s_.timer_->schedule(now + (stall.count() > 0 ? stall : kHangUpDefault), [weak] {
    auto c = weak.lock();
    if (!c) return;
    Lock lk(c->mu_);
    if (!c->done_) c->ctx_->TryCancel();  // the context lives until OnDone
  });
}

void AdaptCall::maybe_over() {
  if (over_ || !finished_ || worker_active_) return;
  settle();
}

void AdaptCall::settle() {
  over_ = true;
  s_.timer_->cancel(deadline_timer_);
  s_.timer_->cancel(watchdog_);
  s_.timer_->cancel(cancel_watch_);
  deadline_timer_ = watchdog_ = cancel_watch_ = {};
  upload_ = Upload();
  assembler_.reset();
  out_.clear();
  if (in_queue_) {
    in_queue_ = false;
    s_.leave_queue();
  }
  try {
    s_.finish_call(
        info_, status_ ? *status_ : grpc::Status(grpc::StatusCode::CANCELLED, "never answered"));
  } catch (...) {
  }
  if (admitted_) {
    admitted_ = false;
    s_.release_slot();
  }
}

}  // namespace amesh::server
