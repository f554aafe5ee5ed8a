// File: amesh/server/service.h
//
// MeshAdapterService: the amesh.v1.MeshAdapter implementation on gRPC's callback API: an open
// call holds no thread while it waits for the client (upload), for a worker (queue) or for the
// client to take the next message (download).
//  - Admission: at most workers + queue Adapt calls at once; one more gets RESOURCE_EXHAUSTED
//    (QuotaFailure "max_concurrent") immediately (never an unbounded backlog). CPU-bound work
//    (conversion, meshing, transfer, cutting the answer into messages) runs on a fixed pool of
//    `workers` threads. An admitted call keeps its slot until it is answered AND its worker has
//    stopped and dropped its memory, so in_flight() never under-counts.
//  - Upload: UploadAssembler checks every message as it arrives. No message for
//    `upload_idle_timeout` (also before the first one) ends the call with DEADLINE_EXCEEDED
//    naming the limit, and frees its slot.
//  - Deadlines: the client's deadline, capped by `max_call_duration` from the start of the
//    call; past it the call ends with DEADLINE_EXCEEDED (naming the server's limit when it was
//    the server's) and the core's cancel predicate says stop.
//  - Cancellation: a cancelled or expired call is answered at once; the core's cancel predicate
//    sees it on its next poll (the core polls at least every few ms) and the worker stops. A
//    call still waiting for a worker is dropped at once with its memory and slot.
//  - Download: flow-controlled, one StartWrite in flight and at most a few messages queued; the
//    worker that made the result cuts the next message only when the stream has room, so the
//    memory of a call is its result plus a few chunks. A client that takes no message for
//    `download_stall_timeout` is cut off (DEADLINE_EXCEEDED), freeing that worker.
//  - Progress: a "queued" event when the call has to wait for a worker, then at most one
//    Progress per stage per `progress_interval`.
//  - Auth: with `auth_token` set, every call needs "authorization: Bearer <token>" (compared in
//    constant time; UNAUTHENTICATED otherwise; the health service stays open for probes).
//  - Draining: after begin_drain() new Adapt calls get UNAVAILABLE; running ones finish.
//  - No exception escapes a reactor callback or a worker (bad_alloc becomes
//    RESOURCE_EXHAUSTED, anything else INTERNAL). Every Adapt answer carries the trailing
//    metadata "amesh-request-id". One log event and one metrics update per call, when it is over
//    (answered and its worker stopped).
//
//   ServiceOptions opt;
//   opt.workers = 4; opt.queue = 8; opt.limits.max_vertices = 2'000'000;
//   MeshAdapterService service(opt);
//   builder.RegisterService(&service);
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include <grpcpp/server_context.h>

#include "amesh/server/log.h"
#include "amesh/server/metrics.h"
#include "amesh/server/pipeline.h"
#include "amesh/server/upload.h"
#include "amesh/v1/mesh_adapter.grpc.pb.h"

namespace amesh::server {

class WorkerPool;
class CallTimer;
class AdaptCall;

struct ServiceOptions {
  Limits limits;
  int workers = 0;         // concurrent adaptations; 0 = the number of cores
  int queue = -1;          // admitted calls that may wait for a worker; -1 = 2 x workers
  std::string auth_token;  // non-empty: require "authorization: Bearer <auth_token>"
  std::shared_ptr<spdlog::logger> logger;  // null: no logs
  LogFormat log_format = LogFormat::kText;
  std::shared_ptr<Metrics> metrics;  // null: no metrics
  AdaptFn adapt;                     // null: amesh::adapt (tests substitute slow/fake ones)
  std::chrono::milliseconds progress_interval{100};  // at most one Progress per stage per this
  std::chrono::milliseconds cancel_wait{10000};      // a cancelled worker running longer: a warning
  // Longest wait for the next upload message (and for the first); 0: none.
  std::chrono::milliseconds upload_idle_timeout{30000};
  // Longest wait for the client to take a message it was sent (progress, result); 0: none.
  std::chrono::milliseconds download_stall_timeout{60000};
  // Server-side cap on an Adapt call, on top of the client's deadline; 0: none.
  std::chrono::milliseconds max_call_duration{3600000};
};

class MeshAdapterService final : public v1::MeshAdapter::CallbackService {
 public:
  explicit MeshAdapterService(ServiceOptions options);
  ~MeshAdapterService() override;

  grpc::ServerBidiReactor<v1::AdaptRequest, v1::AdaptEvent>* Adapt(
      grpc::CallbackServerContext* context) override;
  grpc::ServerUnaryReactor* GetCapabilities(grpc::CallbackServerContext* context,
                                            const v1::GetCapabilitiesRequest* request,
                                            v1::Capabilities* response) override;

  // New Adapt calls get UNAVAILABLE from now on.
  void begin_drain() { draining_.store(true); }
  bool draining() const { return draining_.load(); }
  int in_flight() const { return admitted_.load(); }  // admitted Adapt calls not yet over
  int queued() const { return queued_.load(); }       // of which waiting for a worker
  int workers() const { return workers_; }
  int queue_capacity() const { return queue_; }
  const ServiceOptions& options() const { return opt_; }
  // Waits until no admitted call is left (every worker stopped); false on timeout.
  bool wait_idle(std::chrono::milliseconds timeout) const;

  // Fills `caps` (also used by the CLI's --local capabilities).
  void capabilities(v1::Capabilities* caps) const;

 private:
  friend class AdaptCall;
  struct CallInfo {
    std::string method;
    std::string request_id;
    std::string peer;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point answered{};  // when the status was sent
    std::uint64_t bytes_in = 0, bytes_out = 0, vertices_in = 0, vertices_out = 0;
    double cancel_ms = -1.0;
  };
  grpc::Status check_auth(const grpc::CallbackServerContext* context) const;
  void finish_call(const CallInfo& info, const grpc::Status& status) const;
  std::string next_request_id();
  bool try_admit();
  void release_slot();
  void release_slot_count();
  void leave_queue();

  ServiceOptions opt_;
  int workers_ = 1, queue_ = 2;
  std::unique_ptr<CallTimer> timer_;
  std::unique_ptr<WorkerPool> pool_;
  std::atomic<bool> draining_{false};
  std::atomic<int> admitted_{0}, queued_{0};
  std::atomic<std::uint64_t> counter_{0};
  std::string id_prefix_;
  mutable std::mutex idle_mu_;
  mutable std::condition_variable idle_cv_;
};

}  // namespace amesh::server
