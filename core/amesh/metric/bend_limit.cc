#include "amesh/metric/bend_limit.h"

#include <algorithm>
#include <cmath>

#include "amesh/metric/sym2_spectral.h"

namespace amesh {
namespace {

constexpr double kMinAniso2 = 16.0;   // anisotropy 4 at p (squared: the eigenvalue ratio)
constexpr double kProbeAniso2 = 4.0;  // 2 at a probe
constexpr double kProbe = 0.25;       // probes at +- kProbe h2 along the long direction
constexpr double kAgree = 3.0;        // the two sides' turns within this factor

}  // namespace

double bend_rate(const MetricField& field, Vec2 p, const Metric2& m, LocateHint& hint) {
  if (!m.is_spd()) return 0.0;
  const SymEigen e = sym_eigenvectors(m.sym());  // lambda1 >= lambda2: v1 the fine direction
  if (!(e.lambda2 > 0) || e.lambda1 < kMinAniso2 * e.lambda2) return 0.0;
  const double delta = kProbe / std::sqrt(e.lambda2);
  // The fine direction at a probe, where the metric there is anisotropic enough (2) to have one.
  const auto probe = [&](double s, Vec2* dir) {
    LocateHint h = hint;
    const Metric2 mq = field.at(p + e.v2 * (s * delta), h);
    if (!mq.is_spd()) return false;
    const SymEigen eq = sym_eigenvectors(mq.sym());
    if (!(eq.lambda2 > 0) || eq.lambda1 < kProbeAniso2 * eq.lambda2) return false;
    *dir = eq.v1;
    return true;
  };
  // The turn's sine (|cross| of unit vectors): the rates that let the cap bind at an anisotropy
  // of 4 or more turn by less than 0.4 over a probe's distance, where it is within 3% of the
  // angle.
  const auto turn = [](Vec2 a, Vec2 b) { return std::abs(cross(a, b)); };
  // Whether a turn rate is far (16 times) below one that lets the cap bind (bend_cap()'s `near`
  // is 4 times below): then the second probe is not needed.
  const auto far = [&](double rate) {
    return 16.0 * rate * std::sqrt(e.lambda1) <= kBendC * kBendC * e.lambda2;
  };
  Vec2 d0, d1;
  const bool ok0 = probe(1.0, &d0);
  if (ok0 && far(turn(d0, e.v1) / delta)) return turn(d0, e.v1) / delta;
  const bool ok1 = probe(-1.0, &d1);
  if (ok0 && ok1) {
    const double t0 = turn(d0, e.v1), t1 = turn(e.v1, d1);
    if (std::max(t0, t1) > kAgree * std::min(t0, t1)) return 0.0;
    return turn(d0, d1) / (2 * delta);
  }
  if (ok0 || ok1) return turn(ok0 ? d0 : d1, e.v1) / delta;  // at a wall
  return 0.0;
}

Metric2 bend_cap(const Metric2& m, double rate, double* factor, bool* near) {
  if (factor) *factor = 1.0;
  if (near) *near = false;
  if (!(rate > 0) || !m.is_spd()) return m;
  const SymEigen e = sym_eigenvectors(m.sym());
  // h2 <= C sqrt(h1 / rate), i.e. 1 / h2^2 >= rate / (C^2 h1) = rate sqrt(lambda1) / C^2
  const double want = rate * std::sqrt(e.lambda1) / (kBendC * kBendC);
  if (near) *near = 4.0 * want > e.lambda2;  // binds within a factor 2 of h2
  if (!(e.lambda2 > 0) || e.lambda1 < kMinAniso2 * e.lambda2) return m;
  const double l2 = std::min(want, e.lambda1);
  if (!(l2 > e.lambda2)) return m;
  if (factor) *factor = std::sqrt(e.lambda2 / l2);
  const Vec2 a = e.v1, b = e.v2;  // lambda1 a a^T + l2 b b^T
  return Metric2(e.lambda1 * a.x * a.x + l2 * b.x * b.x, e.lambda1 * a.x * a.y + l2 * b.x * b.y,
                 e.lambda1 * a.y * a.y + l2 * b.y * b.y);
}

}  // namespace amesh
