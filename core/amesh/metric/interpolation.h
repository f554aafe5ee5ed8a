// File: amesh/metric/interpolation.h
//
// How a metric given at the vertices of a triangle is interpolated inside it, from barycentric
// weights b_i (BackgroundField). docs/metric.md compares them on sampled solver metrics.
//
//   kLinearSize    M = (sum_i b_i M_i^(-1/2))^(-2): the size tensor M^(-1/2) (the unit ball's
//                  half-axes) is linear, so sizes vary linearly between samples, as BAMG and
//                  mmg2d interpolate them. The default: a cell's vertex count follows the sizes
//                  at its corners, whatever their ratio.
//   kLogEuclidean  M = exp(sum_i b_i ln M_i) (the paper's eq. 5): sizes vary geometrically, so a
//                  cell with one very fine corner is fine almost everywhere.
//   kLinearMetric  M = sum_i b_i M_i: favours the finest corner even more (sizes ~ its own).
//
//   auto mode = parse_metric_interpolation("log-euclidean");   // Expected<MetricInterpolation>
//   std::string s = to_string(MetricInterpolation::kLinearSize); // "linear-size"
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "amesh/common/status.h"
#include "amesh/metric/metric2.h"

namespace amesh {

enum class MetricInterpolation : std::uint8_t { kLinearSize, kLogEuclidean, kLinearMetric };

// "linear-size", "log-euclidean", "linear-metric".
std::string to_string(MetricInterpolation mode);
// The names of to_string(); INVALID_ARGUMENT naming the known ones otherwise.
Expected<MetricInterpolation> parse_metric_interpolation(std::string_view name);

// The per-vertex tensor that is interpolated linearly under `mode` (M^(-1/2), ln M or M), and
// the metric back from an interpolated one. For SPD input; no validation.
Sym2 to_interpolated(MetricInterpolation mode, const Metric2& m);
Metric2 from_interpolated(MetricInterpolation mode, const Sym2& s);

}  // namespace amesh
