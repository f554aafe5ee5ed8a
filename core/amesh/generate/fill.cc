#include "amesh/generate/fill.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "amesh/common/huge_pages.h"
#include "amesh/generate/edge_measure.h"
#include "amesh/generate/inserter.h"
#include "amesh/generate/keyset.h"
#include "amesh/generate/placement.h"
#include "amesh/generate/repair.h"

namespace amesh::gen {
namespace {

// The fill's check of a triangle's centroid metric (once per triangle): a hidden fine spot when
// an edge is longer there than kFillSplit and kHidden times its length by the vertex metrics;
// a hole in the point set when every edge is longer there than kHoleEdge and the centroid is
// at least kHole from each vertex.
constexpr double kHidden = 1.2;
constexpr double kHoleEdge = 1.3;
constexpr double kHole = 0.8;

}  // namespace

Status fill_long_edges(Tri& tri, Context& ctx, AdvanceStats& stats, std::vector<Index>* inserted,
                       bool measure_hidden, KeySet* measured, Index since,
                       std::vector<std::uint64_t>* checked) {
  Inserter ins(tri, ctx, stats);
  struct Long {
    double len;
    Index a, b;
  };
  std::vector<Long> longs;
  std::vector<Index> ring;
  // After the first pass only the triangles near the vertices just inserted (their rings and
  // the neighbours of those, where the insertion's flips land) can have changed: the other long
  // edges were tried and refused, and would be again. Keeps the fill linear in the mesh size.
  std::vector<Index> fresh, cand;
  std::vector<char> in_cand;
  struct Centre {
    double len;
    Vec2 p;
    Index near;  // a vertex of its triangle
  };
  std::vector<Centre> centres;
  // Each triangle's centroid once across calls: the key of its vertex set is kept per triangle
  // slot in *checked. (A triangle flipped away and back may come back in another slot and is
  // then checked again, with the same outcome: its centroid was refused before, and the mesh
  // around it only gained vertices since.) The keys of every triangle in a set, as before, sent
  // each of the first scan's insertions to a random line of a table of 16M slots at 1M
  // vertices: a tenth of the run.
  if (checked && measure_hidden) {
    if (checked->empty()) {
      checked->reserve(tri.v.capacity());
      advise_huge_pages(*checked);
    }
    checked->resize(static_cast<std::size_t>(tri.num_tri_slots()), 0);
  }
  const auto centre_unchecked = [&](Index t) {
    if (!checked) return true;
    std::array<Index, 3> sv = tri.v[t];
    std::sort(sv.begin(), sv.end());
    std::uint64_t key = static_cast<std::uint32_t>(sv[0]);
    key = key * 0x9e3779b97f4a7c15ULL + static_cast<std::uint32_t>(sv[1]);
    key = key * 0x9e3779b97f4a7c15ULL + static_cast<std::uint32_t>(sv[2]);
    key |= std::uint64_t{1} << 63;  // never 0, the empty slot
    std::uint64_t& c = (*checked)[static_cast<std::size_t>(t)];
    if (c == key) return false;
    c = key;
    return true;
  };
  // The first full scan adds at most one key per interior edge (up to 1.5 per triangle) to
  // `measured`, and marks those it screens.
  if (measured && since == 0 && measure_hidden)
    measured->reserve(measured->size() + 3 * static_cast<std::size_t>(tri.num_tri_slots()) / 2);
  if (since > 0) {  // the first pass too is confined to what changed since the earlier scan
    for (Index x = since; x < tri.num_vertices(); ++x) fresh.push_back(x);
  }
  for (int pass = 0; pass < 32; ++pass) {
    longs.clear();
    const bool partial = pass > 0 || since > 0;
    if (partial) {
      for (Index t : cand) in_cand[static_cast<std::size_t>(t)] = 0;  // only what was set
      in_cand.resize(static_cast<std::size_t>(tri.num_tri_slots()), 0);
      cand.clear();
      const auto add = [&](Index t) {
        if (t != kNone && tri.alive[t] && !in_cand[static_cast<std::size_t>(t)]) {
          in_cand[static_cast<std::size_t>(t)] = 1;
          cand.push_back(t);
        }
      };
      for (Index x : fresh) {
        ring.clear();
        tri.ring(x, ring);
        for (Index t : ring) {
          add(t);
          for (Index u : tri.nbr[t]) add(u);
        }
      }
      std::sort(cand.begin(), cand.end());  // the full pass's order
    }
    fresh.clear();
    centres.clear();
    const Index n_scan = partial ? static_cast<Index>(cand.size()) : tri.num_tri_slots();
    for (Index it = 0; it < n_scan; ++it) {
      const Index t = partial ? cand[static_cast<std::size_t>(it)] : it;
      if (ctx.cancelled(4096)) return cancelled("cancelled while filling");
      if (!tri.alive[t]) continue;
      if (measure_hidden && pass == 0 && centre_unchecked(t)) {
        // A fine zone inside the triangle that its edges' quadrature misses (a spot smaller
        // than the coarse size between the edges): the metric at the centroid makes the
        // triangle long where the vertex metrics do not. The centroid is then a seed in it.
        const auto& v = tri.v[t];
        const Vec2 c = (tri.xy[v[0]] + tri.xy[v[1]] + tri.xy[v[2]]) * (1.0 / 3.0);
        LocateHint h = tri.hint[v[0]];
        const Context::BendScope bend(
            ctx, std::max({tri.bend_at(v[0]), tri.bend_at(v[1]), tri.bend_at(v[2])}));
        const Metric2 mc = ctx.metric(c, h);
        double worst = 0, shortest = INFINITY, nearest = INFINITY;
        for (int j = 0; j < 3; ++j) {
          const Index a = v[next3(j)], b = v[prev3(j)];
          const double lc = mc.length(tri.xy[b] - tri.xy[a]);
          if (lc > kFillSplit && lc > kHidden * vertex_edge_length(tri, a, b))
            worst = std::max(worst, lc);
          shortest = std::min(shortest, lc);
          nearest = std::min(nearest, mc.length(c - tri.xy[v[j]]));
        }
        // Or a hole in the point set, in the centroid's metric: every edge long and the
        // centroid far from all three vertices. Where the vertex metrics disagree (a front
        // meeting the boundary, two layers crossing) no edge is long enough by them to split,
        // and such triangles held chi's largest P1 errors (0.0050-0.0053; edges 1.5-1.8 at
        // the centroid).
        if (shortest > kHoleEdge && nearest >= kHole) worst = std::max(worst, shortest);
        if (worst > 0) centres.push_back({worst, c, v[0]});
      }
      for (int j = 0; j < 3; ++j) {
        const Index u = tri.nbr[t][j];
        if (tri.constrained(t, j)) continue;
        // Each edge once: from the smaller triangle index, unless that one is not scanned.
        if (u != kNone && u < t && (!partial || in_cand[static_cast<std::size_t>(u)])) continue;
        const Index a = tri.v[t][next3(j)], b = tri.v[t][prev3(j)];
        const bool measure = measure_hidden && pass == 0;
        // The vertex-metric length's logarithm only where its value is used: an edge long by
        // it, or near unit and measured below (the end lengths bound it first).
        const EdgeEnds ends(tri, a, b);
        const bool long_by_vertices = ends.longer(kFillSplit);
        if (!long_by_vertices && (!measure || !ends.longer(0.6))) continue;
        double l = long_by_vertices ? vertex_edge_length(tri, a, b) : 0.0;
        const std::uint64_t key = edge_key(std::min(a, b), std::max(a, b));
        if (measure && !long_by_vertices && (!measured || measured->insert(key))) {
          // A fine zone between the vertices is invisible to their metrics: measure the edge.
          LocateHint h = tri.hint[a];
          const Context::BendScope bend(ctx, std::max(tri.bend_at(a), tri.bend_at(b)));
          const double ls = screen_length(ctx, tri.xy[a], ends, h);
          // Below the repair's first screen: that screen (the same measure) is not taken again.
          if (measured && ls < kRepairScreen) measured->mark(key);  // screened
          l = std::max(l, ls);
        }
        if (l > kFillSplit) longs.push_back({l, a, b});
      }
    }
    if (longs.empty() && centres.empty()) break;
    std::stable_sort(longs.begin(), longs.end(),
                     [](const Long& x, const Long& y) { return x.len > y.len; });
    std::int64_t added = 0;
    std::stable_sort(centres.begin(), centres.end(),
                     [](const Centre& x, const Centre& y) { return x.len > y.len; });
    for (const Centre& c : centres) {
      const Context::BendScope bend(ctx, tri.bend_at(c.near));
      const Index x = ins.try_insert(c.p, tri.vt[c.near], tri.hint[c.near], 0.6);
      if (x != kNone) {
        fresh.push_back(x);
        if (inserted) inserted->push_back(x);
        ++added;
        ++stats.fill_inserted;
      }
    }
    for (const Long& e : longs) {
      if (tri.num_vertices() >= ctx.options().max_vertices) {
        return resource_exhausted("mesh reached max_vertices = " +
                                  std::to_string(ctx.options().max_vertices));
      }
      if (ctx.cancelled(256)) return cancelled("cancelled while filling");
      // The edge may be gone after earlier splits and flips.
      const Index t = triangle_with_edge(tri, e.a, e.b, ring);
      if (t == kNone) continue;
      // Metric midpoint along the edge (equal metric length on both halves).
      const Context::BendScope bend(ctx, std::max(tri.bend_at(e.a), tri.bend_at(e.b)));
      LocateHint h = tri.hint[e.a];
      const Vec2 pa = tri.xy[e.a], d = tri.xy[e.b] - tri.xy[e.a];
      const double L = vertex_edge_length(tri, e.a, e.b);
      bool sh = false;
      const double s = step_for_length(ctx, pa, d, 1.0, 0.5 * L, h, &sh);
      // The metric midpoint, or when that is too close to a vertex or the boundary, the
      // points at a third of the edge from either end.
      Index x = ins.try_insert(pa + d * (sh ? s : 0.5), t, tri.hint[e.a], 0.6);
      for (double f : {1.0 / 3.0, 2.0 / 3.0}) {
        if (x != kNone || L < 2.0) break;
        LocateHint hf = tri.hint[e.a];
        bool shf = false;
        const double sf = step_for_length(ctx, pa, d, 1.0, f * L, hf, &shf);
        x = ins.try_insert(pa + d * (shf ? sf : f), t, tri.hint[e.a], 0.6);
      }
      if (x != kNone) {
        fresh.push_back(x);
        if (inserted) inserted->push_back(x);
        ++added;
        ++stats.fill_inserted;
      }
    }
    ctx.progress("fill", 0.0, tri.num_vertices());
    if (added == 0) break;
  }
  return {};
}

}  // namespace amesh::gen
