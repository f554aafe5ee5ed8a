// File: amesh/server/metrics.h
//
// Prometheus metrics of the server (prometheus-cpp), exposed by AmeshServer on
// --metrics-listen at /metrics:
//   amesh_requests_total{method, outcome}          counter (outcome = gRPC code name)
//   amesh_request_duration_seconds{method}         histogram
//   amesh_vertices_produced_total                  counter (vertices of the meshes sent back)
//   amesh_requests_in_flight                       gauge (admitted Adapt calls)
//   amesh_queue_depth                              gauge (admitted calls waiting for a worker)
//   amesh_upload_bytes_total / amesh_download_bytes_total   counters
//
//   auto metrics = std::make_shared<Metrics>();
//   metrics->request_done("Adapt", "OK", 0.25, 12000);
//   std::string text = metrics->serialize();   // Prometheus text format
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace prometheus {
class Registry;
}

namespace amesh::server {

class Metrics {
 public:
  Metrics();
  ~Metrics();
  Metrics(const Metrics&) = delete;
  Metrics& operator=(const Metrics&) = delete;

  void request_done(const std::string& method, const std::string& outcome, double seconds,
                    std::uint64_t vertices_out, std::uint64_t bytes_in, std::uint64_t bytes_out);
  void in_flight_add(double delta);
  void queue_depth_add(double delta);

  std::shared_ptr<prometheus::Registry> registry() const;
  // Everything in the Prometheus text exposition format.
  std::string serialize() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace amesh::server
