#include "amesh/metric/gradation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "amesh/metric/sym2_spectral.h"

namespace amesh {
namespace {

Status check_inputs(const Mesh& mesh, const std::vector<Metric2>& metrics,
                    const GradationOptions& opt) {
  if (!std::isfinite(opt.ratio) || !(opt.ratio > 1.0)) {
    std::ostringstream os;
    os << "gradation: ratio = " << opt.ratio << " must be finite and > 1 (e.g. 1.3)";
    return invalid_argument(os.str());
  }
  if (!std::isfinite(opt.tolerance) || !(opt.tolerance > 0.0)) {
    std::ostringstream os;
    os << "gradation: tolerance = " << opt.tolerance << " must be finite and > 0";
    return invalid_argument(os.str());
  }
  const Index nv = mesh.num_vertices();
  if (metrics.size() != mesh.xy.size()) {
    return invalid_argument("gradation: " + std::to_string(metrics.size()) + " metrics for " +
                            std::to_string(nv) + " vertices");
  }
  auto bad = [&](const char* kind, Index e, Index v) {
    return invalid_argument(std::string("gradation: ") + kind + " " + std::to_string(e) +
                            ": vertex index " + std::to_string(v) + " out of range [0, " +
                            std::to_string(nv) + ")");
  };
  for (Index t = 0; t < mesh.num_triangles(); ++t) {
    for (Index v : mesh.tri[t]) {
      if (v < 0 || v >= nv) return bad("triangle", t, v);
    }
  }
  for (Index q = 0; q < mesh.num_quads(); ++q) {
    for (Index v : mesh.quad[q]) {
      if (v < 0 || v >= nv) return bad("quad", q, v);
    }
  }
  for (Index v = 0; v < nv; ++v) {
    if (!is_finite(mesh.xy[v])) {
      return invalid_argument("gradation: vertex " + std::to_string(v) +
                              " has a non-finite coordinate");
    }
    AMESH_RETURN_IF_ERROR(metrics[v].validate("gradation: metric at vertex " + std::to_string(v)));
  }
  return {};
}

// Vertex -> vertex CSR over the unique element edges.
void edge_graph(const Mesh& mesh, std::vector<Index>& offsets, std::vector<Index>& nbrs) {
  std::vector<std::pair<Index, Index>> edges;
  edges.reserve(3 * mesh.tri.size() + 4 * mesh.quad.size());
  auto add = [&](Index a, Index b) {
    if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b));
  };
  for (const auto& t : mesh.tri) {
    add(t[0], t[1]);
    add(t[1], t[2]);
    add(t[2], t[0]);
  }
  for (const auto& q : mesh.quad) {
    for (int j = 0; j < 4; ++j) add(q[j], q[(j + 1) % 4]);
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  const Index nv = mesh.num_vertices();
  offsets.assign(nv + 1, 0);
  for (const auto& [a, b] : edges) {
    ++offsets[a + 1];
    ++offsets[b + 1];
  }
  for (Index v = 0; v < nv; ++v) offsets[v + 1] += offsets[v];
  nbrs.resize(offsets[nv]);
  std::vector<Index> fill(offsets.begin(), offsets.end() - 1);
  for (const auto& [a, b] : edges) {
    nbrs[fill[a]++] = b;
    nbrs[fill[b]++] = a;
  }
}

}  // namespace

double max_generalized_eigenvalue(const Metric2& a, const Metric2& b) {
  // In the eigenbasis (v1, v2) of b = diag(beta1, beta2): C = D^-1/2 R^T a R D^-1/2 is symmetric
  // and its largest eigenvalue is the answer. Accurate for equal or nearly equal a and b, unlike
  // the roots of det(a - mu b) (a double root there).
  const SymSpectral sb = sym_spectral(b.sym());
  if (!(sb.l2 > 0.0)) return std::numeric_limits<double>::infinity();
  const double c = std::sqrt(sb.p11);
  const double s = std::copysign(std::sqrt(sb.p22), sb.p12);
  const Vec2 v1{c, s}, v2{-s, c};
  const double a11 = a.dot(v1, v1), a12 = a.dot(v1, v2), a22 = a.dot(v2, v2);
  const Sym2 cm{a11 / sb.l1, a12 / std::sqrt(sb.l1 * sb.l2), a22 / sb.l2};
  return sym_spectral(cm).l1;
}

Expected<GradationStats> apply_gradation(const Mesh& mesh, std::vector<Metric2>& metrics,
                                         const GradationOptions& options) {
  AMESH_RETURN_IF_ERROR(check_inputs(mesh, metrics, options));
  std::vector<Index> offsets, nbrs;
  edge_graph(mesh, offsets, nbrs);
  const Index nv = mesh.num_vertices();
  const double ln_ratio = std::log(options.ratio);
  const double limit = 1.0 + options.tolerance;

  // Work-list ordered finest first (largest det M), like Dijkstra / fast marching: sizes grow
  // away from the fine regions, so most vertices are final when visited. Lazy heap: an entry
  // whose key is no longer the vertex's current det is stale and skipped.
  std::vector<double> key(nv);
  std::vector<std::pair<double, Index>> heap;
  heap.reserve(2 * static_cast<std::size_t>(nv));
  for (Index v = 0; v < nv; ++v) {
    key[v] = metrics[v].det();
    heap.emplace_back(key[v], v);
  }
  std::make_heap(heap.begin(), heap.end());
  GradationStats stats;
  const std::int64_t max_visits =
      static_cast<std::int64_t>(std::max(1, options.max_passes)) * std::max<Index>(nv, 1);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end());
    const auto [k, p] = heap.back();
    heap.pop_back();
    if (k != key[p]) continue;  // stale
    if (stats.visits >= max_visits) {
      stats.converged = false;
      break;
    }
    key[p] = -1.0;  // not queued
    ++stats.visits;
    const Metric2 mp = metrics[p];
    const Vec2 xp = mesh.xy[p];
    for (Index j = offsets[p]; j < offsets[p + 1]; ++j) {
      const Index q = nbrs[j];
      const double l = mp.length(mesh.xy[q] - xp);
      const double s = 1.0 / (1.0 + l * ln_ratio);
      const Metric2 grown{mp.m11() * s * s, mp.m12() * s * s, mp.m22() * s * s};
      if (max_generalized_eigenvalue(grown, metrics[q]) <= limit) continue;
      metrics[q] = intersect(metrics[q], grown);
      ++stats.updates;
      key[q] = metrics[q].det();
      heap.emplace_back(key[q], q);
      std::push_heap(heap.begin(), heap.end());
    }
  }
  return stats;
}

Status apply_gradation(const Mesh& mesh, std::vector<Metric2>& metrics, double ratio) {
  GradationOptions opt;
  opt.ratio = ratio;
  auto r = apply_gradation(mesh, metrics, opt);
  return r ? Status() : r.status();
}

}  // namespace amesh
