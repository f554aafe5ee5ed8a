// File: amesh/metric/bend_limit.h
//
// The long size of a strongly anisotropic metric, limited by how fast its directions turn.
// Along a layer whose directions turn with a radius R (a curved shock, a boundary layer on a
// curved wall), a straight edge of length L along the layer leaves it: its direction differs
// from the layer's by up to L / (2R) at its ends, across which the fine size h1 measures. Such
// an edge is about L^2 / (4 R h1) long in the metric from the turn alone, so where the long size
// h2 exceeds ~2 sqrt(R h1) the metric asks for edges that no straight-sided mesh has, and the
// rows of an advancing front stop where their edges become too long (the circle case with a
// fine size of 0.0005 instead of 0.002 had 8.6% of its angles above 160 degrees). The cap keeps
// h2 <= kBendC sqrt(R h1) (and >= h1). A metric derived from a solution's Hessian is within it
// (its long size along a curved layer already comes from the layer's curvature); a metric
// built from sizes is often not.
//
//   const double rate = amesh::bend_rate(field, p, m, hint);   // once per point
//   const amesh::Metric2 capped = amesh::bend_cap(m, rate);     // the cap, with that turn rate
#pragma once

#include <memory>
#include <string>

#include "amesh/metric/metric_field.h"

namespace amesh {

// h2 <= kBendC sqrt(R h1). Meshes of circular layers (fine sizes 1e-4 to 1e-3, long sizes 0.02
// to 0.1, radii 0.3 to 0.9) have 0.23-0.30% of their angles above 160 degrees for kBendC in
// [1.4, 1.9], with fewer vertices as it grows; from 2.0 on the fronts fail again (9.4% at 2.4).
inline constexpr double kBendC = 1.75;

// The rate (radians per unit length) at which the fine eigenvector of the field turns along the
// long one at p, from probes at +-h2/4 (the second only when the first does not show it far
// below a rate that lets the cap bind); `m` is the field's metric at p. 0 where the metric is
// nearly isotropic (below 4), where no probe is anisotropic enough (below 2) to have a
// direction, or where the two sides' turns differ by more than a factor 3 (two layers crossing:
// their directions turn there at one side, not as along a bend).
double bend_rate(const MetricField& field, Vec2 p, const Metric2& m, LocateHint& hint);

// m with its long size capped at kBendC sqrt(h1 / rate) (never below h1); m itself when the cap
// does not bind or rate <= 0. *factor (optional): the capped long size over m's (1: unchanged).
// *near (optional): whether the rate lets the cap bind within a factor 2 of m's long size, the
// rates worth keeping for the points near this one (their h1 may be finer).
Metric2 bend_cap(const Metric2& m, double rate, double* factor = nullptr, bool* near = nullptr);

// A field with every tensor capped by the bend of its own directions (three evaluations of the
// base field per anisotropic point).
class BendLimitedField final : public MetricField {
 public:
  explicit BendLimitedField(std::shared_ptr<const MetricField> base) : base_(std::move(base)) {}
  using MetricField::at;
  Metric2 at(Vec2 p, LocateHint& hint) const override {
    const Metric2 m = base_->at(p, hint);
    return bend_cap(m, bend_rate(*base_, p, m, hint));
  }
  std::string describe() const override { return "bend-limited: " + base_->describe(); }

 private:
  std::shared_ptr<const MetricField> base_;
};

}  // namespace amesh
