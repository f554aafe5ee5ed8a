#include "amesh/generate/complexity.h"

#include <algorithm>
#include <cmath>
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

}  // namespace amesh::gen
