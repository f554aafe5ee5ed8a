#include "amesh/metric/metric2.h"

#include "amesh/metric/sym2_spectral.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace amesh {

SymEigen eigen_sym(const Sym2& s) {
  // Angle-free (sym2_spectral.h): eigenvalues and the projector on v1, v1 from the projector's
  // dominant column; one atan2 for phi, no sin/cos/hypot.
  SymEigen r = sym_eigenvectors(s);
  r.phi = std::atan2(r.v1.y, r.v1.x);
  return r;
}

Sym2 from_eigen_sym(double lambda1, double lambda2, double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  return {lambda1 * c * c + lambda2 * s * s, (lambda1 - lambda2) * c * s,
          lambda1 * s * s + lambda2 * c * c};
}

Metric2 Metric2::from_sizes(double h1, double h2, double theta) {
  // size h1 along theta means eigenvalue h1^-2 for eigenvector (cos theta, sin theta).
  return from_sym(from_eigen_sym(1.0 / (h1 * h1), 1.0 / (h2 * h2), theta));
}

Eigen::Matrix2d Metric2::matrix() const {
  Eigen::Matrix2d m;
  m << m_.a, m_.b, m_.b, m_.c;
  return m;
}

double Metric2::h_min() const { return 1.0 / std::sqrt(eigen().lambda1); }
double Metric2::h_max() const { return 1.0 / std::sqrt(eigen().lambda2); }

double Metric2::anisotropy() const {
  const SymEigen e = eigen();
  if (e.lambda2 <= 0) return std::numeric_limits<double>::infinity();
  return std::sqrt(e.lambda1 / e.lambda2);
}

double Metric2::cos_angle(Vec2 u, Vec2 v) const {
  const double nu = length(u), nv = length(v);
  if (nu == 0 || nv == 0) return 1.0;
  return std::clamp(dot(u, v) / (nu * nv), -1.0, 1.0);
}

Vec2 Metric2::to_metric_space(Vec2 u) const {
  // M^{1/2} u with M^{1/2} = sqrt(l1) P1 + sqrt(l2) P2.
  const SymSpectral sp = sym_spectral(m_);
  const Sym2 h =
      spectral_apply(sp, std::sqrt(std::max(0.0, sp.l1)), std::sqrt(std::max(0.0, sp.l2)));
  return {h.a * u.x + h.b * u.y, h.b * u.x + h.c * u.y};
}

Sym2 Metric2::log() const { return sym_log(*this); }

Metric2 Metric2::exp(const Sym2& s) { return sym_exp(s); }

Metric2 Metric2::power(double alpha) const { return exp(log() * alpha); }

Metric2 Metric2::clipped(double hmin, double hmax, double max_aniso) const {
  const SymEigen e = eigen();
  double l1 = e.lambda1, l2 = e.lambda2;
  if (hmin > 0) {
    const double lmax = 1.0 / (hmin * hmin);
    l1 = std::min(l1, lmax);
    l2 = std::min(l2, lmax);
  }
  if (hmax > 0) {
    const double lmin = 1.0 / (hmax * hmax);
    l1 = std::max(l1, lmin);
    l2 = std::max(l2, lmin);
  }
  if (max_aniso >= 1.0) {
    // h2/h1 = sqrt(l1/l2) <= max_aniso: raise the small eigenvalue (shrink the large size).
    l2 = std::max(l2, l1 / (max_aniso * max_aniso));
  }
  return from_sym(from_eigen_sym(l1, l2, e.phi));
}

bool Metric2::is_spd() const {
  if (!std::isfinite(m_.a) || !std::isfinite(m_.b) || !std::isfinite(m_.c)) return false;
  return m_.a > 0 && m_.c > 0 && det() > 0;
}

Status Metric2::validate(const std::string& what) const {
  if (!std::isfinite(m_.a) || !std::isfinite(m_.b) || !std::isfinite(m_.c)) {
    std::ostringstream os;
    os << what << ": non-finite component (m11 m12 m22 = " << m_.a << " " << m_.b << " " << m_.c
       << ")";
    return invalid_argument(os.str());
  }
  if (!(m_.a > 0 && m_.c > 0 && det() > 0)) {
    std::ostringstream os;
    os << what << ": not positive definite (m11 m12 m22 = " << m_.a << " " << m_.b << " " << m_.c
       << ", det = " << det() << ")";
    return invalid_argument(os.str());
  }
  return {};
}

Metric2 log_interpolate_logs(std::span<const Sym2> logs, std::span<const double> weights) {
  Sym2 acc;
  const std::size_t n = std::min(logs.size(), weights.size());
  for (std::size_t i = 0; i < n; ++i) acc += logs[i] * weights[i];
  return Metric2::exp(acc);
}

Metric2 log_interpolate(std::span<const Metric2> metrics, std::span<const double> weights) {
  Sym2 acc;
  const std::size_t n = std::min(metrics.size(), weights.size());
  for (std::size_t i = 0; i < n; ++i) acc += metrics[i].log() * weights[i];
  return Metric2::exp(acc);
}

Metric2 log_interpolate(std::initializer_list<Metric2> metrics,
                        std::initializer_list<double> weights) {
  return log_interpolate(std::span<const Metric2>(metrics.begin(), metrics.size()),
                         std::span<const double>(weights.begin(), weights.size()));
}

Metric2 log_interpolate(const Metric2& a, const Metric2& b, double t) {
  return Metric2::exp(a.log() * (1.0 - t) + b.log() * t);
}

namespace {
// Whether x - y is positive semidefinite (y's unit ball contains x's).
bool contains_ball(const Sym2& x, const Sym2& y) {
  const double a = x.a - y.a, b = x.b - y.b, c = x.c - y.c;
  return a >= 0 && c >= 0 && a * c >= b * b;
}
// x * y * x for symmetric x, y (symmetric).
Sym2 sandwich(const Sym2& x, const Sym2& y) {
  const double p11 = x.a * y.a + x.b * y.b, p12 = x.a * y.b + x.b * y.c;  // (x y) row 1
  const double p21 = x.b * y.a + x.c * y.b, p22 = x.b * y.b + x.c * y.c;  // (x y) row 2
  return {p11 * x.a + p12 * x.b, 0.5 * ((p11 * x.b + p12 * x.c) + (p21 * x.a + p22 * x.b)),
          p21 * x.b + p22 * x.c};
}
}  // namespace

Metric2 intersect(const Metric2& a, const Metric2& b) {
  // Nested unit balls: the inner one (the common case where one metric is finer everywhere, as
  // a graded field mostly is than its input).
  if (contains_ball(a.sym(), b.sym())) return a;
  if (contains_ball(b.sym(), a.sym())) return b;
  // With S = A^{-1/2}: C = S B S = Q diag(mu) Q^T; result = A^{1/2} Q diag(max(1, mu)) Q^T A^{1/2}.
  // Angle-free (sym2_spectral.h): the square roots and the clipped C from projectors.
  const SymSpectral sa = sym_spectral(a.sym());
  const double s1 = std::sqrt(std::max(sa.l1, 0.0)), s2 = std::sqrt(std::max(sa.l2, 0.0));
  const Sym2 half = spectral_apply(sa, s1, s2);                  // A^{1/2}
  const Sym2 inv_half = spectral_apply(sa, 1.0 / s1, 1.0 / s2);  // A^{-1/2}
  const SymSpectral sc = sym_spectral(sandwich(inv_half, b.sym()));
  const Sym2 d = spectral_apply(sc, std::max(1.0, sc.l1), std::max(1.0, sc.l2));
  return Metric2::from_sym(sandwich(half, d));
}

double edge_length_geometric(Vec2 e, const Metric2& m_start, const Metric2& m_end) {
  double l1 = m_start.length(e), l2 = m_end.length(e);
  if (l1 < l2) std::swap(l1, l2);
  if (l2 <= 0) return l1;
  const double a = l1 / l2;
  if (a < 1.0 + 1e-9) return 0.5 * (l1 + l2);
  return l1 * (a - 1.0) / (a * std::log(a));
}

}  // namespace amesh
