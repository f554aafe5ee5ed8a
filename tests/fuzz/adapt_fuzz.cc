// libFuzzer harness: adapt() on small hostile domains. The bytes give one or two loops of 3-12
// points (on a coarse grid, so that valid domains are common, or arbitrary doubles), their refs
// and corners, a bounded metric (uniform, constant anisotropic, or a named analytic case) and the
// options, with a small max_vertices and a cancel predicate on a time budget. adapt() must answer
// an error Status or a valid mesh; never crash, hang or trip a sanitizer.
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include <fuzzer/FuzzedDataProvider.h>

#include "amesh/generate/adapt.h"
#include "amesh/mesh/mesh.h"
#include "amesh/metric/analytic_field.h"
#include "amesh/metric/metric_field.h"

namespace {

// The same tensor everywhere.
class ConstantField final : public amesh::MetricField {
 public:
  explicit ConstantField(amesh::Metric2 m) : m_(m) {}
  amesh::Metric2 at(amesh::Vec2, amesh::LocateHint&) const override { return m_; }
  std::string describe() const override { return "constant"; }

 private:
  amesh::Metric2 m_;
};

double coordinate(FuzzedDataProvider& in, bool on_grid) {
  if (on_grid) return in.ConsumeIntegralInRange<int>(-8, 8) / 8.0;
  return in.ConsumeFloatingPoint<double>();
}

amesh::BoundaryLoop make_loop(FuzzedDataProvider& in, bool on_grid) {
  amesh::BoundaryLoop loop;
  const int n = in.ConsumeIntegralInRange<int>(3, 12);
  for (int i = 0; i < n; ++i) {
    const double x = coordinate(in, on_grid);
    loop.points.push_back({x, coordinate(in, on_grid)});
  }
  if (in.ConsumeBool())
    for (int i = 0; i < n; ++i) loop.edge_refs.push_back(in.ConsumeIntegralInRange<int>(0, 4));
  if (in.ConsumeBool())
    for (int i = 0; i < n; ++i) loop.corner.push_back(in.ConsumeBool());
  return loop;
}

// Sizes stay in [1/64, 1] against a domain of at most [-1, 1]^2 on the grid.
std::shared_ptr<const amesh::MetricField> make_metric(FuzzedDataProvider& in) {
  const double h = std::ldexp(1.0, -in.ConsumeIntegralInRange<int>(0, 6));
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0:
      return std::make_shared<ConstantField>(amesh::Metric2::isotropic(h));
    case 1: {
      const double h2 = std::max(h / in.ConsumeIntegralInRange<int>(1, 64), 1.0 / 256);
      const double theta = in.ConsumeIntegralInRange<int>(0, 359) * (M_PI / 180);
      return std::make_shared<ConstantField>(amesh::Metric2::from_sizes(h, h2, theta));
    }
    default: {
      static const char* const kNames[] = {"cross", "circle", "diag", "chi", "isotropic_ramp"};
      const char* name = kNames[in.ConsumeIntegralInRange<int>(0, 4)];
      auto f = amesh::make_analytic_field(name, {{"scale", h * h}});
      if (!f) return std::make_shared<ConstantField>(amesh::Metric2::isotropic(h));
      return *f;
    }
  }
}

amesh::AdaptOptions make_options(FuzzedDataProvider& in) {
  amesh::AdaptOptions o;
  o.placement =
      in.ConsumeBool() ? amesh::Placement::kAdvancingPoint : amesh::Placement::kAdvancingFront;
  o.aligned = in.ConsumeBool();
  o.smoothing = in.ConsumeBool();
  o.quad_dominant = in.ConsumeBool();
  o.gradation = in.ConsumeBool() ? 1.0 + in.ConsumeIntegralInRange<int>(1, 20) / 10.0 : 0.0;
  o.hmin = in.ConsumeBool() ? std::ldexp(1.0, -in.ConsumeIntegralInRange<int>(2, 10)) : 0.0;
  o.hmax = in.ConsumeBool() ? std::ldexp(1.0, -in.ConsumeIntegralInRange<int>(0, 4)) : 0.0;
  o.max_vertices = in.ConsumeIntegralInRange<std::int64_t>(1, 3000);
  o.corner_angle_deg = in.ConsumeIntegralInRange<int>(0, 179);
  o.bend_limit = in.ConsumeBool();
  o.equilateral_below = in.ConsumeBool() ? in.ConsumeIntegralInRange<int>(1, 8) : 0.0;
  o.compute_report = in.ConsumeBool();
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const bool on_grid = in.ConsumeIntegralInRange<int>(0, 7) != 0;
  amesh::AdaptInput input;
  input.domain.loops.push_back(make_loop(in, on_grid));
  if (in.ConsumeBool()) input.domain.loops.push_back(make_loop(in, on_grid));
  input.metric = make_metric(in);
  const amesh::AdaptOptions options = make_options(in);

  // Far above what a few thousand vertices take; reaching it means the generator stopped
  // polling the predicate, which libFuzzer's -timeout then reports.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  auto r =
      amesh::adapt(input, options, {}, [&] { return std::chrono::steady_clock::now() > deadline; });
  if (r) {
    const amesh::MeshCheck check = amesh::check_valid(r->mesh);
    if (!check.ok()) {
      std::fprintf(stderr, "adapt() answered OK with an invalid mesh: %s\n",
                   check.status().message().c_str());
      std::abort();
    }
    if (r->mesh.num_vertices() > options.max_vertices) {
      std::fprintf(stderr, "adapt() answered %d vertices over max_vertices %lld\n",
                   r->mesh.num_vertices(), static_cast<long long>(options.max_vertices));
      std::abort();
    }
  }
  return 0;
}
