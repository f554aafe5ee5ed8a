#include "amesh/generate/complexity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace amesh::gen {

double metric_complexity(const Tri& tri, Context& ctx, int samples, int sequence) {
  if (samples <= 0) return 0.0;
  std::vector<Index> tris;
  std::vector<double> upto;  // prefix sums of the areas
  double total = 0.0;
  for (Index t = 0; t < tri.num_tri_slots(); ++t) {
    if (!tri.alive[t]) continue;
    const auto& v = tri.v[t];
    const double a = 0.5 * cross(tri.xy[v[1]] - tri.xy[v[0]], tri.xy[v[2]] - tri.xy[v[0]]);
    if (!(a > 0.0)) continue;
    total += a;
    tris.push_back(t);
    upto.push_back(total);
  }
  if (tris.empty()) return 0.0;
  // R2 sequence (the plastic number's powers): well spread in the unit square for any count.
  constexpr double kA1 = 0.7548776662466927, kA2 = 0.5698402909980532;
  double sum = 0.0;
  for (int k = 0; k < samples; ++k) {
    const double at = (k + 0.5) / samples * total;
    const std::size_t i = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(upto.begin(), upto.end(), at) - upto.begin()),
        tris.size() - 1);
    const double n = static_cast<double>(k) + static_cast<double>(sequence) * samples;
    double u = 0.5 + kA1 * n, w = 0.5 + kA2 * n;
    u -= std::floor(u);
    w -= std::floor(w);
    if (u + w > 1.0) {  // fold the square onto the triangle
      u = 1.0 - u;
      w = 1.0 - w;
    }
    const auto& v = tri.v[tris[i]];
    const Vec2 a = tri.xy[v[0]];
    const Vec2 p = a + (tri.xy[v[1]] - a) * u + (tri.xy[v[2]] - a) * w;
    LocateHint h = tri.hint[v[0]];
    sum += ctx.metric(p, h).sqrt_det();
  }
  return total * sum / samples;
}

double domain_complexity(const Domain& domain, Context& ctx, LocateHint& hint, int n) {
  Vec2 lo, hi;
  domain.bounds(lo, hi);
  const double dx = (hi.x - lo.x) / n, dy = (hi.y - lo.y) / n;
  double total = 0;
  std::vector<double> xs;
  for (int j = 0; j < n; ++j) {
    const double y = lo.y + (j + 0.5) * dy;
    xs.clear();
    for (const BoundaryLoop& l : domain.loops) {
      const std::size_t m = l.points.size();
      for (std::size_t k = 0; k < m; ++k) {
        const Vec2 a = l.points[k], b = l.points[(k + 1) % m];
        if ((a.y > y) != (b.y > y)) xs.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
      }
    }
    std::sort(xs.begin(), xs.end());
    std::size_t c = 0;  // crossings left of the sample
    for (int i = 0; i < n; ++i) {
      const double x = lo.x + (i + 0.5) * dx;
      while (c < xs.size() && xs[c] < x) ++c;
      if (c % 2 == 1) total += ctx.metric({x, y}, hint).sqrt_det() * dx * dy;
    }
    if (ctx.cancelled(1)) return total;
  }
  return total;
}

Status refuse_estimates(double first, const std::function<double()>& second,
                        std::int64_t max_vertices, const char* subject, const char* unit) {
  const double limit = 2.0 * static_cast<double>(max_vertices);
  if (!(first > limit)) return {};
  const double again = second();
  if (!(again > limit && std::max(first, again) < 2.0 * std::min(first, again))) return {};
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%s asks for about %.3g %s, more than max_vertices = %lld: coarsen it (hmin) or "
                "raise max_vertices",
                subject, std::min(first, again), unit, static_cast<long long>(max_vertices));
  return resource_exhausted(buf);
}

}  // namespace amesh::gen
