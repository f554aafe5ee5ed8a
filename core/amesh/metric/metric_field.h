// File: amesh/metric/metric_field.h
//
// MetricField: anything that gives a metric tensor at a point of the plane — an analytic
// formula, a background mesh (metric/interpolation.h says how it is interpolated), a metric
// derived from a solution.
// Implementations are immutable after construction and safe to call from several threads, each
// with its own LocateHint (a background field remembers where the last query landed there).
//
//   amesh::LocateHint hint;
//   for (Vec2 p : points) use(field.at(p, hint));   // consecutive nearby queries walk little
#pragma once

#include <cstdint>
#include <string>

#include "amesh/geometry/vec2.h"
#include "amesh/metric/metric2.h"

namespace amesh {

// Where the previous query was found (a background triangle); -1 = nowhere yet. `inner` is the
// same for a field that a composite field queries inside (the input metric under a graded
// background), so that each keeps its own.
struct LocateHint {
  std::int32_t triangle = -1;
  std::int32_t inner = -1;
};

class MetricField {
 public:
  virtual ~MetricField() = default;
  // The metric at p. Never fails: a point outside a background mesh gets the metric of the
  // nearest point of its boundary.
  virtual Metric2 at(Vec2 p, LocateHint& hint) const = 0;
  Metric2 at(Vec2 p) const {
    LocateHint h;
    return at(p, h);
  }
  // Short description ("analytic:chi eps=0.0027", "background: 40401 vertices").
  virtual std::string describe() const = 0;
};

// Riemannian length of segment [p, q] (paper eq. 3) by `gauss_points`-point Gauss-Legendre
// quadrature of sqrt(e^T M(x(t)) e) (DESIGN.md §4 uses 8 points). gauss_points in [1, 16]
// (clamped to that range). `hint` is passed to every field.at() call and left where the last
// quadrature point was found.
double edge_length(const MetricField& field, Vec2 p, Vec2 q, LocateHint& hint,
                   int gauss_points = 8);

// The parameter t in [0, 1] of p + t (q - p) where edge_length(field, p, q, hint, gauss_points)
// reaches `frac` of its total: node i stands for the cell of [0, 1] its weight covers (cells in
// node order), linear within the cell. Where one node carries most of the measure (a zone finer
// than the node spacing), t falls in that node's cell. 0.5 when the measure is 0 or not finite.
double edge_length_split(const MetricField& field, Vec2 p, Vec2 q, LocateHint& hint, double frac,
                         int gauss_points = 8);

// Gauss-Legendre nodes on [0, 1] and weights summing to 1, for n in [1, 16] (static tables, no
// allocation; nodes ascending). Any other n gives the empty rule {0, nullptr, nullptr}.
struct GaussRule {
  int n = 0;
  const double* t = nullptr;
  const double* w = nullptr;
};
GaussRule gauss_legendre_01(int n);

}  // namespace amesh
