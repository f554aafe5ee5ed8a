#include "amesh/generate/reconstruct.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace amesh::gen {
namespace {

// True when every point of `run` lies on the chord of its ends (to rounding).
bool straight(const std::vector<Vec2>& run) {
  const Vec2 a = run.front(), e = run.back() - a;
  const double len = norm(e);
  if (!(len > 0)) return false;
  for (const Vec2& p : run) {
    if (std::abs(cross(e, p - a)) > 1e-12 * len * len) return false;
  }
  return true;
}

// The curve through the points of one run between ridges (2 points: their segment).
Expected<geometry::Curve> run_curve(const std::vector<Vec2>& run, std::int32_t ref) {
  if (run.size() == 2 || straight(run))
    return geometry::Curve::segment(run.front(), run.back(), ref);
  return geometry::Curve::spline(run, false, geometry::SplineParam::kCentripetal, ref);
}

// The curves of one polyline loop, or an empty list when a spline cannot be made.
std::vector<geometry::Curve> reconstruct_loop(const BoundaryLoop& l, double ridge_cos) {
  const std::size_t n = l.points.size();
  const auto ref = [&](std::size_t k) { return l.edge_refs.empty() ? 0 : l.edge_refs[k % n]; };
  std::vector<std::size_t> ridges;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 e0 = normalized(l.points[k] - l.points[(k + n - 1) % n]);
    const Vec2 e1 = normalized(l.points[(k + 1) % n] - l.points[k]);
    const bool corner =
        (!l.corner.empty() && l.corner[k]) || (!l.required.empty() && l.required[k]);
    if (corner || ref(k) != ref(k + n - 1) || dot(e0, e1) < ridge_cos) ridges.push_back(k);
  }
  // A loop's only curve must be closed: one ridge (a teardrop's tip) gets a second break opposite.
  if (ridges.size() == 1) {
    ridges.push_back((ridges[0] + n / 2) % n);
    std::sort(ridges.begin(), ridges.end());
  }
  std::vector<geometry::Curve> curves;
  if (ridges.empty()) {
    auto c = geometry::Curve::spline(l.points, true, geometry::SplineParam::kCentripetal, ref(0));
    if (!c) return {};
    curves.push_back(std::move(*c));
    return curves;
  }
  for (std::size_t r = 0; r < ridges.size(); ++r) {
    const std::size_t s = ridges[r];
    const std::size_t e = r + 1 < ridges.size() ? ridges[r + 1] : ridges[0] + n;
    std::vector<Vec2> run;
    for (std::size_t k = s; k <= e; ++k) run.push_back(l.points[k % n]);
    auto c = run_curve(run, ref(s));
    if (!c) return {};
    curves.push_back(std::move(*c));
  }
  return curves;
}

}  // namespace

Domain reconstruct_geometry(const Domain& domain, double ridge_angle_deg) {
  const double ridge_cos = std::cos(ridge_angle_deg * std::numbers::pi / 180.0);
  Domain out;
  for (const BoundaryLoop& l : domain.loops) {
    if (!l.curves.empty()) {
      out.loops.push_back(l);
      continue;
    }
    std::vector<geometry::Curve> curves = reconstruct_loop(l, ridge_cos);
    if (curves.empty()) return domain;
    auto d = Domain::from_curves({std::move(curves)});
    if (!d) return domain;
    out.loops.push_back(std::move(d->loops[0]));
  }
  if (!out.validate().ok()) return domain;
  return out;
}

}  // namespace amesh::gen
