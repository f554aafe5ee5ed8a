// File: amesh/server/service.h
//
// MeshAdapterService: the amesh.v1.MeshAdapter implementation (gRPC sync API).
//  - Admission: at most workers + queue Adapt calls at once; one more gets RESOURCE_EXHAUSTED
//    immediately (never an unbounded backlog). CPU-bound work (conversion, meshing, transfer)
//    runs on a fixed pool of `workers` threads; the handler thread reads the upload, relays
//    progress and streams the result.
//  - Cancellation: the handler polls ServerContext::IsCancelled() every `poll` and the core's
//    cancel predicate also checks the call's deadline, so a cancelled or expired call stops the
//    meshing within a few ms (the core polls at least every few ms) and frees its memory. Its
//    admission slot is given back as soon as the cancellation is seen (the client may retry at
//    once; its job then waits the few ms the cancelled one needs to stop).
//  - Auth: with `auth_token` set, every call needs "authorization: Bearer <token>"
//    (UNAUTHENTICATED otherwise; the health service stays open for probes).
//  - Draining: after begin_drain() new Adapt calls get UNAVAILABLE; running ones finish.
//  - No exception escapes a handler (anything thrown becomes INTERNAL, bad_alloc
//    RESOURCE_EXHAUSTED). One log event and one metrics update per call.
//
//   ServiceOptions opt;
//   opt.workers = 4; opt.queue = 8; opt.limits.max_vertices = 2'000'000;
//   MeshAdapterService service(opt);
//   builder.RegisterService(&service);
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include <grpcpp/server_context.h>

#include "amesh/server/log.h"
#include "amesh/server/metrics.h"
#include "amesh/server/pipeline.h"
#include "amesh/server/upload.h"
#include "amesh/v1/mesh_adapter.grpc.pb.h"

namespace amesh::server {

class WorkerPool;

struct ServiceOptions {
  Limits limits;
  int workers = 0;         // concurrent adaptations; 0 = the number of cores
  int queue = -1;          // admitted calls that may wait for a worker; -1 = 2 x workers
  std::string auth_token;  // non-empty: require "authorization: Bearer <auth_token>"
  std::shared_ptr<spdlog::logger> logger;  // null: no logs
  LogFormat log_format = LogFormat::kText;
  std::shared_ptr<Metrics> metrics;   // null: no metrics
  AdaptFn adapt;                      // null: amesh::adapt (tests substitute slow/fake ones)
  std::chrono::milliseconds poll{5};  // cancellation polling of a handler
  std::chrono::milliseconds progress_interval{100};  // at most one Progress per stage per this
  std::chrono::milliseconds cancel_wait{10000};      // longest wait for a cancelled job to stop
};

class MeshAdapterService final : public v1::MeshAdapter::Service {
 public:
  explicit MeshAdapterService(ServiceOptions options);
  ~MeshAdapterService() override;

  grpc::Status Adapt(grpc::ServerContext* context,
                     grpc::ServerReaderWriter<v1::AdaptEvent, v1::AdaptRequest>* stream) override;
  grpc::Status GetCapabilities(grpc::ServerContext* context,
                               const v1::GetCapabilitiesRequest* request,
                               v1::Capabilities* response) override;

  // New Adapt calls get UNAVAILABLE from now on.
  void begin_drain() { draining_.store(true); }
  bool draining() const { return draining_.load(); }
  int in_flight() const { return admitted_.load(); }  // admitted Adapt calls
  int queued() const { return queued_.load(); }       // of which waiting for a worker
  int workers() const { return workers_; }
  int queue_capacity() const { return queue_; }
  const ServiceOptions& options() const { return opt_; }

  // Fills `caps` (also used by the CLI's --local capabilities).
  void capabilities(v1::Capabilities* caps) const;

 private:
  struct CallInfo;
  grpc::Status check_auth(const grpc::ServerContext* context) const;
  grpc::Status adapt_call(grpc::ServerContext* context,
                          grpc::ServerReaderWriter<v1::AdaptEvent, v1::AdaptRequest>* stream,
                          CallInfo& info);
  void finish_call(const CallInfo& info, const grpc::Status& status) const;
  std::string next_request_id();

  ServiceOptions opt_;
  int workers_ = 1, queue_ = 2;
  std::unique_ptr<WorkerPool> pool_;
  std::atomic<bool> draining_{false};
  std::atomic<int> admitted_{0}, queued_{0};
  std::atomic<std::uint64_t> counter_{0};
  std::string id_prefix_;
};

}  // namespace amesh::server
