// Prometheus metrics (prometheus-cpp core).
#include "amesh/server/metrics.h"

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>
#include <prometheus/text_serializer.h>

namespace amesh::server {

struct Metrics::Impl {
  std::shared_ptr<prometheus::Registry> registry = std::make_shared<prometheus::Registry>();
  prometheus::Family<prometheus::Counter>& requests =
      prometheus::BuildCounter()
          .Name("amesh_requests_total")
          .Help("gRPC calls by method and outcome (the gRPC status code name)")
          .Register(*registry);
  prometheus::Family<prometheus::Histogram>& durations =
      prometheus::BuildHistogram()
          .Name("amesh_request_duration_seconds")
          .Help("Wall time of gRPC calls, from the first message to the status")
          .Register(*registry);
  prometheus::Counter& vertices = prometheus::BuildCounter()
                                      .Name("amesh_vertices_produced_total")
                                      .Help("Vertices of the adapted meshes sent back")
                                      .Register(*registry)
                                      .Add({});
  prometheus::Counter& bytes_in = prometheus::BuildCounter()
                                      .Name("amesh_upload_bytes_total")
                                      .Help("Encoded bytes of Adapt uploads received")
                                      .Register(*registry)
                                      .Add({});
  prometheus::Counter& bytes_out = prometheus::BuildCounter()
                                       .Name("amesh_download_bytes_total")
                                       .Help("Encoded bytes of Adapt answers sent")
                                       .Register(*registry)
                                       .Add({});
  prometheus::Gauge& in_flight = prometheus::BuildGauge()
                                     .Name("amesh_requests_in_flight")
                                     .Help("Adapt calls admitted and not finished")
                                     .Register(*registry)
                                     .Add({});
  prometheus::Gauge& queue = prometheus::BuildGauge()
                                 .Name("amesh_queue_depth")
                                 .Help("Admitted Adapt calls waiting for a worker")
                                 .Register(*registry)
                                 .Add({});
};

Metrics::Metrics() : impl_(std::make_unique<Impl>()) {}
Metrics::~Metrics() = default;

void Metrics::request_done(const std::string& method, const std::string& outcome, double seconds,
                           std::uint64_t vertices_out, std::uint64_t bytes_in,
                           std::uint64_t bytes_out) {
  impl_->requests.Add({{"method", method}, {"outcome", outcome}}).Increment();
  static const prometheus::Histogram::BucketBoundaries kBuckets = {
      0.001, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60, 120, 300};
  impl_->durations.Add({{"method", method}}, kBuckets).Observe(seconds);
  impl_->vertices.Increment(static_cast<double>(vertices_out));
  impl_->bytes_in.Increment(static_cast<double>(bytes_in));
  impl_->bytes_out.Increment(static_cast<double>(bytes_out));
}

void Metrics::in_flight_add(double delta) { impl_->in_flight.Increment(delta); }
void Metrics::queue_depth_add(double delta) { impl_->queue.Increment(delta); }

std::shared_ptr<prometheus::Registry> Metrics::registry() const { return impl_->registry; }

std::string Metrics::serialize() const {
  prometheus::TextSerializer s;
  return s.Serialize(impl_->registry->Collect());
}

}  // namespace amesh::server
