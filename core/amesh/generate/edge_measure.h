// File: amesh/generate/edge_measure.h  (internal)
//
// Metric lengths of the triangulation's edges: from the vertex metrics (vertex_edge_length,
// vertex_edge_longer, EdgeEnds), screened in the field at the edge's thirds (screen_length), and
// measured by 8-point quadrature once per directed edge (EdgeLengthMemo).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "amesh/generate/context.h"
#include "amesh/generate/triangulation.h"

namespace amesh::gen {

// Metric2::length(u), computed the same way (sqrt of the clamped quadratic form) but inline:
// the hot loops below call it millions of times, and across translation units it is a call.
inline double metric_length(const Metric2& m, Vec2 u) {
  return std::sqrt(std::max(0.0, m.length2(u)));
}

// Metric length of the edge (a, b) from the vertex metrics (geometric law, paper eq. 6).
inline double vertex_edge_length(const Tri& tri, Index a, Index b) {
  return edge_length_geometric(tri.xy[b] - tri.xy[a], tri.met[a], tri.met[b]);
}

// vertex_edge_length(tri, a, b) > threshold, mostly without the logarithm: that length is the
// logarithmic mean of the two end lengths, which lies between their geometric and arithmetic
// means.
inline bool vertex_edge_longer(const Tri& tri, Index a, Index b, double threshold) {
  const Vec2 e = tri.xy[b] - tri.xy[a];
  const double la = metric_length(tri.met[a], e), lb = metric_length(tri.met[b], e);
  if (la + lb <= 2 * threshold) return false;
  if (la * lb > threshold * threshold) return true;
  return edge_length_geometric(e, tri.met[a], tri.met[b]) > threshold;
}

// The end lengths of the edge (a, b) in its two vertex metrics, for several vertex_edge_longer()
// tests of one edge: longer(threshold) is vertex_edge_longer(tri, a, b, threshold), bit for bit.
struct EdgeEnds {
  EdgeEnds() = default;
  EdgeEnds(const Tri& tri, Index a, Index b)
      : e(tri.xy[b] - tri.xy[a]),
        ma(&tri.met[a]),
        mb(&tri.met[b]),
        la(metric_length(tri.met[a], e)),
        lb(metric_length(tri.met[b], e)) {}
  bool longer(double threshold) const {
    if (la + lb <= 2 * threshold) return false;
    if (la * lb > threshold * threshold) return true;
    return edge_length_geometric(e, *ma, *mb) > threshold;
  }
  Vec2 e{};
  const Metric2* ma = nullptr;
  const Metric2* mb = nullptr;
  double la = 0.0, lb = 0.0;
};

// The edge a -> a + ends.e measured at its thirds, with the vertex metrics at its ends (Simpson's
// 3/8 rule): samples a third of the edge apart, as 4-point Gauss's (0.07, 0.33, 0.67, 0.93) are
// with the ends known, at half the field evaluations (a tenth of the run on chi at 850k
// vertices). The midpoint alone, samples half the edge apart, jumped a thin circular shock in
// the stress sweep.
double screen_length(const Context& ctx, Vec2 pa, const EdgeEnds& ends, LocateHint& h);

// 8-point lengths (edge_length) of directed edges a -> b, measured from a with a's locate hint,
// remembered by (a, b): valid while no vertex moves.
class EdgeLengthMemo {
 public:
  double get(const Tri& tri, const MetricField& field, Index a, Index b);

 private:
  std::unordered_map<std::uint64_t, double> map_;
};

}  // namespace amesh::gen
