// File: amesh/metric/hessian.h
//
// A metric from a solution field: Hessian recovery of a P1 scalar field on a triangle (or mixed)
// mesh, and the Loseille-Alauzet multi-scale Lp metric that minimises the Lp norm of the P1
// interpolation error for a target complexity N (the continuous vertex count):
//
//   M_Lp = D_N (det|H|)^(-1/(2p+2)) |H|,   D_N = N (integral of det|H|^(p/(2p+2)))^-1
//   L-infinity (p = 0 or p = inf):  M = D_N |H|,   D_N = N / integral of sqrt(det|H|)
//
// so that the complexity C(M) = integral of sqrt(det M) equals N before clipping. |H| = R|L|R^T.
// Integrals use P1 (vertex-lumped) quadrature on the mesh: sum over elements of |K| times the
// mean of the three vertex values (quads as two triangles split along v0-v2).
//
//   AMESH_ASSIGN_OR_RETURN(std::vector<Sym2> hess, recover_hessian(mesh, u));
//   LpMetricOptions opt;  opt.p = 2;  opt.complexity = 4000;
//   AMESH_ASSIGN_OR_RETURN(std::vector<Metric2> m, lp_metric(mesh, u, opt));
//   AMESH_ASSIGN_OR_RETURN(auto both, intersect_metrics(std::vector{m_u, m_v}));
#pragma once

#include <limits>
#include <span>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/mesh/mesh.h"
#include "amesh/metric/metric2.h"

namespace amesh {

// Least-squares fit of `values` (one per vertex) on each vertex patch, in the patch's own
// principal frame (each axis scaled by the patch's extent along it, so that a thin layer's
// patch is as well conditioned as a round one): a quadratic on the 1-ring (the vertices of the
// elements around it, the vertex included) at interior vertices, a cubic on at least 2 rings at
// boundary vertices (on an edge of one element only: a one-sided quadratic fit takes the cubic
// terms into the Hessian). Rings are added (up to 4, 5 for the cubic) while the patch has too
// few points or the fit is ill-conditioned. Exact (to rounding) for quadratic fields on any mesh
// where the patches are unisolvent. An isolated vertex, or a patch still singular after the
// last ring, gets the minimum-norm quadratic fit (zero when nothing can be said).
// INVALID_ARGUMENT: values.size() != number of vertices, a non-finite value or coordinate
// (naming the vertex), an element vertex index out of range (naming the element).
// Does not need the mesh adjacency.
Expected<std::vector<Sym2>> recover_hessian(const Mesh& mesh, std::span<const double> values);

struct LpMetricOptions {
  double p = 2.0;              // norm exponent, p > 0; 0 or +infinity = L-infinity
  double complexity = 1000.0;  // target N = integral of sqrt(det M), > 0
  double hmin = 1e-8;          // sizes clipped to [hmin, hmax] after normalisation
  double hmax = 1e8;
  double max_anisotropy = 1e6;  // h_max / h_min <= this (>= 1)
};

// lp_metric_from_hessians() on recover_hessian(mesh, values).
Expected<std::vector<Metric2>> lp_metric(const Mesh& mesh, std::span<const double> values,
                                         const LpMetricOptions& opt);

// The Lp metric of given vertex Hessians (recovered, or analytic). Before normalising, |lambda|
// is floored at 1e-12 of the largest |lambda| over the mesh, so that a zero Hessian gives a
// large but finite size (then clipped by hmax), not det 0; an identically zero Hessian gives the
// uniform isotropic metric of complexity N. INVALID_ARGUMENT for bad options (naming the field),
// hessians.size() != number of vertices, a non-finite Hessian (naming the vertex), a mesh of
// zero area.
Expected<std::vector<Metric2>> lp_metric_from_hessians(const Mesh& mesh,
                                                       std::span<const Sym2> hessians,
                                                       const LpMetricOptions& opt);

// Vertex-wise intersect() of several metric fields on the same vertices (each sized alike).
// INVALID_ARGUMENT for no field or different sizes.
Expected<std::vector<Metric2>> intersect_metrics(std::span<const std::vector<Metric2>> fields);

// C(M) = integral of sqrt(det M) over the mesh by the same P1 quadrature (M given per vertex);
// 0 when metrics.size() != number of vertices.
double metric_complexity(const Mesh& mesh, std::span<const Metric2> metrics);

}  // namespace amesh
