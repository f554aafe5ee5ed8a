// File: amesh/geometry/cubic_spline.h
//
// CubicSpline: the C2 interpolating cubic spline through given points, open (not-a-knot end
// conditions: exact for a cubic; three points give the parabola through them) or closed
// (periodic: the last point joins the first with C2 continuity). Knots by chord length or
// centripetal (square root of chord length, no cusps or self-loops on uneven spacing). The
// spline's own parameter u runs over [0, knot(n)]; point(u) of piece i is the moment form
//
//   p(u) = M_i (u_i+1 - u)^3 / 6h + M_i+1 (u - u_i)^3 / 6h + (p_i / h - M_i h / 6)(u_i+1 - u)
//        + (p_i+1 / h - M_i+1 h / 6)(u - u_i),      h = u_i+1 - u_i
//
// with the second derivatives M solved once (a sparse LU of the moment system).
//
//   auto s = geometry::CubicSpline::interpolate(pts, /*closed=*/false,
//                                               geometry::SplineParam::kCentripetal);
//   if (!s) return s.status();
//   Vec2 mid = s->point(0.5 * s->knot(s->num_pieces()));
#pragma once

#include <cstddef>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/geometry/vec2.h"

namespace amesh::geometry {

enum class SplineParam {
  kChordLength,  // knot spacing = chord length
  kCentripetal,  // knot spacing = sqrt(chord length)
};

class CubicSpline {
 public:
  // INVALID_ARGUMENT: fewer than 2 points (3 when closed), a non-finite point, two consecutive
  // equal points (the closing pair too when closed).
  static Expected<CubicSpline> interpolate(std::vector<Vec2> points, bool closed,
                                           SplineParam param);

  // Pieces: points - 1 open, points closed.
  std::size_t num_pieces() const { return h_.size(); }
  // Knot i (0 <= i <= num_pieces()); knot(0) = 0.
  double knot(std::size_t i) const { return u_[i]; }
  double total() const { return u_.back(); }
  // The piece holding u (clamped to the spline's range).
  std::size_t piece_of(double u) const;
  // Position and derivatives with respect to u; u clamped to [0, total()]. point(knot(i)) is
  // the interpolated point i (exactly at the two ends of an open spline).
  Vec2 point(double u) const;
  Vec2 derivative(double u) const;
  Vec2 second_derivative(double u) const;

  const std::vector<Vec2>& points() const { return p_; }
  bool closed() const { return closed_; }
  SplineParam param() const { return param_; }

 private:
  std::vector<Vec2> p_;    // the interpolated points (closed: without repeating the first)
  std::vector<double> u_;  // knots, num_pieces() + 1
  std::vector<double> h_;  // knot spacing per piece
  std::vector<Vec2> m_;    // second derivatives at the knots, num_pieces() + 1
  bool closed_ = false;
  SplineParam param_ = SplineParam::kCentripetal;
};

}  // namespace amesh::geometry
