// File: amesh/transfer/supermesh.cc
//
// The geometry of the transfer: triangulated copies of the meshes, triangle-triangle clipping
// and exact polygon integrals of products of linear functions (transfer_internal.h).
#include <cmath>
#include <string>

#include "amesh/geometry/predicates.h"
#include "amesh/transfer/transfer_internal.h"

namespace amesh::transfer_internal {
namespace {

using geometry::orient2d;

std::string where(std::string_view what, const char* kind, std::size_t i) {
  return std::string(what) + ": " + kind + " " + std::to_string(i);
}

// orient2d with Shewchuk's static filter in front (the exact predicate only when the double
// determinant is too close to zero to trust its sign).
inline int orient(Vec2 a, Vec2 b, Vec2 c) {
  const double l = (a.x - c.x) * (b.y - c.y), r = (a.y - c.y) * (b.x - c.x);
  const double det = l - r;
  if (std::abs(det) > 3.3306690738754716e-16 * (std::abs(l) + std::abs(r))) return det > 0 ? 1 : -1;
  return orient2d(a, b, c);
}

bool positive(const Mesh& m, Index a, Index b, Index c) {
  return orient2d(m.xy[a], m.xy[b], m.xy[c]) > 0;
}

}  // namespace

Expected<Mesh> triangulated(const Mesh& mesh, std::string_view what, bool need_elements) {
  Mesh t;
  t.xy = mesh.xy;
  const Index nv = mesh.num_vertices();
  for (std::size_t v = 0; v < t.xy.size(); ++v)
    if (!is_finite(t.xy[v]))
      return invalid_argument(where(what, "vertex", v) + " has a non-finite coordinate");
  auto in_range = [nv](Index i) { return i >= 0 && i < nv; };
  t.tri.reserve(mesh.tri.size() + 2 * mesh.quad.size());
  for (std::size_t k = 0; k < mesh.tri.size(); ++k) {
    const auto& v = mesh.tri[k];
    for (Index i : v)
      if (!in_range(i))
        return invalid_argument(where(what, "triangle", k) + ": vertex index " + std::to_string(i) +
                                " out of range [0, " + std::to_string(nv) + ")");
    if (!positive(t, v[0], v[1], v[2]))
      return invalid_argument(where(what, "triangle", k) +
                              " is not counter-clockwise (signed area <= 0)");
    t.tri.push_back(v);
  }
  for (std::size_t k = 0; k < mesh.quad.size(); ++k) {
    const auto& q = mesh.quad[k];
    for (Index i : q)
      if (!in_range(i))
        return invalid_argument(where(what, "quad", k) + ": vertex index " + std::to_string(i) +
                                " out of range [0, " + std::to_string(nv) + ")");
    if (positive(t, q[0], q[1], q[2]) && positive(t, q[0], q[2], q[3])) {
      t.tri.push_back({q[0], q[1], q[2]});
      t.tri.push_back({q[0], q[2], q[3]});
    } else if (positive(t, q[1], q[2], q[3]) && positive(t, q[1], q[3], q[0])) {
      t.tri.push_back({q[1], q[2], q[3]});
      t.tri.push_back({q[1], q[3], q[0]});
    } else {
      return invalid_argument(where(what, "quad", k) +
                              " is not counter-clockwise (no positive split into triangles)");
    }
  }
  if (need_elements && t.tri.empty())
    return invalid_argument(std::string(what) + ": the mesh has no triangles or quads");
  if (!t.tri.empty()) {
    const Status st = build_adjacency(t);
    if (!st.ok()) return st.with_context(std::string(what));
  }
  return t;
}

int clip_triangles(const std::array<Vec2, 3>& k, const std::array<Vec2, 3>& t, Vec2* out) {
  // Disjoint bounding boxes: nothing to clip.
  for (int d = 0; d < 2; ++d) {
    auto c = [d](Vec2 p) { return d == 0 ? p.x : p.y; };
    const double klo = std::fmin(c(k[0]), std::fmin(c(k[1]), c(k[2])));
    const double khi = std::fmax(c(k[0]), std::fmax(c(k[1]), c(k[2])));
    const double tlo = std::fmin(c(t[0]), std::fmin(c(t[1]), c(t[2])));
    const double thi = std::fmax(c(t[0]), std::fmax(c(t[1]), c(t[2])));
    if (khi <= tlo || thi <= klo) return 0;
  }
  Vec2 buf[2][kMaxClip];
  int n = 3;
  for (int i = 0; i < 3; ++i) buf[0][i] = k[i];
  int cur = 0;
  for (int e = 0; e < 3 && n > 0; ++e) {
    const Vec2 a = t[e], b = t[(e + 1) % 3];
    const Vec2* in = buf[cur];
    Vec2* o = buf[1 - cur];
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const Vec2 p = in[i], q = in[(i + 1) % n];
      const int sp = orient(a, b, p), sq = orient(a, b, q);
      if (sp >= 0 && m < kMaxClip) o[m++] = p;
      if ((sp > 0 && sq < 0) || (sp < 0 && sq > 0)) {
        // The crossing of pq with the line ab (plain doubles; t clamped to the segment).
        const double fp = cross(b - a, p - a), fq = cross(b - a, q - a);
        const double den = fp - fq;
        double s = den != 0.0 ? fp / den : 0.5;
        s = std::fmin(1.0, std::fmax(0.0, s));
        if (m < kMaxClip) o[m++] = p + s * (q - p);
      }
    }
    n = m;
    cur = 1 - cur;
  }
  if (n < 3) return 0;
  const double area = polygon_area(buf[cur], n);
  if (!(area > 0.0)) return 0;
  for (int i = 0; i < n; ++i) out[i] = buf[cur][i];
  return n;
}

double polygon_area(const Vec2* p, int n) {
  if (n < 3) return 0.0;
  double s = 0.0;
  for (int i = 1; i + 1 < n; ++i) s += cross(p[i] - p[0], p[i + 1] - p[0]);
  return 0.5 * s;
}

std::array<double, 3> barycentric(const std::array<Vec2, 3>& tri, Vec2 p) {
  const Vec2 a = tri[0], b = tri[1], c = tri[2];
  const double d = cross(b - a, c - a);
  const double l0 = cross(b - p, c - p) / d;
  const double l1 = cross(c - p, a - p) / d;
  return {l0, l1, 1.0 - l0 - l1};
}

double add_product_integrals(const Vec2* p, int n, const std::array<Vec2, 3>& k,
                             const std::array<Vec2, 3>& t,
                             std::array<std::array<double, 3>, 3>& out) {
  if (n < 3) return 0.0;
  std::array<double, 3> f[kMaxClip], g[kMaxClip];
  for (int a = 0; a < n; ++a) {
    f[a] = barycentric(k, p[a]);
    g[a] = barycentric(t, p[a]);
  }
  double total = 0.0;
  for (int s = 1; s + 1 < n; ++s) {
    const int q[3] = {0, s, s + 1};
    const double area = 0.5 * cross(p[s] - p[0], p[s + 1] - p[0]);
    total += area;
    const double w = area / 12.0;
    for (int i = 0; i < 3; ++i) {
      const double fs = f[q[0]][i] + f[q[1]][i] + f[q[2]][i];
      for (int j = 0; j < 3; ++j) {
        const double gs = g[q[0]][j] + g[q[1]][j] + g[q[2]][j];
        const double fg =
            f[q[0]][i] * g[q[0]][j] + f[q[1]][i] * g[q[1]][j] + f[q[2]][i] * g[q[2]][j];
        out[i][j] += w * (fg + fs * gs);
      }
    }
  }
  return total;
}

}  // namespace amesh::transfer_internal
