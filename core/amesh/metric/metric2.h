// File: amesh/metric/metric2.h
//
// Metric2: a 2x2 symmetric positive definite metric tensor M = [[m11, m12], [m12, m22]]
// (paper §2.1). Lengths are l_M(e) = sqrt(e^T M e); sizes along the eigenvectors are
// h_i = lambda_i^-1/2. All operations are closed form (no iterative solver), safe for
// anisotropy ratios up to ~1e7 (determinants use a compensated product).
//
//   Metric2 m = Metric2::from_sizes(0.1, 0.001, std::numbers::pi / 4);  // h1 along 45 degrees
//   double l = m.length({0.01, 0.0});
//   Metric2 mid = log_interpolate({m, Metric2::isotropic(0.05)}, {0.5, 0.5});  // paper eq. 5
//   Metric2 both = intersect(m, other);                                     // smallest sizes
#pragma once

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <span>
#include <string>

#include <Eigen/Core>

#include "amesh/common/status.h"
#include "amesh/geometry/vec2.h"

namespace amesh {

// A symmetric 2x2 tensor [[a, b], [b, c]] with no sign requirement (the log of a metric).
struct Sym2 {
  double a = 0.0, b = 0.0, c = 0.0;

  constexpr Sym2 operator+(const Sym2& o) const { return {a + o.a, b + o.b, c + o.c}; }
  constexpr Sym2 operator-(const Sym2& o) const { return {a - o.a, b - o.b, c - o.c}; }
  constexpr Sym2 operator*(double s) const { return {a * s, b * s, c * s}; }
  constexpr Sym2& operator+=(const Sym2& o) {
    a += o.a;
    b += o.b;
    c += o.c;
    return *this;
  }
  constexpr bool operator==(const Sym2&) const = default;
};

// Eigen-decomposition of a symmetric 2x2 tensor: lambda1 >= lambda2, v1 the unit eigenvector
// of lambda1 (angle phi in (-pi/2, pi/2]), v2 = perp(v1).
struct SymEigen {
  double lambda1 = 0.0, lambda2 = 0.0;
  Vec2 v1{1.0, 0.0}, v2{0.0, 1.0};
  double phi = 0.0;
};
SymEigen eigen_sym(const Sym2& s);
Sym2 from_eigen_sym(double lambda1, double lambda2, double phi);

class Metric2 {
 public:
  // Identity metric (unit size in every direction).
  constexpr Metric2() = default;
  // From components; not validated (see validate()).
  constexpr Metric2(double m11, double m12, double m22) : m_{m11, m12, m22} {}
  static constexpr Metric2 from_sym(const Sym2& s) { return {s.a, s.b, s.c}; }
  // Size h1 along direction angle theta (radians, from +x), size h2 along theta + 90 degrees.
  static Metric2 from_sizes(double h1, double h2, double theta);
  static Metric2 isotropic(double h) { return {1.0 / (h * h), 0.0, 1.0 / (h * h)}; }
  static Metric2 from_eigen(const Eigen::Matrix2d& m) {
    return {m(0, 0), 0.5 * (m(0, 1) + m(1, 0)), m(1, 1)};
  }

  double m11() const { return m_.a; }
  double m12() const { return m_.b; }
  double m22() const { return m_.c; }
  const Sym2& sym() const { return m_; }
  Eigen::Matrix2d matrix() const;

  // Compensated determinant m11 m22 - m12^2 (accurate even when it cancels: Kahan's a b - c d
  // with fma).
  double det() const {
    const double w = m_.b * m_.b;
    const double e = std::fma(-m_.b, m_.b, w);
    const double f = std::fma(m_.a, m_.c, -w);
    return f + e;
  }
  SymEigen eigen() const { return eigen_sym(m_); }
  // Sizes h_i = lambda_i^-1/2: h_min along v1 (the largest eigenvalue), h_max along v2.
  double h_min() const;
  double h_max() const;
  // h_max / h_min >= 1.
  double anisotropy() const;

  // <u, v>_M = u^T M v, ||u||_M, and the metric length of a segment under this constant metric.
  double dot(Vec2 u, Vec2 v) const {
    return u.x * (m_.a * v.x + m_.b * v.y) + u.y * (m_.b * v.x + m_.c * v.y);
  }
  double length2(Vec2 u) const { return dot(u, u); }
  double length(Vec2 u) const { return std::sqrt(std::max(0.0, length2(u))); }
  // Area scale sqrt(det M): |K|_M = sqrt(det M) |K|.
  double sqrt_det() const { return std::sqrt(std::max(0.0, det())); }
  // Cosine of the angle between u and v measured in this metric.
  double cos_angle(Vec2 u, Vec2 v) const;
  // M^{1/2} u: maps a physical vector to the Euclidean metric space (paper Fig. 1).
  Vec2 to_metric_space(Vec2 u) const;

  Sym2 log() const;
  static Metric2 exp(const Sym2& s);
  // M^alpha (log-Euclidean scalar multiplication, alpha ⊙ M).
  Metric2 power(double alpha) const;
  // M scaled so that lengths are multiplied by s (tensor multiplied by s^2).
  Metric2 scaled_lengths(double s) const { return {m_.a * s * s, m_.b * s * s, m_.c * s * s}; }
  // M with its sizes clipped to [hmin, hmax] and its anisotropy to at most max_aniso.
  Metric2 clipped(double hmin, double hmax, double max_aniso = 0.0) const;

  // OK when every component is finite, the tensor symmetric positive definite.
  // `what` names the tensor in the message ("metric at vertex 12").
  Status validate(const std::string& what = "metric") const;
  bool is_spd() const;

  bool operator==(const Metric2&) const = default;

 private:
  Sym2 m_{1.0, 0.0, 1.0};
};

// Log-Euclidean interpolation (paper eq. 5): exp(sum_i w_i ln M_i). The weights should sum to 1.
Metric2 log_interpolate(std::span<const Metric2> metrics, std::span<const double> weights);
Metric2 log_interpolate(std::initializer_list<Metric2> metrics,
                        std::initializer_list<double> weights);
// Same from stored logarithms (background fields keep ln M per vertex).
Metric2 log_interpolate_logs(std::span<const Sym2> logs, std::span<const double> weights);
// exp((1 - t) ln A + t ln B).
Metric2 log_interpolate(const Metric2& a, const Metric2& b, double t);

// Metric intersection by simultaneous reduction: the largest metric whose unit ball lies in both
// unit balls (in every direction the smaller size of the two, exact for commuting tensors).
Metric2 intersect(const Metric2& a, const Metric2& b);

// Riemannian length of segment e under a geometric variation law between the end-point metrics
// (paper eq. 6): l = l1 (a - 1) / (a ln a), a = l1 / l2 (l1 >= l2); l1 when a ~ 1.
double edge_length_geometric(Vec2 e, const Metric2& m_start, const Metric2& m_end);

}  // namespace amesh
