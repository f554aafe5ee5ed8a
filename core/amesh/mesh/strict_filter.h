// File: amesh/mesh/strict_filter.h  (internal)
//
// The orientation filter of the strict point-in-triangle test of locate() and Locator (and of
// BackgroundField::at's walk from its hint, which inlines it): the sub-areas of p in (a, b, c)
// and whether their signs are certain (Shewchuk's first error bound for orient2d). One
// definition, so that every caller decides and interpolates alike, to the bit.
#pragma once

#include <cmath>
#include <limits>

#include "amesh/geometry/vec2.h"

namespace amesh {

struct StrictFilter {
  double w[3] = {0, 0, 0};  // sub-areas opposite a, b, c (orientations relative to p)
  int beyond = -1;          // the first edge p is surely beyond (its sub-area surely < 0)
  bool sure = true;         // all three signs certain: with beyond < 0, p strictly inside
};

inline StrictFilter strict_filter(Vec2 a, Vec2 b, Vec2 c, Vec2 p) {
  constexpr double kEps = 0x1p-53;
  constexpr double kErrBoundA = (3.0 + 16.0 * kEps) * kEps;
  StrictFilter f;
  const Vec2 pa = a - p, pb = b - p, pc = c - p;
  f.w[0] = cross(pb, pc);
  f.w[1] = cross(pc, pa);
  f.w[2] = cross(pa, pb);
  const double sum[3] = {std::abs(pb.x * pc.y) + std::abs(pb.y * pc.x),
                         std::abs(pc.x * pa.y) + std::abs(pc.y * pa.x),
                         std::abs(pa.x * pb.y) + std::abs(pa.y * pb.x)};
  for (int k = 0; k < 3; ++k) {
    if (!(sum[k] > 1e-280 && sum[k] <= std::numeric_limits<double>::max()) ||
        !(std::abs(f.w[k]) > kErrBoundA * sum[k])) {
      f.sure = false;
    } else if (f.w[k] < 0) {
      f.beyond = k;
      return f;
    }
  }
  return f;
}

}  // namespace amesh
