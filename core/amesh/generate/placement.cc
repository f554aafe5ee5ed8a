#include "amesh/generate/placement.h"

#include <algorithm>
#include <cmath>

namespace amesh::gen {
namespace {

constexpr double kIsoRatio = 1.2;  // below this anisotropy the front normal is kept
// A wall that crosses a layer steeply lies nearly along the layer's fine direction in the
// metric: the placement from its points along that direction (the eigenvector nearest its
// normal in the metric) runs along the wall, and each candidate is refused as too close to it.
// Where the step leaves the wall at a metric sine below this (17.5 degrees), the wall's edge is
// queued a second time, at the level of the other eigenvector's step, and placed along that
// one then: after the fronts that cross the layer have come (their rows refuse it), or where
// none comes (a layer across a channel narrower than the coarse size), as the rows themselves.
constexpr double kAlongWall = 0.3;

// Walks [t0, t1] of s + t d in `sub` pieces with 2-point Gauss each, accumulating metric length in
// *acc; returns the t where *acc reaches `target` (refining the piece where it does while that
// piece is long in the metric, so a thin feature inside one piece is located), or t1.
double walk_length(Context& ctx, Vec2 s, Vec2 d, double t0, double t1, int sub, double target,
                   double* acc, LocateHint& hint, int depth, bool* reached) {
  constexpr double g0 = 0.5 - 0.28867513459481287, g1 = 0.5 + 0.28867513459481287;
  const double h = (t1 - t0) / sub;
  double prev_l = 0;
  for (int i = 0; i < sub; ++i) {
    const double a = t0 + i * h;
    const Vec2 e = d * h;
    const double l = 0.5 * (ctx.metric(s + d * (a + g0 * h), hint).length(e) +
                            ctx.metric(s + d * (a + g1 * h), hint).length(e));
    if (*acc + l >= target) {
      if (l > 0.3 && depth < 6) {  // far above the 1/8 a piece of a unit step should have
        // Refine where the length is reached, from the previous piece on: a sharp feature that
        // starts between that piece's samples would otherwise be missed there.
        double from = a;
        if (i > 0) {
          from = a - h;
          *acc -= prev_l;
        }
        const double r = walk_length(ctx, s, d, from, a + h, i > 0 ? 8 : 4, target, acc, hint,
                                     depth + 1, reached);
        if (*reached) return r;
        prev_l = 0;
        continue;  // the finer pieces summed to less: go on
      }
      *reached = true;
      return a + h * std::clamp((target - *acc) / l, 0.0, 1.0);
    }
    *acc += l;
    prev_l = l;
  }
  return t1;
}

}  // namespace

DirectionChoice direction_choice(const Metric2& m, Vec2 n, bool need_along) {
  DirectionChoice c;
  c.e = sym_eigenvectors(m.sym());
  if (c.e.lambda2 > 0 && c.e.lambda1 < kIsoRatio * kIsoRatio * c.e.lambda2) {
    c.iso = true;
    return c;
  }
  // The metric cosine of an eigenvector v_i (lambda_i) with n is sqrt(lambda_i) (v_i . n) /
  // |n|_M: the candidate +-v_i nearest n is the larger sqrt(lambda_i) |v_i . n|, with its sign.
  const double d1 = dot(c.e.v1, n), d2 = dot(c.e.v2, n);
  const double r1 = std::sqrt(std::max(c.e.lambda1, 0.0));
  const double r2 = std::sqrt(std::max(c.e.lambda2, 0.0));
  c.first = r1 * std::abs(d1) >= r2 * std::abs(d2);
  if (!need_along) return c;
  // The edge perp(n) is (v1 . e, v2 . e) = (-d2, d1) in the eigenbasis: in the metric
  // (r1 d2, r2 d1) up to signs. A step along v1 leaves it at a metric sine of r2 |d1| / |e|_M,
  // one along v2 at r1 |d2| / |e|_M (the two sines' squares sum to 1).
  const double a1 = r2 * std::abs(d1), a2 = r1 * std::abs(d2);  // |e|_M times the sines
  const double em = std::sqrt(a1 * a1 + a2 * a2);
  c.along = c.first ? (a1 < kAlongWall * em && a2 > a1) : (a2 < kAlongWall * em && a1 > a2);
  return c;
}

Vec2 choose_direction(const Metric2& m, Vec2 n, bool aligned, bool other) {
  if (!aligned) return n;
  const DirectionChoice c = direction_choice(m, n, other);
  if (c.iso) return n;
  const bool first = other && c.along ? !c.first : c.first;
  const Vec2 v = first ? c.e.v1 : c.e.v2;
  return dot(v, n) >= 0 ? v : -v;
}

double step_for_length(Context& ctx, Vec2 s, Vec2 d, double tmax, double target, LocateHint& hint,
                       bool* shortened) {
  double acc = 0;
  bool reached = false;
  const double t = walk_length(ctx, s, d, 0.0, tmax, 8, target, &acc, hint, 0, &reached);
  *shortened = reached;
  return reached ? t : tmax;
}

PlacedPoint place_point(Context& ctx, Vec2 s, const Metric2& ms, LocateHint& hint, Vec2 n,
                        double target, bool aligned, bool other) {
  return place_point(ctx, s, ms, ms.log(), hint, n, target, aligned, other);
}

PlacedPoint place_point(Context& ctx, Vec2 s, const Metric2& ms, const Sym2& ms_log,
                        LocateHint& hint, Vec2 n, double target, bool aligned, bool other) {
  Metric2 m = ms;
  Vec2 d = choose_direction(m, n, aligned, other);
  double t = target / std::max(1e-300, m.length(d));
  Vec2 p = s + d * t;
  const Sym2 ls = ms_log;
  const LocateHint at_source = hint;  // the walk below starts at s again
  for (int it = 0; it < 5; ++it) {
    // The direction is that of the chord's middle (averaged with the source's): at a curved
    // feature the end point can fall outside it, where the metric says nothing about the feature.
    const Metric2 mm = ctx.metric((s + p) * 0.5, hint);
    m = Metric2::exp((ls + mm.log()) * 0.5);
    const Vec2 d2 = choose_direction(m, n, aligned, other);
    const double t2 = target / std::max(1e-300, m.length(d2));
    const Vec2 p2 = s + d2 * t2;
    const double moved = m.length(p2 - p);
    d = d2;
    t = t2;
    p = p2;
    if (moved < 0.05) break;
  }
  // The middle's metric gives the direction, not the length: inside a thin feature it would stop
  // the step short of it. The walk measures the length from the source on, up to well past both
  // estimates.
  const double t_src = target / std::max(1e-300, ms.length(d));
  const double tmax = 1.5 * std::max(t, t_src);
  PlacedPoint r;
  bool shortened = false;
  hint = at_source;
  const double ts = step_for_length(ctx, s, d, tmax, target, hint, &shortened);
  r.p = s + d * ts;
  r.dir = d;
  r.shortened = shortened;
  return r;
}

}  // namespace amesh::gen
