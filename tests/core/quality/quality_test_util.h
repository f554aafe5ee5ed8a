// Test helpers for the quality tests: small metric fields and meshes of the unit square.
//
//   ConstantField f(Metric2::isotropic(0.5));
//   Mesh m = jittered_square(40, 0.3, 0.2, 7);  // 40x40 cells, 20% of them quads
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "amesh/mesh/mesh.h"
#include "amesh/metric/metric_field.h"

namespace amesh::testing_util {

class ConstantField final : public MetricField {
 public:
  explicit ConstantField(Metric2 m) : m_(m) {}
  Metric2 at(Vec2, LocateHint&) const override { return m_; }
  std::string describe() const override { return "constant"; }

 private:
  Metric2 m_;
};

// The chi metric of ../shared/eval/cases.py (exact source), written out term by term in the
// same order as the python so the test does not depend on the analytic-field code.
class ChiField final : public MetricField {
 public:
  explicit ChiField(double eps) : eps_(eps) {}
  Metric2 at(Vec2 p, LocateHint&) const override {
    constexpr double pi = std::numbers::pi;
    const double x = p.x, y = p.y;
    const double u1 = -100.0 * (y - 0.5 - 0.25 * std::sin(2 * pi * x));
    const double u1x = 50.0 * pi * std::cos(2 * pi * x);
    const double u1y = -100.0;
    const double u1xx = -100.0 * std::pow(pi, 2) * std::sin(2 * pi * x);
    const double t = std::tanh(u1), d1 = 1.0 - t * t, d2 = -2.0 * t * d1;
    double h11 = d2 * u1x * u1x + d1 * u1xx;
    double h12 = d2 * u1x * u1y;
    double h22 = d2 * u1y * u1y;
    const double u2 = 100.0 * (y - x);
    const double t2 = std::tanh(u2), e1 = 1.0 - t2 * t2, e2 = -2.0 * t2 * e1;
    h11 = h11 + e2 * 1e4;
    h12 = h12 - e2 * 1e4;
    h22 = h22 + e2 * 1e4;
    // hessian_metric
    const double m = 0.5 * (h11 + h22);
    const double r = std::sqrt(std::pow(0.5 * (h11 - h22), 2) + h12 * h12);
    const double phi = 0.5 * std::atan2(2.0 * h12, h11 - h22);
    const double l1 = m + r, l2 = m - r;
    const double lo = std::pow(0.1, -2), hi = std::pow(1e-4, -2), c = 2.0 / 9.0;
    const double m1 = std::clamp(c * std::abs(l1) / eps_, lo, hi);
    const double m2 = std::clamp(c * std::abs(l2) / eps_, lo, hi);
    const double cs = std::cos(phi), sn = std::sin(phi);
    return {m1 * cs * cs + m2 * sn * sn, (m1 - m2) * cs * sn, m1 * sn * sn + m2 * cs * cs};
  }
  std::string describe() const override { return "test chi"; }

 private:
  double eps_;
};

// An n x n grid of the unit square, interior vertices jittered by up to `jitter` cells, each
// cell split along a random diagonal or (with probability quad_fraction) kept as a quad.
inline Mesh jittered_square(int n, double jitter, double quad_fraction, unsigned seed) {
  Mesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const double h = 1.0 / n;
  auto id = [n](int i, int j) { return static_cast<Index>(j * (n + 1) + i); };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      Vec2 p{i * h, j * h};
      if (i > 0 && i < n) p.x += jitter * h * u(rng);
      if (j > 0 && j < n) p.y += jitter * h * u(rng);
      m.xy.push_back(p);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      const double r = u01(rng);
      if (r < quad_fraction) {
        m.quad.push_back({a, b, c, d});
      } else if (u01(rng) < 0.5) {
        m.tri.push_back({a, b, c});
        m.tri.push_back({a, c, d});
      } else {
        m.tri.push_back({a, b, d});
        m.tri.push_back({b, c, d});
      }
    }
  return m;
}

}  // namespace amesh::testing_util
