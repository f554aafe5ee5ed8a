#include "amesh/metric/interpolation.h"

#include <cmath>

#include "amesh/metric/sym2_spectral.h"

namespace amesh {

std::string to_string(MetricInterpolation mode) {
  switch (mode) {
    case MetricInterpolation::kLinearSize:
      return "linear-size";
    case MetricInterpolation::kLogEuclidean:
      return "log-euclidean";
    case MetricInterpolation::kLinearMetric:
      return "linear-metric";
  }
  return "linear-size";
}

Expected<MetricInterpolation> parse_metric_interpolation(std::string_view name) {
  for (MetricInterpolation m :
       {MetricInterpolation::kLinearSize, MetricInterpolation::kLogEuclidean,
        MetricInterpolation::kLinearMetric}) {
    if (name == to_string(m)) return m;
  }
  return invalid_argument("unknown metric interpolation '" + std::string(name.substr(0, 64)) +
                          "' (linear-size, log-euclidean or linear-metric)");
}

Sym2 to_interpolated(MetricInterpolation mode, const Metric2& m) {
  switch (mode) {
    case MetricInterpolation::kLinearSize: {
      const SymSpectral sp = sym_spectral(m.sym());
      return spectral_apply(sp, 1.0 / std::sqrt(sp.l1), 1.0 / std::sqrt(sp.l2));
    }
    case MetricInterpolation::kLogEuclidean:
      return sym_log(m);
    case MetricInterpolation::kLinearMetric:
      return m.sym();
  }
  return m.sym();
}

Metric2 from_interpolated(MetricInterpolation mode, const Sym2& s) {
  switch (mode) {
    case MetricInterpolation::kLinearSize: {
      // s = M^(-1/2) is SPD as a convex combination of SPD tensors: M = s^-2.
      const SymSpectral sp = sym_spectral(s);
      return Metric2::from_sym(spectral_apply(sp, 1.0 / (sp.l1 * sp.l1), 1.0 / (sp.l2 * sp.l2)));
    }
    case MetricInterpolation::kLogEuclidean:
      return sym_exp(s);
    case MetricInterpolation::kLinearMetric:
      return Metric2::from_sym(s);
  }
  return Metric2::from_sym(s);
}

}  // namespace amesh
