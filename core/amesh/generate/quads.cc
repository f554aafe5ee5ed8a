#include "amesh/generate/quads.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "amesh/generate/triangulation.h"
#include "amesh/geometry/predicates.h"

namespace amesh::gen {

void merge_quads(const Tri& tri, Mesh& mesh, double max_deviation_deg) {
  // Map live tri slots to mesh triangle indices (the driver keeps their order).
  const Index ns = tri.num_tri_slots();
  std::vector<Index> slot2m(ns, kNone);
  Index k = 0;
  for (Index t = 0; t < ns; ++t)
    if (tri.alive[t]) slot2m[t] = k++;
  if (k != mesh.num_triangles()) return;

  struct Pair {
    double score;
    Index t, u;
    std::array<Index, 4> q;
  };
  std::vector<Pair> pairs;
  const double max_dev = max_deviation_deg * std::numbers::pi / 180.0;
  // Every interior edge is a candidate (not only the longest of both triangles: in the
  // near-isotropic parts the triangles are not right-angled, and chi's quads covered 61% of the
  // area that way, 74% with every edge); the corner angles in the metric decide.
  for (Index t = 0; t < ns; ++t) {
    if (!tri.alive[t]) continue;
    for (int jl = 0; jl < 3; ++jl) {
      const Index u = tri.nbr[t][jl];
      if (u == kNone || u < t || tri.constrained(t, jl)) continue;
      const int ku = tri.nbr_index(u, t);
      const Index a = tri.v[t][jl], b = tri.v[t][next3(jl)], c = tri.v[t][prev3(jl)];
      const Index d = tri.v[u][ku];
      const std::array<Index, 4> q{a, b, d, c};  // counter-clockwise
      const Metric2 m = Metric2::exp((tri.lm[a] + tri.lm[b] + tri.lm[c] + tri.lm[d]) * 0.25);
      double worst = 0;
      bool convex = true;
      for (int i = 0; i < 4; ++i) {
        const Vec2 p = tri.xy[q[i]], prev = tri.xy[q[(i + 3) % 4]], next = tri.xy[q[(i + 1) % 4]];
        if (geometry::orient2d(prev, p, next) <= 0) {
          convex = false;
          break;
        }
        const double ang = std::acos(m.cos_angle(next - p, prev - p));
        worst = std::max(worst, std::abs(ang - std::numbers::pi / 2));
      }
      if (!convex || worst > max_dev) continue;
      pairs.push_back({worst, t, u, q});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const Pair& x, const Pair& y) { return x.score < y.score; });
  std::vector<char> taken(mesh.tri.size(), 0);
  std::vector<std::array<Index, 4>> quads;
  for (const Pair& p : pairs) {
    const Index mt = slot2m[p.t], mu = slot2m[p.u];
    if (taken[mt] || taken[mu]) continue;
    taken[mt] = taken[mu] = 1;
    quads.push_back(p.q);
  }
  std::vector<std::array<Index, 3>> tris;
  tris.reserve(mesh.tri.size() - 2 * quads.size());
  for (std::size_t i = 0; i < mesh.tri.size(); ++i)
    if (!taken[i]) tris.push_back(mesh.tri[i]);
  mesh.tri.swap(tris);
  mesh.tri_ref.clear();
  mesh.quad = std::move(quads);
  mesh.quad_ref.clear();
}

}  // namespace amesh::gen
