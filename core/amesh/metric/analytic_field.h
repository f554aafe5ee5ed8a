// File: amesh/metric/analytic_field.h
//
// Analytic metric fields: the four benchmark cases of the paper's section 5 on the unit square,
// exactly as ../shared/eval/cases.py defines them, plus two simple fields for tests and demos.
//
//   cross           M = diag(hx^-2, hy^-2), h = min(0.005 * 2^(20 |t - 0.5|), 0.1)   [scale]
//   circle          radial size h1 = min(0.002 * 5^a, 0.1), tangential h2 = min(0.05 * 2^a, 0.1),
//                   a = 10 |0.75 - r|, radial direction atan2(y, x)                    [scale]
//   diag            Hessian metric of f = tanh(50 (y - 0.2 x - 0.5))               [eps, scale]
//   chi             Hessian metric of f = tanh(-100 (y - 0.5 - 0.25 sin 2 pi x))
//                                          + tanh(100 (y - x))                      [eps, scale]
//   uniform         M = h^-2 I                                                    [h, scale]
//   isotropic_ramp  M = h(x)^-2 I, h(x) = h0 * growth^x (a geometric law along x) [h0, growth,
//   scale]
//
// Hessian metric (cases.hessian_metric): H = R diag(l_i) R^T the analytic Hessian,
// M = R diag(clamp(c |l_i| / eps, hmax^-2, hmin^-2)) R^T, c = 2/9, hmin = 1e-4, hmax = 0.1.
// `scale`: multiplies the tensor for the non-Hessian fields and divides eps for diag and chi
// (the clipping bounds stay), as cases.metric() does. Defaults: scale = 1, eps from
// ../shared/eval/eps_calibrated.json (kDiagEps, kChiEps below).
//
// Evaluation is closed form (no atan2 / trigonometry for the eigen-decomposition, no allocation)
// and thread-safe; the LocateHint is ignored. Any finite point is valid (the formulas extend
// outside the unit square); a non-finite point gives a non-finite tensor.
//
//   AMESH_ASSIGN_OR_RETURN(auto field, make_analytic_field("chi", {{"scale", 4.0}}));
//   Metric2 m = field->at({0.3, 0.6});
//   AMESH_ASSIGN_OR_RETURN(auto f, analytic_function("chi"));   // the case's function f(x, y)
//   AMESH_ASSIGN_OR_RETURN(auto bg, make_sampled_background("chi", {}, 200));  // cases "bg" source
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/geometry/vec2.h"
#include "amesh/mesh/mesh.h"
#include "amesh/metric/background_field.h"
#include "amesh/metric/metric2.h"
#include "amesh/metric/metric_field.h"

namespace amesh {

// eps calibrated in ../shared/eval/eps_calibrated.json (mmg2d gives ~517 / ~6793 vertices).
inline constexpr double kDiagEps = 0.004446665108286566;
inline constexpr double kChiEps = 0.002726023959201992;
// Constants of cases.hessian_metric.
inline constexpr double kHessianMetricC = 2.0 / 9.0;
inline constexpr double kHessianMetricHmin = 1e-4;
inline constexpr double kHessianMetricHmax = 0.1;

// The field `name` with parameters `params` (missing ones take their defaults).
// INVALID_ARGUMENT naming the culprit for an unknown name, an unknown parameter key, or a
// non-finite / non-positive parameter value (growth must also be > 0; all must be finite).
Expected<std::shared_ptr<const MetricField>> make_analytic_field(
    const std::string& name, const std::map<std::string, double>& params = {});

// {"cross", "circle", "diag", "chi", "uniform", "isotropic_ramp"}.
std::vector<std::string> analytic_field_names();

// Name, one-line summary and parameters with their defaults, for capabilities / --help.
struct AnalyticFieldInfo {
  std::string name;
  std::string summary;
  std::map<std::string, double> defaults;
};
std::vector<AnalyticFieldInfo> analytic_field_catalog();

// The scalar function f(x, y) of a Hessian case ("diag", "chi"), e.g. for interpolation-error
// benchmarks; INVALID_ARGUMENT for any other name.
Expected<std::function<double(Vec2)>> analytic_function(const std::string& name);
// Its analytic Hessian (cases.hess_diag / hess_chi) as [[a, b], [b, c]].
Expected<std::function<Sym2(Vec2)>> analytic_hessian(const std::string& name);

// The n x n grid of the unit square, each cell split along its (0,0)-(1,1) diagonal, exactly as
// cases.BackgroundMetric: vertex (i, j) at (i / n, j / n) has index j (n + 1) + i; cell (i, j)
// gives triangles (00, 10, 11) and (00, 11, 01). Boundary edges counter-clockwise with refs
// 1 (y = 0), 2 (x = 1), 3 (y = 1), 4 (x = 0); the four corners in `corners`. n >= 1.
Mesh unit_square_grid(int n);

// AnalyticBackground: the analytic field sampled at the vertices of unit_square_grid(n) and
// interpolated log-Euclidean (cases.metric(..., source="bg") for n = 200). n in [1, 4096].
Expected<std::shared_ptr<const BackgroundField>> make_sampled_background(
    const std::string& name, const std::map<std::string, double>& params = {}, int n = 200);

}  // namespace amesh
