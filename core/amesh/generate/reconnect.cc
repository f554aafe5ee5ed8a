#include "amesh/generate/reconnect.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace amesh::gen {
namespace {

double cos_angle_at(const Metric2& m, Vec2 p, Vec2 q, Vec2 r) {  // angle at p
  return m.cos_angle(q - p, r - p);
}

// In-circle test of d against CCW (a, b, c) in the Euclidean space of the constant metric m, with
// b, c, d given relative to a: mapping by M^{1/2} multiplies the orientation minors by
// sqrt(det M) > 0 and turns |p|^2 into p^T M p, so no square root of M is needed. The test's
// dimensionless value is ic = -det sqrt(det M) / scale (> 0 when d is inside), scaled by the
// product of the squared diagonals (|c - b|^2 |d - a|^2), which is the same from either side of
// the edge and after the flip, so the test is exactly antisymmetric under it. It runs ~20 times
// per inserted point and only its comparisons with +-tie are needed: `side` is the sign of ic,
// `beyond` whether |ic| > tie, from squares (ic^2 = det^2 det M / scale^2: neither the square
// root nor the division sits in the chain).
struct InCircle {
  int side;     // sign of ic
  bool beyond;  // |ic| > tie
};
InCircle incircle_metric(const Metric2& m, Vec2 b, Vec2 c, Vec2 d, double tie) {
  const double bb = m.length2(b), cc = m.length2(c), dd = m.length2(d);
  const double det =
      b.x * (c.y * dd - cc * d.y) - b.y * (c.x * dd - cc * d.x) + bb * (c.x * d.y - c.y * d.x);
  const double scale = m.length2(c - b) * dd + 1e-300;
  // det M: the plain product where it does not cancel, which is all but the most anisotropic
  // metrics (the compensated one costs two fma calls on a build without FMA).
  const double dm = m.m11() * m.m22() - m.m12() * m.m12();
  const double det_m = dm > 1e-6 * m.m11() * m.m22() ? dm : std::max(0.0, m.det());
  const double ts = tie * scale;
  return {det < 0 ? 1 : (det > 0 ? -1 : 0), det * det * det_m > ts * ts};
}

}  // namespace

double max_metric_angle(const Metric2& m, Vec2 a, Vec2 b, Vec2 c) {
  const double ca = cos_angle_at(m, a, b, c), cb = cos_angle_at(m, b, c, a),
               cc = cos_angle_at(m, c, a, b);
  return std::acos(std::clamp(std::min({ca, cb, cc}), -1.0, 1.0));
}

bool should_flip(const Tri& tri, Index t, int j) {
  const Index u = tri.nbr[t][j];
  if (u == kNone || tri.constrained(t, j)) return false;
  const int k = tri.nbr_index(u, t);
  const Index a = tri.v[t][j], b = tri.v[t][next3(j)], c = tri.v[t][prev3(j)];
  const Index d = tri.v[u][k];
  // The quad's metric: the mean of its vertex metrics (cheap, SPD, symmetric in the two
  // configurations so that the test is the same from either side of the edge).
  const Sym2 s = tri.met[a].sym() + tri.met[b].sym() + tri.met[c].sym() + tri.met[d].sym();
  const Metric2 m = Metric2::from_sym(s * 0.25);
  const Vec2 pa = tri.xy[a];
  constexpr double kTie = 1e-6;
  const InCircle ic = incircle_metric(m, tri.xy[b] - pa, tri.xy[c] - pa, tri.xy[d] - pa, kTie);
  if (ic.beyond && ic.side < 0) return false;
  if (!tri.flippable(t, j)) return false;
  if (ic.beyond && ic.side > 0) return true;
  // Nearly co-circular: min-max metric angle decides.
  const Vec2 xa = tri.xy[a], xb = tri.xy[b], xc = tri.xy[c], xd = tri.xy[d];
  const double now = std::max(max_metric_angle(m, xa, xb, xc), max_metric_angle(m, xd, xc, xb));
  const double then = std::max(max_metric_angle(m, xa, xb, xd), max_metric_angle(m, xd, xc, xa));
  return then < now - 1e-9;
}

namespace {

// reconnect_from(), calling on_flip(t, u) after each flip of the pair (t, u).
template <typename OnFlip>
int propagate(Tri& tri, std::vector<std::pair<Index, int>>& stack, int budget,
              const OnFlip& on_flip) {
  int flips = 0;
  while (!stack.empty() && flips < budget) {
    auto [t, j] = stack.back();
    stack.pop_back();
    if (!tri.alive[t] || !should_flip(tri, t, j)) continue;
    const Index u = tri.nbr[t][j];
    tri.flip(t, j);
    ++flips;
    on_flip(t, u);
    // t = (a, b, d), u = (d, c, a): the four outer edges of the quad.
    stack.push_back({t, 0});
    stack.push_back({t, 2});
    stack.push_back({u, 0});
    stack.push_back({u, 2});
  }
  stack.clear();
  return flips;
}

}  // namespace

int reconnect_from(Tri& tri, std::vector<std::pair<Index, int>>& stack, int budget) {
  return propagate(tri, stack, budget, [](Index, Index) {});
}

int reconnect_all(Tri& tri, int max_sweeps, const std::function<bool()>& cancelled) {
  int total = 0;
  std::vector<std::pair<Index, int>> stack;
  // should_flip(t, j) depends only on t and its neighbour across j (vertices, neighbours,
  // refs; the vertex positions and metrics do not change here). A triangle whose edges all
  // answered no, and which has not changed since, nor have those neighbours, answers no again:
  // later sweeps skip it. Time is counted in flips; a flip of (t, u) changes t, u and the two
  // outer neighbours it relinks (now nbr[t][0] and nbr[u][0]).
  const Index nt = tri.num_tri_slots();
  std::vector<std::uint32_t> changed(static_cast<std::size_t>(nt), 0);
  std::vector<std::uint32_t> checked(static_cast<std::size_t>(nt), 0);  // 0: never
  std::uint32_t now = 1;
  const auto on_flip = [&](Index t, Index u) {
    ++now;
    for (Index x : {t, u, tri.nbr[t][0], tri.nbr[u][0]})
      if (x != kNone) changed[static_cast<std::size_t>(x)] = now;
  };
  const auto unchanged_since_check = [&](Index t) {
    const std::uint32_t c = checked[static_cast<std::size_t>(t)];
    if (c == 0 || changed[static_cast<std::size_t>(t)] > c) return false;
    for (Index u : tri.nbr[t])
      if (u != kNone && u > t && changed[static_cast<std::size_t>(u)] > c) return false;
    return true;
  };
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    int flips = 0;
    for (Index t = 0; t < nt; ++t) {
      if (cancelled && (t & 4095) == 4095 && cancelled()) return total + flips;
      if (!tri.alive[t]) continue;
      if (unchanged_since_check(t)) continue;
      bool flipped = false;
      for (int j = 0; j < 3; ++j) {
        const Index u = tri.nbr[t][j];
        if (u == kNone || u < t) continue;  // each interior edge once
        if (should_flip(tri, t, j)) {
          stack.push_back({t, j});
          flips += propagate(tri, stack, 64, on_flip);
          flipped = true;
          break;  // t changed
        }
      }
      if (!flipped) checked[static_cast<std::size_t>(t)] = now;
    }
    total += flips;
    if (flips == 0) break;
  }
  return total;
}

}  // namespace amesh::gen
