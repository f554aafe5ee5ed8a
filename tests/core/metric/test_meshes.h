// Small test meshes for the metric tests (test-only).
//
//   Mesh m = perturbed_grid(10, 0.2);   // unit_square_grid(10), interior vertices moved randomly
#pragma once

#include <cstdint>

#include "amesh/mesh/mesh.h"
#include "amesh/metric/analytic_field.h"

namespace amesh::testing {

// unit_square_grid(n) with every interior vertex moved by up to `amplitude` / n in x and in y
// (deterministic pseudo-random; amplitude <= 0.25 keeps every triangle positively oriented).
inline Mesh perturbed_grid(int n, double amplitude, std::uint64_t seed = 12345) {
  Mesh m = unit_square_grid(n);
  std::uint64_t s = seed;
  auto uniform = [&s]() {  // in [-1, 1)
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  };
  for (int j = 1; j < n; ++j) {
    for (int i = 1; i < n; ++i) {
      Vec2& p = m.xy[static_cast<std::size_t>(j * (n + 1) + i)];
      p.x += amplitude / n * uniform();
      p.y += amplitude / n * uniform();
    }
  }
  return m;
}

inline double min_signed_area(const Mesh& m) {
  double a = 1e300;
  for (const auto& t : m.tri) {
    a = std::min(a, 0.5 * cross(m.xy[t[1]] - m.xy[t[0]], m.xy[t[2]] - m.xy[t[0]]));
  }
  return a;
}

}  // namespace amesh::testing
