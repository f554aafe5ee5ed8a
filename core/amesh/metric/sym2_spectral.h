// File: amesh/metric/sym2_spectral.h
//
// Angle-free spectral calculus for symmetric 2x2 tensors, for the hot paths of the metric fields
// (analytic Hessian metrics, log-Euclidean interpolation on a background mesh): no atan2, cos or
// sin, no allocation, accurate for anisotropy up to ~1e7.
//
// S = m I + K with K = [[h, b], [b, -h]], r = sqrt(h^2 + b^2): eigenvalues m + r >= m - r and
// the projector on the first eigenvector is P1 = (I + K / r) / 2 (P2 = I - P1). A function of S
// is then f(S) = f(l1) P1 + f(l2) P2, which spectral_apply() evaluates with no cancellation for
// f >= 0 (both terms positive).
//
//   const SymSpectral sp = sym_spectral(h);                  // eigenvalues + projector
//   Sym2 m = spectral_apply(sp, std::abs(sp.l1), std::abs(sp.l2));   // |H|
//   Metric2 e = sym_exp(log_mean);                           // exp of a symmetric tensor
#pragma once

#include <algorithm>
#include <cmath>

#include "amesh/metric/metric2.h"

namespace amesh {

struct SymSpectral {
  double l1 = 0.0, l2 = 0.0;               // l1 >= l2
  double gap = 0.0;                        // l1 - l2 = 2 r, accurate even when tiny
  double p11 = 1.0, p12 = 0.0, p22 = 0.0;  // P1 = v1 v1^T (p11 + p22 = 1)
};

namespace spectral_detail {
// a*b - c*d without cancellation (Kahan, with fma).
inline double diff_of_products(double a, double b, double c, double d) {
  const double w = c * d;
  const double e = std::fma(-c, d, w);
  const double f = std::fma(a, b, -w);
  return f + e;
}
}  // namespace spectral_detail

inline SymSpectral sym_spectral(const Sym2& s) {
  SymSpectral r;
  const double m = 0.5 * (s.a + s.c);
  const double h = 0.5 * (s.a - s.c);
  const double mx = std::max(std::abs(h), std::abs(s.b));
  // sqrt is several times faster than hypot; hypot only where squares would over/underflow.
  const double rad =
      (mx > 1e-150 && mx < 1e150) ? std::sqrt(h * h + s.b * s.b) : std::hypot(h, s.b);
  if (!(rad > 0.0)) {  // multiple of the identity (or NaN: propagate through l1, l2)
    r.l1 = r.l2 = m + rad;
    return r;
  }
  // The eigenvalue of larger magnitude directly, the other from the determinant (no cancellation).
  const double det = spectral_detail::diff_of_products(s.a, s.c, s.b, s.b);
  if (m >= 0.0) {
    r.l1 = m + rad;
    r.l2 = det / r.l1;
  } else {
    r.l2 = m - rad;
    r.l1 = det / r.l2;
  }
  r.l2 = std::min(r.l2, r.l1);
  r.gap = 2.0 * rad;
  // P1 = (I + K / rad) / 2, with the small diagonal entry from b^2 / ((rad + |h|) 2 rad).
  const double inv2r = 0.5 / rad;
  r.p12 = s.b * inv2r;
  if (h >= 0.0) {
    r.p11 = (rad + h) * inv2r;
    r.p22 = s.b * s.b * inv2r / (rad + h);
  } else {
    r.p22 = (rad - h) * inv2r;
    r.p11 = s.b * s.b * inv2r / (rad - h);
  }
  return r;
}

// Eigenvalues and unit eigenvectors of s (v1 of lambda1 >= lambda2, with v1.x > 0 or v1 = (0, 1);
// v2 = perp(v1)), phi left 0: eigen_sym() without its atan2, for the generator's direction
// choice (once per placement iteration), which needs the vectors only. Bit for bit those of
// eigen_sym().
inline SymEigen sym_eigenvectors(const Sym2& s) {
  const SymSpectral sp = sym_spectral(s);
  SymEigen r;
  r.lambda1 = sp.l1;
  r.lambda2 = sp.l2;
  // v1 from the projector's dominant column.
  if (sp.p11 >= sp.p22) {
    const double n = std::sqrt(sp.p11);
    r.v1 = n > 0 ? Vec2{n, sp.p12 / n} : Vec2{1.0, 0.0};
  } else {
    const double n = std::sqrt(sp.p22);
    r.v1 = Vec2{sp.p12 / n, n};
  }
  // The sign that puts phi in (-pi/2, pi/2].
  if (r.v1.x < 0 || (r.v1.x == 0 && r.v1.y < 0)) r.v1 = -r.v1;
  r.v1 = normalized(r.v1);
  r.v2 = perp(r.v1);
  return r;
}

// f1 P1 + f2 P2 (P2 = I - P1: P2_11 = p22, P2_22 = p11, P2_12 = -p12).
inline Sym2 spectral_apply(const SymSpectral& sp, double f1, double f2) {
  return {f1 * sp.p11 + f2 * sp.p22, (f1 - f2) * sp.p12, f1 * sp.p22 + f2 * sp.p11};
}

// exp(S) as a metric. The off-diagonal needs e^l1 - e^l2: as a difference where the gap is
// large enough for it not to cancel (at most ~4 ulp for gap > 1/2), from expm1 below that, so
// nearly isotropic tensors stay accurate. Two transcendental calls either way.
inline Metric2 sym_exp(const Sym2& s) {
  const SymSpectral sp = sym_spectral(s);
  const double e2 = std::exp(sp.l2);
  double e1, diff;
  if (sp.gap > 0.5) {
    e1 = std::exp(sp.l1);
    diff = e1 - e2;
  } else {
    diff = e2 * std::expm1(sp.gap);
    e1 = e2 + diff;
  }
  return {e1 * sp.p11 + e2 * sp.p22, diff * sp.p12, e1 * sp.p22 + e2 * sp.p11};
}

// ln M for an SPD tensor (no validation: a non-positive eigenvalue gives NaN / -inf). As in
// sym_exp(), ln l1 - ln l2 is a difference where it does not cancel (l1 / l2 > 3/2), log1p below.
inline Sym2 sym_log(const Metric2& m) {
  const SymSpectral sp = sym_spectral(m.sym());
  const double g2 = std::log(sp.l2);
  double g1, diff;
  if (sp.gap > 0.5 * sp.l2) {
    g1 = std::log(sp.l1);
    diff = g1 - g2;
  } else {
    diff = std::log1p(sp.gap / sp.l2);
    g1 = g2 + diff;
  }
  return {g1 * sp.p11 + g2 * sp.p22, diff * sp.p12, g1 * sp.p22 + g2 * sp.p11};
}

}  // namespace amesh
