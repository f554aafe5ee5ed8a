#include "amesh/geometry/cubic_spline.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

namespace amesh::geometry {

Expected<CubicSpline> CubicSpline::interpolate(std::vector<Vec2> points, bool closed,
                                               SplineParam param) {
  const std::size_t np = points.size();
  if (np < (closed ? 3u : 2u)) {
    return invalid_argument("spline: " + std::to_string(np) + " points (at least " +
                            (closed ? "3 for a closed" : "2 for an open") + " spline)");
  }
  for (std::size_t i = 0; i < np; ++i) {
    if (!is_finite(points[i])) {
      return invalid_argument("spline: point " + std::to_string(i) + " is not finite");
    }
  }
  CubicSpline s;
  s.closed_ = closed;
  s.param_ = param;
  s.p_ = std::move(points);
  const std::size_t n = closed ? np : np - 1;  // pieces
  s.h_.resize(n);
  s.u_.assign(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double c = norm(s.p_[(i + 1) % np] - s.p_[i]);
    if (!(c > 0)) {
      return invalid_argument("spline: points " + std::to_string(i) + " and " +
                              std::to_string((i + 1) % np) + " coincide");
    }
    s.h_[i] = param == SplineParam::kCentripetal ? std::sqrt(c) : c;
    s.u_[i + 1] = s.u_[i] + s.h_[i];
  }
  const auto P = [&](std::size_t i) { return s.p_[i % np]; };
  const std::vector<double>& h = s.h_;
  // The moment system A M = r, one row per unknown: M_0..M_n open, M_0..M_n-1 closed.
  const std::size_t nu = closed ? n : n + 1;
  std::vector<Eigen::Triplet<double>> a;
  Eigen::MatrixX2d r = Eigen::MatrixX2d::Zero(static_cast<Eigen::Index>(nu), 2);
  const auto add = [&](std::size_t row, std::size_t col, double v) {
    a.emplace_back(static_cast<int>(row), static_cast<int>(col % nu), v);
  };
  // First-derivative continuity at knot i between pieces `prev` and i.
  const auto interior = [&](std::size_t row, std::size_t i, std::size_t prev) {
    add(row, closed ? (i + nu - 1) % nu : i - 1, h[prev]);
    add(row, i, 2 * (h[prev] + h[i % n]));
    add(row, i + 1, h[i % n]);
    const Vec2 rhs =
        (P(i + 1) - P(i)) * (6.0 / h[i % n]) - (P(i) - P(i + np - 1)) * (6.0 / h[prev]);
    r(static_cast<Eigen::Index>(row), 0) = rhs.x;
    r(static_cast<Eigen::Index>(row), 1) = rhs.y;
  };
  if (closed) {
    for (std::size_t i = 0; i < n; ++i) interior(i, i, (i + n - 1) % n);
  } else if (n == 1) {
    add(0, 0, 1.0);  // a straight segment: no curvature
    add(1, 1, 1.0);
  } else if (n == 2) {
    add(0, 0, 1.0);  // the parabola through the three points: one constant second derivative
    add(0, 1, -1.0);
    interior(1, 1, 0);
    add(2, 1, 1.0);
    add(2, 2, -1.0);
  } else {
    // Not-a-knot: the third derivative is continuous at the second and last-but-one knots.
    add(0, 0, h[1]);
    add(0, 1, -(h[0] + h[1]));
    add(0, 2, h[0]);
    for (std::size_t i = 1; i < n; ++i) interior(i, i, i - 1);
    add(n, n - 2, h[n - 1]);
    add(n, n - 1, -(h[n - 2] + h[n - 1]));
    add(n, n, h[n - 2]);
  }
  Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(nu), static_cast<Eigen::Index>(nu));
  A.setFromTriplets(a.begin(), a.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) return invalid_argument("spline: singular moment system");
  const Eigen::MatrixX2d m = lu.solve(r);
  if (lu.info() != Eigen::Success || !m.allFinite()) {
    return invalid_argument("spline: singular moment system");
  }
  s.m_.resize(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    const auto k = static_cast<Eigen::Index>(i % nu);
    s.m_[i] = {m(k, 0), m(k, 1)};
  }
  return s;
}

std::size_t CubicSpline::piece_of(double u) const {
  const auto it = std::upper_bound(u_.begin() + 1, u_.end() - 1, u);
  return static_cast<std::size_t>(it - (u_.begin() + 1));
}

Vec2 CubicSpline::point(double u) const {
  if (!(u > 0)) return p_.front();
  if (u >= u_.back()) return closed_ ? p_.front() : p_.back();
  const std::size_t i = piece_of(u);
  const double hh = h_[i], a = u_[i + 1] - u, b = u - u_[i];
  const Vec2 p0 = p_[i], p1 = p_[(i + 1) % p_.size()];
  const Vec2 m0 = m_[i], m1 = m_[i + 1];
  return (m0 * (a * a * a) + m1 * (b * b * b)) * (1.0 / (6 * hh)) +
         (p0 * (1.0 / hh) - m0 * (hh / 6)) * a + (p1 * (1.0 / hh) - m1 * (hh / 6)) * b;
}

Vec2 CubicSpline::derivative(double u) const {
  u = std::clamp(u, 0.0, u_.back());
  const std::size_t i = piece_of(u);
  const double hh = h_[i], a = u_[i + 1] - u, b = u - u_[i];
  const Vec2 p0 = p_[i], p1 = p_[(i + 1) % p_.size()];
  const Vec2 m0 = m_[i], m1 = m_[i + 1];
  return (m1 * (b * b) - m0 * (a * a)) * (1.0 / (2 * hh)) + (p1 - p0) * (1.0 / hh) -
         (m1 - m0) * (hh / 6);
}

Vec2 CubicSpline::second_derivative(double u) const {
  u = std::clamp(u, 0.0, u_.back());
  const std::size_t i = piece_of(u);
  const double hh = h_[i], a = u_[i + 1] - u, b = u - u_[i];
  return (m_[i] * a + m_[i + 1] * b) * (1.0 / hh);
}

}  // namespace amesh::geometry
