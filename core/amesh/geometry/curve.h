// File: amesh/geometry/curve.h
//
// Curve: one piece of a domain's true boundary between two corners, with its edge ref: a
// straight segment, a circular arc (centre, radius, start angle and signed sweep; a full
// circle when |sweep| = 2 pi) or an interpolating C2 cubic spline (geometry/cubic_spline.h;
// open between corners, closed for a whole loop). The parameter t runs over [0, 1] from
// start() to end(); point(t) lies on the curve to rounding (an arc's points at distance
// radius from the centre to ~1e-16 relative), point(0) and point(1) are start() and end()
// exactly. A value type, cheap to copy (a spline's data is shared).
//
//   auto c = geometry::Curve::arc_through({1, 0}, {0, 1}, {-1, 0}, /*ref=*/7);
//   if (!c) return c.status();
//   geometry::Curve::Projection pr = c->project({0, 2});  // t = 0.5, point (0, 1)
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/geometry/cubic_spline.h"
#include "amesh/geometry/vec2.h"

namespace amesh::geometry {

class Curve {
 public:
  enum class Kind { kSegment, kArc, kSpline };

  Curve() = default;  // the segment (0,0)-(0,0): validate() refuses it
  static Curve segment(Vec2 a, Vec2 b, std::int32_t ref = 0);
  // From angle `start` (radians) over `sweep` (> 0 counter-clockwise, < 0 clockwise).
  static Curve arc(Vec2 centre, double radius, double start, double sweep, std::int32_t ref = 0);
  // The full circle from angle 0, counter-clockwise.
  static Curve circle(Vec2 centre, double radius, std::int32_t ref = 0);
  // The arc from a through m to b (INVALID_ARGUMENT when the three are collinear or repeated);
  // a == b with m opposite gives the full circle of diameter a-m.
  static Expected<Curve> arc_through(Vec2 a, Vec2 m, Vec2 b, std::int32_t ref = 0);
  // The interpolating spline (CubicSpline::interpolate's errors).
  static Expected<Curve> spline(std::vector<Vec2> points, bool closed, SplineParam param,
                                std::int32_t ref = 0);

  Kind kind() const { return kind_; }
  std::int32_t ref() const { return ref_; }
  void set_ref(std::int32_t ref) { ref_ = ref; }
  // OK, or INVALID_ARGUMENT: a non-finite value, a zero-length segment, a radius <= 0, a sweep
  // of 0 or beyond 2 pi.
  Status validate() const;

  Vec2 point(double t) const;
  Vec2 derivative(double t) const;         // d point / dt
  Vec2 second_derivative(double t) const;  // d2 point / dt2
  // Unsigned curvature |x' x x''| / |x'|^3 (0 on a segment, 1 / radius on an arc).
  double curvature(double t) const;
  Vec2 start() const;
  Vec2 end() const;
  // True for a full circle and a closed spline: start() == end().
  bool closed() const;
  // Euclidean arc length (exact for segments and arcs; 8-point Gauss-Legendre on every spline
  // piece otherwise).
  double length() const { return length(0.0, 1.0); }
  double length(double t0, double t1) const;
  // Parameters where the curve's smooth pieces join (0 and 1 included; a spline's knots):
  // quadratures should not straddle them.
  std::vector<double> breaks() const;

  struct Projection {
    double t = 0.0;
    Vec2 point;
    double distance = 0.0;
  };
  // The closest point of the curve to p (of its part t0 <= t <= t1).
  Projection project(Vec2 p) const { return project(p, 0.0, 1.0); }
  Projection project(Vec2 p, double t0, double t1) const;

  // The same curve traversed from end() to start() (t -> 1 - t).
  Curve reversed() const;

  // Kind-specific data (segment: a, b; arc: centre, radius, start angle, sweep; spline: the
  // spline in its own direction, see is_reversed()).
  Vec2 a() const { return a_; }
  Vec2 b() const { return b_; }
  Vec2 centre() const { return a_; }
  double radius() const { return radius_; }
  double start_angle() const { return theta0_; }
  double sweep() const { return sweep_; }
  const CubicSpline* spline_data() const { return spline_.get(); }
  bool is_reversed() const { return reversed_; }

 private:
  Vec2 base_point(double s) const;
  Vec2 base_derivative(double s) const;
  Vec2 base_second(double s) const;
  double base_length(double s0, double s1) const;

  Kind kind_ = Kind::kSegment;
  std::int32_t ref_ = 0;
  Vec2 a_, b_;  // segment ends; arc: a_ = centre, b_ = unused
  double radius_ = 0.0, theta0_ = 0.0, sweep_ = 0.0;
  Vec2 arc_start_, arc_end_;  // arc: its exact ends (given or computed once)
  std::shared_ptr<const CubicSpline> spline_;
  bool reversed_ = false;  // spline only: t runs against the spline's own direction
};

}  // namespace amesh::geometry
