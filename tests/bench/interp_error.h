// File: tests/bench/interp_error.h
//
// P1 interpolation error of a function on a mesh, the same definition as
// ../shared/eval/interp_error.py: a level-8 barycentric lattice (45 points) per triangle, quads
// split along v0-v2; L-inf, L2 (lattice mean times area) and L2 x vertices.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>

#include "amesh/mesh/mesh.h"

namespace amesh::bench {

struct InterpError {
  double linf = 0, l2 = 0, l2_x_nv = 0;
};

inline InterpError interpolation_error(const Mesh& m, const std::function<double(Vec2)>& f) {
  constexpr int kN = 8;
  std::vector<std::array<double, 3>> lattice;
  for (int i = 0; i <= kN; ++i)
    for (int j = 0; j <= kN - i; ++j) {
      const double a = static_cast<double>(i) / kN, b = static_cast<double>(j) / kN;
      lattice.push_back({1 - a - b, a, b});
    }
  std::vector<double> fv(m.xy.size());
  for (std::size_t i = 0; i < m.xy.size(); ++i) fv[i] = f(m.xy[i]);
  double linf = 0, l2 = 0;
  auto one = [&](Index i0, Index i1, Index i2) {
    const Vec2 p0 = m.xy[i0], p1 = m.xy[i1], p2 = m.xy[i2];
    const double area = 0.5 * std::abs(cross(p1 - p0, p2 - p0));
    double acc = 0;
    for (const auto& b : lattice) {
      const Vec2 x = p0 * b[0] + p1 * b[1] + p2 * b[2];
      const double e = std::abs(f(x) - (b[0] * fv[i0] + b[1] * fv[i1] + b[2] * fv[i2]));
      linf = std::max(linf, e);
      acc += e * e;
    }
    l2 += area * acc / static_cast<double>(lattice.size());
  };
  for (const auto& t : m.tri) one(t[0], t[1], t[2]);
  for (const auto& q : m.quad) {
    one(q[0], q[1], q[2]);
    one(q[0], q[2], q[3]);
  }
  InterpError r;
  r.linf = linf;
  r.l2 = std::sqrt(l2);
  r.l2_x_nv = r.l2 * static_cast<double>(m.xy.size());
  return r;
}

}  // namespace amesh::bench
