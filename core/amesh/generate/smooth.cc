#include "amesh/generate/smooth.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "amesh/generate/reconnect.h"
#include "amesh/geometry/predicates.h"

namespace amesh::gen {
namespace {

// Metric quality of triangle t with the log-mean metric of its vertices (1 = equilateral), in
// the triangle's own vertex order (so a cached value is the one a recomputation would give).
double quality(const Tri& tri, Index t) {
  const auto& v = tri.v[t];
  const Vec2 pa = tri.xy[v[0]], pb = tri.xy[v[1]], pc = tri.xy[v[2]];
  const Metric2 m = Metric2::exp((tri.lm[v[0]] + tri.lm[v[1]] + tri.lm[v[2]]) * (1.0 / 3.0));
  const double area = 0.5 * cross(pb - pa, pc - pa) * m.sqrt_det();
  const double s = m.length2(pb - pa) + m.length2(pc - pb) + m.length2(pa - pc);
  return s > 0 ? 4.0 * std::sqrt(3.0) * area / s : 0.0;
}

// Whether x and every neighbour across its ring have anisotropy below `limit`.
bool ring_below(const Tri& tri, Index x, const std::vector<Index>& ring, double limit) {
  if (!std::isfinite(limit)) return true;
  if (!(tri.met[x].anisotropy() < limit)) return false;
  for (Index t : ring) {
    const Index y = tri.v[t][next3(tri.vertex_index(t, x))];
    if (!(tri.met[y].anisotropy() < limit)) return false;
  }
  return true;
}

}  // namespace

Status smooth(Tri& tri, Context& ctx, int passes, double below_anisotropy) {
  std::vector<Index> ring;
  std::vector<double> moved_q;
  const Index nv = tri.num_vertices();
  // Quality of each triangle at its vertices' current positions (NaN: not computed yet). Only the
  // smoothed vertex moves, so a value stays valid until one of the triangle's vertices moves, and
  // then the ring's new values are the ones just computed for the move.
  std::vector<double> q(static_cast<std::size_t>(tri.num_tri_slots()),
                        std::numeric_limits<double>::quiet_NaN());
  for (int pass = 0; pass < passes; ++pass) {
    for (Index x = 0; x < nv; ++x) {
      if (tri.vflag[x] & (kVBoundary | kVCorner | kVBox)) continue;
      if (ctx.cancelled(1024)) return cancelled("cancelled while smoothing");
      ring.clear();
      tri.ring(x, ring);
      if (ring.size() < 3) continue;
      if (!ring_below(tri, x, ring, below_anisotropy)) continue;
      // Ideal position seen from each neighbour: at unit metric length along the current edge.
      Vec2 target{0, 0};
      double wsum = 0;
      double qmin_old = 1e300;
      for (Index t : ring) {
        const int i = tri.vertex_index(t, x);
        const Index y = tri.v[t][next3(i)];
        const Vec2 e = tri.xy[x] - tri.xy[y];
        const double l = edge_length_geometric(e, tri.met[x], tri.met[y]);
        if (l > 0) {
          target += tri.xy[y] + e * (1.0 / l);
          wsum += 1.0;
        }
        if (std::isnan(q[t])) q[t] = quality(tri, t);
        qmin_old = std::min(qmin_old, q[t]);
      }
      if (wsum == 0) continue;
      const Vec2 old = tri.xy[x];
      const Vec2 p = old + (target * (1.0 / wsum) - old) * 0.5;
      // Valid and not worse?
      bool ok = true;
      for (Index t : ring) {
        const int i = tri.vertex_index(t, x);
        const Index y = tri.v[t][next3(i)], z = tri.v[t][prev3(i)];
        if (geometry::orient2d(p, tri.xy[y], tri.xy[z]) <= 0) {
          ok = false;
          break;
        }
      }
      if (!ok) continue;
      LocateHint h = tri.hint[x];
      float rate = 0;
      const Metric2 mp = ctx.vertex_metric(p, ctx.raw_metric(p, h), h, &rate);
      const Metric2 mold = tri.met[x];
      const Sym2 lold = tri.lm[x];
      tri.xy[x] = p;
      tri.met[x] = mp;
      tri.lm[x] = mp.log();
      double qmin_new = 1e300;
      moved_q.clear();
      for (Index t : ring) {
        moved_q.push_back(quality(tri, t));
        qmin_new = std::min(qmin_new, moved_q.back());
      }
      if (qmin_new < qmin_old) {
        tri.xy[x] = old;
        tri.met[x] = mold;
        tri.lm[x] = lold;
      } else {
        tri.hint[x] = h;
        tri.set_bend(x, rate);
        for (std::size_t k = 0; k < ring.size(); ++k) q[ring[k]] = moved_q[k];
      }
    }
  }
  return {};
}

}  // namespace amesh::gen
