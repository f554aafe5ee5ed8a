#include "amesh/geometry/curve.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "amesh/metric/metric_field.h"

namespace amesh::geometry {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

Vec2 on_circle(Vec2 c, double r, double theta) {
  return {c.x + r * std::cos(theta), c.y + r * std::sin(theta)};
}

}  // namespace

Curve Curve::segment(Vec2 a, Vec2 b, std::int32_t ref) {
  Curve c;
  c.kind_ = Kind::kSegment;
  c.ref_ = ref;
  c.a_ = a;
  c.b_ = b;
  return c;
}

Curve Curve::arc(Vec2 centre, double radius, double start, double sweep, std::int32_t ref) {
  Curve c;
  c.kind_ = Kind::kArc;
  c.ref_ = ref;
  c.a_ = centre;
  c.radius_ = radius;
  c.theta0_ = start;
  c.sweep_ = sweep;
  c.arc_start_ = on_circle(centre, radius, start);
  // A full circle ends exactly where it starts.
  c.arc_end_ = std::abs(std::abs(sweep) - kTwoPi) <= 1e-15 * kTwoPi
                   ? c.arc_start_
                   : on_circle(centre, radius, start + sweep);
  return c;
}

Curve Curve::circle(Vec2 centre, double radius, std::int32_t ref) {
  return arc(centre, radius, 0.0, kTwoPi, ref);
}

Expected<Curve> Curve::arc_through(Vec2 a, Vec2 m, Vec2 b, std::int32_t ref) {
  if (!is_finite(a) || !is_finite(m) || !is_finite(b)) {
    return invalid_argument("arc: a point is not finite");
  }
  if (a == m || m == b) return invalid_argument("arc: repeated point");
  if (a == b) {
    // The full circle through a and the opposite point m, turning counter-clockwise.
    const Vec2 c = (a + m) * 0.5;
    const Vec2 d = a - c;
    Curve k = arc(c, norm(d), std::atan2(d.y, d.x), kTwoPi, ref);
    k.arc_start_ = k.arc_end_ = a;
    return k;
  }
  // Circumcentre of (a, m, b), relative to a.
  const Vec2 u = m - a, v = b - a;
  const double d = 2.0 * cross(u, v);
  const double scale = std::max(norm2(u), norm2(v));
  if (!(std::abs(d) > 1e-14 * scale))
    return invalid_argument("arc: the three points are collinear");
  const Vec2 rel{(v.y * norm2(u) - u.y * norm2(v)) / d, (u.x * norm2(v) - v.x * norm2(u)) / d};
  const Vec2 c = a + rel;
  const double r = norm(a - c);
  const double ta = std::atan2(a.y - c.y, a.x - c.x);
  const double tb = std::atan2(b.y - c.y, b.x - c.x);
  // Points met counter-clockwise along a circle make a counter-clockwise triangle.
  const bool ccw = cross(m - a, b - a) > 0;
  double sweep = tb - ta;
  if (ccw) {
    while (sweep <= 0) sweep += kTwoPi;
  } else {
    while (sweep >= 0) sweep -= kTwoPi;
  }
  Curve k = arc(c, r, ta, sweep, ref);
  k.arc_start_ = a;
  k.arc_end_ = b;
  return k;
}

Expected<Curve> Curve::spline(std::vector<Vec2> points, bool closed, SplineParam param,
                              std::int32_t ref) {
  AMESH_ASSIGN_OR_RETURN(CubicSpline s, CubicSpline::interpolate(std::move(points), closed, param));
  Curve c;
  c.kind_ = Kind::kSpline;
  c.ref_ = ref;
  c.spline_ = std::make_shared<const CubicSpline>(std::move(s));
  return c;
}

Status Curve::validate() const {
  switch (kind_) {
    case Kind::kSegment:
      if (!is_finite(a_) || !is_finite(b_))
        return invalid_argument("segment: a point is not finite");
      if (a_ == b_) return invalid_argument("segment: zero length");
      return {};
    case Kind::kArc:
      if (!is_finite(a_) || !std::isfinite(theta0_) || !std::isfinite(sweep_)) {
        return invalid_argument("arc: a value is not finite");
      }
      if (!(radius_ > 0) || !std::isfinite(radius_)) {
        return invalid_argument("arc: radius must be > 0, got " + std::to_string(radius_));
      }
      if (!(std::abs(sweep_) > 0) || std::abs(sweep_) > kTwoPi * (1 + 1e-12)) {
        return invalid_argument("arc: sweep must be in (0, 2 pi] in magnitude, got " +
                                std::to_string(sweep_));
      }
      return {};
    case Kind::kSpline:
      if (!spline_) return invalid_argument("spline: no data");
      return {};
  }
  return {};
}

Vec2 Curve::base_point(double s) const {
  switch (kind_) {
    case Kind::kSegment:
      if (s <= 0) return a_;
      if (s >= 1) return b_;
      return a_ + (b_ - a_) * s;
    case Kind::kArc:
      if (s <= 0) return arc_start_;
      if (s >= 1) return arc_end_;
      return on_circle(a_, radius_, theta0_ + sweep_ * s);
    case Kind::kSpline:
      return spline_->point(s * spline_->total());
  }
  return a_;
}

Vec2 Curve::base_derivative(double s) const {
  switch (kind_) {
    case Kind::kSegment:
      return b_ - a_;
    case Kind::kArc: {
      const double th = theta0_ + sweep_ * s;
      return Vec2{-std::sin(th), std::cos(th)} * (radius_ * sweep_);
    }
    case Kind::kSpline:
      return spline_->derivative(s * spline_->total()) * spline_->total();
  }
  return {};
}

Vec2 Curve::base_second(double s) const {
  switch (kind_) {
    case Kind::kSegment:
      return {};
    case Kind::kArc: {
      const double th = theta0_ + sweep_ * s;
      return Vec2{-std::cos(th), -std::sin(th)} * (radius_ * sweep_ * sweep_);
    }
    case Kind::kSpline: {
      const double T = spline_->total();
      return spline_->second_derivative(s * T) * (T * T);
    }
  }
  return {};
}

Vec2 Curve::point(double t) const { return base_point(reversed_ ? 1.0 - t : t); }

Vec2 Curve::derivative(double t) const {
  return reversed_ ? -base_derivative(1.0 - t) : base_derivative(t);
}

Vec2 Curve::second_derivative(double t) const { return base_second(reversed_ ? 1.0 - t : t); }

double Curve::curvature(double t) const {
  if (kind_ == Kind::kSegment) return 0.0;
  if (kind_ == Kind::kArc) return 1.0 / radius_;
  const Vec2 d1 = derivative(t), d2 = second_derivative(t);
  const double n = norm(d1);
  return n > 0 ? std::abs(cross(d1, d2)) / (n * n * n) : 0.0;
}

Vec2 Curve::start() const { return point(0.0); }
Vec2 Curve::end() const { return point(1.0); }

bool Curve::closed() const {
  if (kind_ == Kind::kSpline) return spline_->closed();
  if (kind_ == Kind::kArc) return arc_start_ == arc_end_;
  return false;
}

double Curve::base_length(double s0, double s1) const {
  if (kind_ == Kind::kSegment) return norm(b_ - a_) * (s1 - s0);
  if (kind_ == Kind::kArc) return radius_ * std::abs(sweep_) * (s1 - s0);
  // Two 8-point rules per spline piece, split at the knots.
  const GaussRule g = gauss_legendre_01(8);
  const double T = spline_->total();
  double total = 0.0;
  double lo = s0;
  std::size_t i = spline_->piece_of(s0 * T);
  while (lo < s1) {
    const double knot_hi = i + 1 < spline_->num_pieces() ? spline_->knot(i + 1) / T : 1.0;
    const double hi = std::min(s1, knot_hi);
    for (int half = 0; half < 2; ++half) {
      const double a = lo + (hi - lo) * 0.5 * half, w = (hi - lo) * 0.5;
      for (int k = 0; k < g.n; ++k) total += g.w[k] * w * norm(base_derivative(a + w * g.t[k]));
    }
    lo = hi;
    ++i;
    if (i >= spline_->num_pieces()) break;
  }
  return total;
}

double Curve::length(double t0, double t1) const {
  t0 = std::clamp(t0, 0.0, 1.0);
  t1 = std::clamp(t1, 0.0, 1.0);
  if (t1 < t0) std::swap(t0, t1);
  return reversed_ ? base_length(1.0 - t1, 1.0 - t0) : base_length(t0, t1);
}

std::vector<double> Curve::breaks() const {
  if (kind_ != Kind::kSpline) return {0.0, 1.0};
  std::vector<double> b(spline_->num_pieces() + 1);
  const double T = spline_->total();
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = spline_->knot(i) / T;
  b.front() = 0.0;
  b.back() = 1.0;
  if (reversed_) {
    std::reverse(b.begin(), b.end());
    for (double& x : b) x = 1.0 - x;
  }
  return b;
}

Curve::Projection Curve::project(Vec2 p, double t0, double t1) const {
  t0 = std::clamp(t0, 0.0, 1.0);
  t1 = std::clamp(t1, 0.0, 1.0);
  if (t1 < t0) std::swap(t0, t1);
  Projection best;
  best.distance = INFINITY;
  const auto consider = [&](double t) {
    t = std::clamp(t, t0, t1);
    const Vec2 q = point(t);
    const double d = norm(q - p);
    if (d < best.distance) best = {t, q, d};
  };
  consider(t0);
  consider(t1);
  if (kind_ == Kind::kSegment) {
    const Vec2 s = start(), e = end() - start();
    consider(dot(p - s, e) / norm2(e));
    return best;
  }
  if (kind_ == Kind::kArc) {
    // The angle of p in this curve's direction, as a parameter (and one turn either way).
    const Vec2 s = start();
    const double th0 = std::atan2(s.y - a_.y, s.x - a_.x);
    const double sw = reversed_ ? -sweep_ : sweep_;
    const double phi = std::atan2(p.y - a_.y, p.x - a_.x);
    double d = phi - th0;
    if (sw > 0) {
      d = std::fmod(d, kTwoPi);
      if (d < 0) d += kTwoPi;
    } else {
      d = std::fmod(d, kTwoPi);
      if (d > 0) d -= kTwoPi;
    }
    const double t = d / sw;
    if (t >= t0 && t <= t1) consider(t);
    const double t2 = t - kTwoPi / std::abs(sw);
    if (t2 >= t0 && t2 <= t1) consider(t2);
    return best;
  }
  // Spline: the best of 8 samples per piece within [t0, t1], then Newton on (x - p) . x' = 0.
  const std::vector<double> br = breaks();
  for (std::size_t i = 0; i + 1 < br.size(); ++i) {
    const double lo = std::max(t0, br[i]), hi = std::min(t1, br[i + 1]);
    if (hi < lo) continue;
    for (int k = 0; k <= 8; ++k) consider(lo + (hi - lo) * k / 8.0);
  }
  double t = best.t;
  for (int it = 0; it < 30; ++it) {
    const Vec2 x = point(t), d1 = derivative(t), d2 = second_derivative(t);
    const double g = dot(x - p, d1);
    const double dg = norm2(d1) + dot(x - p, d2);
    if (!(dg > 0)) break;
    const double tn = std::clamp(t - g / dg, t0, t1);
    if (std::abs(tn - t) <= 1e-15) {
      t = tn;
      break;
    }
    t = tn;
  }
  consider(t);
  return best;
}

Curve Curve::reversed() const {
  Curve c = *this;
  switch (kind_) {
    case Kind::kSegment:
      std::swap(c.a_, c.b_);
      break;
    case Kind::kArc:
      c.theta0_ = theta0_ + sweep_;
      c.sweep_ = -sweep_;
      std::swap(c.arc_start_, c.arc_end_);
      break;
    case Kind::kSpline:
      c.reversed_ = !reversed_;
      break;
  }
  return c;
}

}  // namespace amesh::geometry
