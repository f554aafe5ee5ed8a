#include "amesh/generate/triangulation.h"

#include <algorithm>

#include "amesh/common/huge_pages.h"
#include "amesh/geometry/predicates.h"

namespace amesh::gen {

void Tri::reserve(std::size_t vertices, std::size_t triangles) {
  xy.reserve(vertices);
  met.reserve(vertices);
  lm.reserve(vertices);
  hint.reserve(vertices);
  vflag.reserve(vertices);
  vt.reserve(vertices);
  v.reserve(triangles);
  nbr.reserve(triangles);
  ref.reserve(triangles);
  alive.reserve(triangles);
  advise_huge_pages(xy);
  advise_huge_pages(met);
  advise_huge_pages(lm);
  advise_huge_pages(hint);
  advise_huge_pages(vflag);
  advise_huge_pages(vt);
  advise_huge_pages(v);
  advise_huge_pages(nbr);
  advise_huge_pages(ref);
  advise_huge_pages(alive);
}

Index Tri::add_vertex(Vec2 p, const Metric2& m, LocateHint h, std::uint8_t flags) {
  xy.push_back(p);
  met.push_back(m);
  lm.push_back(m.log());
  hint.push_back(h);
  vflag.push_back(flags);
  vt.push_back(kNone);
  return static_cast<Index>(xy.size() - 1);
}

Index Tri::add_triangle(Index a, Index b, Index c) {
  v.push_back({a, b, c});
  nbr.push_back({kNone, kNone, kNone});
  ref.push_back({-1, -1, -1});
  alive.push_back(1);
  const Index t = static_cast<Index>(v.size() - 1);
  vt[a] = vt[b] = vt[c] = t;
  return t;
}

void Tri::kill_triangle(Index t) { alive[t] = 0; }

void Tri::relink(Index t, Index x, Index y, Index with) {
  if (t == kNone) return;
  const int j = edge_index(t, x, y);
  if (j >= 0) nbr[t][j] = with;
}

void Tri::split_triangle(Index t, Index p, std::array<Index, 3>& out) {
  const Index a = v[t][0], b = v[t][1], c = v[t][2];
  const Index na = nbr[t][0], nb = nbr[t][1], nc = nbr[t][2];
  const std::int32_t ra = ref[t][0], rb = ref[t][1], rc = ref[t][2];
  const Index t0 = t;
  const Index t1 = add_triangle(b, c, p);
  const Index t2 = add_triangle(c, a, p);
  v[t0] = {a, b, p};
  nbr[t0] = {t1, t2, nc};
  ref[t0] = {-1, -1, rc};
  nbr[t1] = {t2, t0, na};
  ref[t1] = {-1, -1, ra};
  nbr[t2] = {t0, t1, nb};
  ref[t2] = {-1, -1, rb};
  relink(na, b, c, t1);
  relink(nb, c, a, t2);
  vt[a] = t0;
  vt[b] = t0;
  vt[p] = t0;
  vt[c] = t1;
  out = {t0, t1, t2};
}

void Tri::split_edge(Index t, int j, Index p, std::array<Index, 4>& out, int* n) {
  const Index a = v[t][j], b = v[t][next3(j)], c = v[t][prev3(j)];
  const Index n_ca = nbr[t][next3(j)], n_ab = nbr[t][prev3(j)];
  const std::int32_t r_ca = ref[t][next3(j)], r_ab = ref[t][prev3(j)], r_bc = ref[t][j];
  const Index u = nbr[t][j];
  // t0 = (a, b, p), t1 = (a, p, c)
  const Index t0 = t;
  const Index t1 = add_triangle(a, p, c);
  v[t0] = {a, b, p};
  if (u == kNone) {
    nbr[t0] = {kNone, t1, n_ab};
    ref[t0] = {r_bc, -1, r_ab};
    nbr[t1] = {kNone, n_ca, t0};
    ref[t1] = {r_bc, r_ca, -1};
    relink(n_ca, c, a, t1);
    vt[a] = t0;
    vt[b] = t0;
    vt[p] = t0;
    vt[c] = t1;
    out = {t0, t1, kNone, kNone};
    *n = 2;
    return;
  }
  const int k = nbr_index(u, t);
  const Index d = v[u][k];
  // u = (d, c, b): edges opposite c is (b, d), opposite b is (d, c)
  const int kc = vertex_index(u, c), kb = vertex_index(u, b);
  const Index n_bd = nbr[u][kc], n_dc = nbr[u][kb];
  const std::int32_t r_bd = ref[u][kc], r_dc = ref[u][kb];
  // u0 = (d, c, p), u1 = (d, p, b)
  const Index u0 = u;
  const Index u1 = add_triangle(d, p, b);
  v[u0] = {d, c, p};
  nbr[t0] = {u1, t1, n_ab};
  ref[t0] = {r_bc, -1, r_ab};
  nbr[t1] = {u0, n_ca, t0};
  ref[t1] = {r_bc, r_ca, -1};
  nbr[u0] = {t1, u1, n_dc};
  ref[u0] = {r_bc, -1, r_dc};
  nbr[u1] = {t0, n_bd, u0};
  ref[u1] = {r_bc, r_bd, -1};
  relink(n_ca, c, a, t1);
  relink(n_bd, b, d, u1);
  vt[a] = t0;
  vt[b] = t0;
  vt[p] = t0;
  vt[c] = t1;
  vt[d] = u0;
  out = {t0, t1, u0, u1};
  *n = 4;
}

void Tri::split_at(const WalkResult& w, Index x, std::vector<std::pair<Index, int>>& stack) {
  if (w.kind == WalkResult::kInside) {
    std::array<Index, 3> out;
    split_triangle(w.tri, x, out);
    for (Index t : out) stack.push_back({t, 2});
  } else {
    std::array<Index, 4> out;
    int n = 0;
    split_edge(w.tri, w.local, x, out, &n);
    for (int k = 0; k < n; ++k) stack.push_back({out[k], vertex_index(out[k], x)});
  }
}

bool Tri::flippable(Index t, int j) const {
  const Index u = nbr[t][j];
  if (u == kNone || ref[t][j] >= 0) return false;
  const Index a = v[t][j], b = v[t][next3(j)], c = v[t][prev3(j)];
  const int k = nbr_index(u, t);
  if (k < 0) return false;
  const Index d = v[u][k];
  return geometry::orient2d(xy[a], xy[b], xy[d]) > 0 && geometry::orient2d(xy[d], xy[c], xy[a]) > 0;
}

void Tri::flip(Index t, int j) {
  const Index u = nbr[t][j];
  const Index a = v[t][j], b = v[t][next3(j)], c = v[t][prev3(j)];
  const Index n_ca = nbr[t][next3(j)], n_ab = nbr[t][prev3(j)];
  const std::int32_t r_ca = ref[t][next3(j)], r_ab = ref[t][prev3(j)];
  const int k = nbr_index(u, t);
  const Index d = v[u][k];
  const int kc = vertex_index(u, c), kb = vertex_index(u, b);
  const Index n_bd = nbr[u][kc], n_dc = nbr[u][kb];
  const std::int32_t r_bd = ref[u][kc], r_dc = ref[u][kb];
  // t' = (a, b, d): opp a (b,d) -> n_bd; opp b (d,a) -> u; opp d (a,b) -> n_ab
  v[t] = {a, b, d};
  nbr[t] = {n_bd, u, n_ab};
  ref[t] = {r_bd, -1, r_ab};
  // u' = (d, c, a): opp d (c,a) -> n_ca; opp c (a,d) -> t; opp a (d,c) -> n_dc
  v[u] = {d, c, a};
  nbr[u] = {n_ca, t, n_dc};
  ref[u] = {r_ca, -1, r_dc};
  relink(n_bd, b, d, t);
  relink(n_ca, c, a, u);
  vt[a] = t;
  vt[b] = t;
  vt[d] = t;
  vt[c] = u;
}

WalkResult Tri::walk(Index start, Vec2 p, int max_steps, bool go_around) const {
  WalkResult r;
  Index t = start;
  Index prev = kNone;
  unsigned rot = 0;
  for (int step = 0; step < max_steps; ++step) {
    const auto& tv = v[t];
    int zeros = 0;
    int zj[3];
    bool moved = false;
    const int off = static_cast<int>(rot++ % 3);  // rotating start: no cycles on degenerate input
    int blocked = -1;
    for (int s = 0; s < 3; ++s) {
      const int j = (s + off) % 3;
      // p is strictly in front of the edge just crossed (it was strictly behind it from the
      // other side), so that edge needs no test.
      if (prev != kNone && nbr[t][j] == prev) continue;
      const int o = geometry::orient2d(xy[tv[next3(j)]], xy[tv[prev3(j)]], p);
      if (o < 0) {
        if (nbr[t][j] == kNone || ref[t][j] >= 0) {
          if (go_around) {  // another edge p is beyond may lead on
            if (blocked < 0) blocked = j;
            continue;
          }
          r.kind = WalkResult::kBlocked;
          r.tri = t;
          r.local = j;
          return r;
        }
        prev = t;
        t = nbr[t][j];
        moved = true;
        break;
      }
      if (o == 0) zj[zeros++] = j;
    }
    if (moved) continue;
    r.tri = t;
    if (blocked >= 0) {
      r.kind = WalkResult::kBlocked;
      r.local = blocked;
      return r;
    }
    if (zeros == 0) {
      r.kind = WalkResult::kInside;
    } else if (zeros == 1) {
      r.kind = WalkResult::kOnEdge;
      r.local = zj[0];
    } else {
      // On the vertex shared by the two zero edges: the one that is neither.
      r.kind = WalkResult::kOnVertex;
      r.local = 3 - zj[0] - zj[1];
    }
    return r;
  }
  r.kind = WalkResult::kFailed;
  r.tri = t;
  return r;
}

void Tri::ring(Index x, std::vector<Index>& out) const {
  const Index t0 = vt[x];
  if (t0 == kNone) return;
  // Appends the triangles counter-clockwise from `from`; true when the fan closed back on it.
  const auto collect = [&](Index from) {
    Index t = from;
    for (int guard = 0; guard < 1 << 16; ++guard) {
      out.push_back(t);
      const int i = vertex_index(t, x);
      // counter-clockwise neighbour: across edge (v[prev], x), which is edge next3(i)
      const Index n = nbr[t][next3(i)];
      if (n == from) return true;
      if (n == kNone) return false;
      t = n;
    }
    return false;
  };
  // A closed fan (an interior vertex) is the ring from t0.
  const std::size_t first = out.size();
  if (collect(t0)) return;
  // An open fan: from its clockwise end, counter-clockwise to the other.
  out.resize(first);
  Index t = t0, start = t0;
  for (int guard = 0; guard < 1 << 16; ++guard) {
    const int i = vertex_index(t, x);
    // clockwise neighbour around x: across the edge (x, v[next]) which is edge prev3(i)
    const Index n = nbr[t][prev3(i)];
    if (n == kNone) {
      start = t;
      break;
    }
    if (n == t0) break;
    t = n;
  }
  collect(start);
}

bool Tri::remove_vertex(Index x, std::vector<Index>& changed) {
  std::vector<Index> r;
  // Each flip takes one edge from x (the quad's new diagonal joins two of its neighbours): the
  // star shrinks to three triangles in degree - 3 flips. While more than three are left, the
  // link polygon (star-shaped from x) has an ear that x does not lie in nor on; the segment from
  // x to that ear's tip enters the ear through its chord, so that edge's quad is strictly
  // convex. Only x on a chord can block every ear (seen with four triangles left, x on a
  // diagonal of its link: 1 of 8k scaffold vertices at 303k mesh vertices).
  for (int guard = 0; guard < 1 << 16; ++guard) {
    r.clear();
    ring(x, r);
    if (r.size() < 3) return false;
    for (Index t : r) {
      const int i = vertex_index(t, x);
      if (nbr[t][next3(i)] == kNone || constrained(t, next3(i)) || constrained(t, prev3(i)))
        return false;  // on the hull or a constrained edge
    }
    if (r.size() == 3) break;
    bool flipped = false;
    for (Index t : r) {
      const int j = prev3(vertex_index(t, x));  // the edge (x, v[next3(i)])
      if (!flippable(t, j)) continue;
      const Index u = nbr[t][j];
      flip(t, j);
      changed.push_back(t);
      changed.push_back(u);
      flipped = true;
      break;
    }
    if (!flipped) {
      if (r.size() == 4) return merge_star4(x, r, changed);  // x on a diagonal of its link
      return false;
    }
  }
  if (r.size() != 3) return false;
  // Three triangles (x, p, q), ... around x: the first becomes (c, p, q), taking the outer
  // edges of the other two.
  const Index t0 = r[0];
  const int i0 = vertex_index(t0, x);
  const Index p = v[t0][next3(i0)], q = v[t0][prev3(i0)];
  Index c = kNone;
  for (int k = 1; k < 3; ++k)
    for (Index y : v[r[k]])
      if (y != x && y != p && y != q) c = y;
  if (c == kNone) return false;
  v[t0][i0] = c;
  for (int k = 1; k < 3; ++k) {
    const Index t = r[k];
    const int i = vertex_index(t, x);
    const Index e0 = v[t][next3(i)], e1 = v[t][prev3(i)];  // its outer edge
    // In t0 = (c, p, q) at (i0, i0 + 1, i0 + 2): edge next3(i0) is (q, c), prev3(i0) is (c, p).
    const int j = (e0 == q || e1 == q) ? next3(i0) : prev3(i0);
    nbr[t0][j] = nbr[t][i];
    ref[t0][j] = ref[t][i];
    relink(nbr[t][i], e0, e1, t0);
    kill_triangle(t);
  }
  vt[p] = vt[q] = vt[c] = t0;
  vt[x] = kNone;
  vflag[x] = static_cast<std::uint8_t>(vflag[x] | kVBox);
  changed.push_back(t0);
  return true;
}

bool Tri::merge_star4(Index x, const std::vector<Index>& r, std::vector<Index>& changed) {
  // The link y0..y3 (counter-clockwise; y_k, y_k+1 are the outer edge of r[k]) and, per outer
  // edge, the triangle across it and its ref.
  std::array<Index, 4> y, across;
  std::array<std::int32_t, 4> oref;
  for (int k = 0; k < 4; ++k) {
    const Index t = r[static_cast<std::size_t>(k)];
    const int i = vertex_index(t, x);
    y[k] = v[t][next3(i)];
    across[k] = nbr[t][i];
    oref[k] = ref[t][i];
  }
  for (int k = 0; k < 4; ++k) {
    const Index a = y[k], b = y[(k + 1) % 4], c = y[(k + 2) % 4], d = y[(k + 3) % 4];
    if (geometry::orient2d(xy[a], xy[b], xy[c]) <= 0 ||
        geometry::orient2d(xy[a], xy[c], xy[d]) <= 0)
      continue;
    for (Index t : r) kill_triangle(t);
    const Index ta = add_triangle(a, b, c), tb = add_triangle(a, c, d);
    // ta = (a, b, c): opposite a (b, c) is outer edge k + 1, opposite b (c, a) is tb, opposite c
    // (a, b) is outer edge k. tb = (a, c, d): opposite a (c, d) is outer k + 2, opposite c (d, a)
    // is outer k + 3, opposite d (a, c) is ta.
    const auto outer = [&](Index t, int j, int k_out, Index e0, Index e1) {
      nbr[t][j] = across[k_out];
      ref[t][j] = oref[k_out];
      relink(across[k_out], e0, e1, t);
    };
    outer(ta, 0, (k + 1) % 4, b, c);
    nbr[ta][1] = tb;
    outer(ta, 2, k, a, b);
    outer(tb, 0, (k + 2) % 4, c, d);
    outer(tb, 1, (k + 3) % 4, d, a);
    nbr[tb][2] = ta;
    vt[a] = vt[c] = ta;
    vt[b] = ta;
    vt[d] = tb;
    vt[x] = kNone;
    vflag[x] = static_cast<std::uint8_t>(vflag[x] | kVBox);
    changed.push_back(ta);
    changed.push_back(tb);
    return true;
  }
  return false;
}

void Tri::compact() {
  const Index nv = num_vertices();
  std::vector<Index> vmap(nv, kNone);
  Index nvn = 0;
  for (Index i = 0; i < nv; ++i) {
    if (!(vflag[i] & kVBox)) vmap[i] = nvn++;
  }
  const Index nt = num_tri_slots();
  std::vector<Index> tmap(nt, kNone);
  Index ntn = 0;
  for (Index t = 0; t < nt; ++t) {
    if (alive[t]) tmap[t] = ntn++;
  }
  // In place (the maps are increasing: each element moves down or stays), so that a large mesh
  // is not copied into freshly allocated arrays (their page faults were 1% of a 1M-vertex run).
  auto shrink = [](auto& vec, const std::vector<Index>& map, Index n) {
    std::size_t w = 0;
    for (std::size_t i = 0; i < map.size(); ++i)
      if (map[i] != kNone) vec[w++] = vec[i];
    vec.resize(static_cast<std::size_t>(n));
  };
  shrink(xy, vmap, nvn);
  shrink(met, vmap, nvn);
  shrink(lm, vmap, nvn);
  shrink(hint, vmap, nvn);
  shrink(vflag, vmap, nvn);
  if (!bend.empty()) {
    bend.resize(static_cast<std::size_t>(nv), 0.0f);
    shrink(bend, vmap, nvn);
  }
  shrink(v, tmap, ntn);
  shrink(nbr, tmap, ntn);
  shrink(ref, tmap, ntn);
  alive.assign(ntn, 1);
  for (auto& tv : v)
    for (auto& x : tv) x = vmap[x];
  for (auto& tn : nbr)
    for (auto& x : tn) x = (x == kNone) ? kNone : tmap[x];
  vt.assign(nvn, kNone);
  for (Index t = 0; t < ntn; ++t)
    for (Index x : v[t]) vt[x] = t;
}

Index triangle_with_edge(const Tri& tri, Index a, Index b, std::vector<Index>& ring) {
  ring.clear();
  tri.ring(a, ring);
  for (Index r : ring)
    if (tri.edge_index(r, a, b) >= 0) return r;
  return kNone;
}

std::string check_tri(const Tri& tri) {
  for (Index t = 0; t < tri.num_tri_slots(); ++t) {
    if (!tri.alive[t]) continue;
    const auto& v = tri.v[t];
    if (geometry::orient2d(tri.xy[v[0]], tri.xy[v[1]], tri.xy[v[2]]) <= 0)
      return "triangle " + std::to_string(t) + " not positive";
    for (int j = 0; j < 3; ++j) {
      const Index u = tri.nbr[t][j];
      if (u == kNone) continue;
      if (!tri.alive[u]) return "triangle " + std::to_string(t) + " has dead neighbour";
      const int k = tri.nbr_index(u, t);
      if (k < 0) return "asymmetric neighbours " + std::to_string(t) + " " + std::to_string(u);
      if (tri.edge_index(u, v[next3(j)], v[prev3(j)]) != k)
        return "neighbour edge mismatch " + std::to_string(t) + " " + std::to_string(u);
      if (tri.ref[u][k] != tri.ref[t][j]) return "ref mismatch " + std::to_string(t);
    }
  }
  for (Index x = 0; x < tri.num_vertices(); ++x) {
    const Index t = tri.vt[x];
    if (t == kNone) continue;
    if (!tri.alive[t] || tri.vertex_index(t, x) < 0)
      return "vt wrong at vertex " + std::to_string(x);
  }
  return "";
}

}  // namespace amesh::gen
