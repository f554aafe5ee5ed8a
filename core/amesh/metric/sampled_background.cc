// AnalyticBackground: analytic fields sampled on a uniform unit-square grid (cases.py
// BackgroundMetric). Kept apart from analytic_field.cc so that the analytic fields link without
// the background-mesh machinery.
#include <string>

#include "amesh/metric/analytic_field.h"

namespace amesh {

Expected<std::shared_ptr<const BackgroundField>> make_sampled_background(
    const std::string& name, const std::map<std::string, double>& params, int n) {
  if (n < 1 || n > 4096) {
    return invalid_argument("sampled background of '" + name +
                            "': grid size n = " + std::to_string(n) + " outside [1, 4096]");
  }
  AMESH_ASSIGN_OR_RETURN(std::shared_ptr<const MetricField> field,
                         make_analytic_field(name, params));
  Mesh mesh = unit_square_grid(n);
  std::vector<Metric2> metrics;
  metrics.reserve(mesh.xy.size());
  for (Vec2 p : mesh.xy) metrics.push_back(field->at(p));
  // cases.py defines the "bg" source with the paper's log-Euclidean interpolation.
  return BackgroundField::create(std::move(mesh), std::move(metrics),
                                 MetricInterpolation::kLogEuclidean);
}

}  // namespace amesh
