// File: amesh/metric/gradation.h
//
// Metric gradation (Alauzet, "Size gradation control of anisotropic meshes", 2010): bounds how
// fast the sizes may grow along the mesh edges, like mmg's -hgrad or BAMG's -ratio. For an edge
// e = pq, the metric of p grown along e is
//     G_p(q) = eta M_p,   eta = (1 + l_Mp(e) ln(ratio))^-2      (sizes times 1 + l ln ratio)
// and M_q is replaced by intersect(M_q, G_p(q)); symmetrically for p. A work-list of vertices
// whose metric changed (by more than `tolerance`, measured in that metric) is processed until it
// is empty, so at the end every edge satisfies, up to `tolerance`,
//     M_q >= eta_p M_p  and  M_p >= eta_q M_q   (in the sense of quadratic forms).
// Metrics only grow (sizes only shrink). Vertices are processed finest first (largest det M, a
// Dijkstra-like order), so most are visited about once. Always terminates (max_passes bound).
//
//   std::vector<Metric2> m = ...;                       // one per vertex of mesh
//   AMESH_RETURN_IF_ERROR(apply_gradation(mesh, m, 1.3));
#pragma once

#include <cstdint>
#include <vector>

#include "amesh/common/status.h"
#include "amesh/mesh/mesh.h"
#include "amesh/metric/metric2.h"

namespace amesh {

struct GradationOptions {
  double ratio = 1.3;       // > 1; size growth per unit metric length is at most ln(ratio)
  double tolerance = 1e-3;  // relative change below which a metric is left as it is
  int max_passes = 100;     // bound: at most max_passes * num_vertices vertex visits
};

struct GradationStats {
  std::int64_t visits = 0;   // vertices taken from the work-list
  std::int64_t updates = 0;  // metrics changed
  bool converged = true;     // false when max_passes stopped the loop first
};

// Edges are those of the triangles and quads (quad edges, not diagonals).
// INVALID_ARGUMENT: ratio <= 1 or not finite, tolerance <= 0, metrics.size() != vertices, a
// non-SPD metric (naming the vertex), an element vertex index out of range (naming the element).
Status apply_gradation(const Mesh& mesh, std::vector<Metric2>& metrics, double ratio);
Expected<GradationStats> apply_gradation(const Mesh& mesh, std::vector<Metric2>& metrics,
                                         const GradationOptions& options);

// Largest generalized eigenvalue of (a, b): max over u of (u^T a u) / (u^T b u). <= 1 means
// a <= b (the unit ball of b lies in that of a). Both SPD.
double max_generalized_eigenvalue(const Metric2& a, const Metric2& b);

}  // namespace amesh
