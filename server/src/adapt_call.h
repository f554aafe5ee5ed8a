// AdaptCall: the state of one Adapt call, shared by its reactor (gRPC callback API), its worker
// and its timers (private to the server; see amesh/server/service.h for the guarantees).
//
// Lifetimes and threads:
//  - The reactor owns a shared_ptr to the AdaptCall and drops it in OnDone (then deletes
//    itself); a running worker owns another; a queued task and the timers hold weak_ptrs.
//  - All state is guarded by mu_. Reactor operations (StartRead, StartWrite, Finish) are only
//    started under mu_, and OnDone nulls reactor_ under mu_, so a worker or timer thread never
//    touches a finished reactor. Finish is called once; no write starts after it.
//  - The call is "over" when it has been answered and no worker runs for it any more: then its
//    slot is given back and it is logged and counted (before Finish when nothing runs, so a
//    client that got its answer sees the slot free).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <grpcpp/server_context.h>
#include <grpcpp/support/server_callback.h>

#include "amesh/server/service.h"
#include "call_timer.h"

namespace amesh::server {

class AdaptCall : public std::enable_shared_from_this<AdaptCall> {
 public:
  using Reactor = grpc::ServerBidiReactor<v1::AdaptRequest, v1::AdaptEvent>;
  using Clock = std::chrono::steady_clock;

  // Creates the call and its reactor (returned to gRPC, which deletes it after OnDone).
  static Reactor* start(MeshAdapterService& service, grpc::CallbackServerContext* context);
  ~AdaptCall();
  AdaptCall(const AdaptCall&) = delete;
  AdaptCall& operator=(const AdaptCall&) = delete;

  // Reactor callbacks (never throw).
  void on_read_done(bool ok);
  void on_write_done(bool ok);
  void on_cancel();
  void on_done();

 private:
  enum class Phase { kUpload, kQueued, kRunning, kStreaming };
  using Lock = std::unique_lock<std::mutex>;

  AdaptCall(MeshAdapterService& service, grpc::CallbackServerContext* context);

  // Everything below runs with mu_ held unless it says otherwise.
  // Runs f; whatever it throws ends the call (RESOURCE_EXHAUSTED, INTERNAL) instead.
  template <typename F>
  void guard(F&& f) noexcept;
  void begin();
  void read_done(bool ok);
  void submit();
  void work();  // on a pool thread, without mu_
  bool sink(Lock& lk, const v1::AdaptEvent& ev);
  void push_progress(v1::Progress p);
  void start_write();
  // Ends the call with `st` (no-op once finished): stops the worker, drops a queued job.
  void finish(grpc::Status st);
  void finish_if_ready();
  void maybe_over();
  void settle();  // slot back, memory dropped, logged and counted (once)
  void on_deadline();
  void on_watchdog();
  void arm_watchdog(Clock::time_point at);
  grpc::Status deadline_status() const;

  MeshAdapterService& s_;
  grpc::CallbackServerContext* const ctx_;
  std::mutex mu_;
  std::condition_variable room_;  // the worker waits for room in out_ while streaming
  Reactor* reactor_ = nullptr;    // null after OnDone
  MeshAdapterService::CallInfo info_;
  Phase phase_ = Phase::kUpload;
  bool admitted_ = false, finished_ = false, over_ = false, done_ = false;
  std::optional<grpc::Status> status_;  // the answer, once decided

  // Upload.
  v1::AdaptRequest in_;
  std::unique_ptr<UploadAssembler> assembler_;
  Clock::time_point last_read_{};
  double receive_s_ = 0.0;

  // Deadlines and timers.
  Clock::time_point client_deadline_ = Clock::time_point::max();
  Clock::time_point deadline_ = Clock::time_point::max();  // the client's, capped by the server
  bool server_capped_ = false;
  CallTimer::Handle deadline_timer_, watchdog_, hang_up_, cancel_watch_;

  // Worker hand-off.
  Upload upload_;
  std::atomic<bool> cancel_{false};
  bool worker_active_ = false, in_queue_ = false, worker_started_ = false;
  std::uint64_t ticket_ = 0;
  Clock::time_point accepted_{}, cancel_requested_{}, worker_finished_{};
  std::string last_stage_;
  Clock::time_point last_progress_{};

  // Download: out_ waits, writing_msg_ is in flight.
  std::deque<v1::AdaptEvent> out_;
  v1::AdaptEvent writing_msg_;
  bool writing_ = false;
  Clock::time_point write_started_{};
};

}  // namespace amesh::server
