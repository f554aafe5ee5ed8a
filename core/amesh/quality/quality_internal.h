// File: amesh/quality/quality_internal.h
//
// Private helpers of the quality concept, shared by quality_report.cc, picture.cc and the tests.
// Not part of the public API.
//
//   EdgeTable et = quality_internal::unique_edges(mesh);  // sorted (lo, hi) + multiplicity
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "amesh/mesh/mesh.h"
#include "amesh/metric/metric2.h"

namespace amesh::quality_internal {

// Physical corner angle at a of triangle (a, b, c), degrees, as evaluate.py computes it.
double corner_angle_deg(Vec2 a, Vec2 b, Vec2 c);
// Signed area of (p0, p1, p2), evaluate.py's formula.
double signed_area2(Vec2 p0, Vec2 p1, Vec2 p2);
// a ux^2 + 2 b ux uy + c uy^2.
double metric_length2(double a, double b, double c, double ux, double uy);
// 4 sqrt(3) |K|_M / sum l_M(e_i)^2 under the constant metric m (0 for a degenerate triangle).
double triangle_quality(const Metric2& m, Vec2 p0, Vec2 p1, Vec2 p2);

// Gauss-Legendre nodes on [0, 1], ascending, weights summing to 1; n clamped to [1, 16].
struct GaussNodes {
  int n = 0;
  std::array<double, 16> t{}, w{};
};
GaussNodes gauss_nodes(int n);

// Unique undirected edges of the triangles and quads, sorted lexicographically by
// (lo, hi) with lo <= hi, as numpy.unique of the sorted pairs; count = number of element
// sides on the edge; reversed = the (first) element runs hi -> lo along it. Indices must
// have been checked to be in range.
struct EdgeTable {
  std::vector<std::array<Index, 2>> edges;
  std::vector<std::int32_t> count;
  std::vector<std::uint8_t> reversed;
};
EdgeTable unique_edges(const Mesh& mesh);

// numpy.median: the middle value, or the mean of the two middle values.
double median_of(std::vector<double> v);

// Threads to use for n items with at least min_chunk items each; requested 0 = hardware.
int worker_count(std::size_t n, int requested, std::size_t min_chunk);

}  // namespace amesh::quality_internal
