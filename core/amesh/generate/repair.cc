#include "amesh/generate/repair.h"

#include <algorithm>
#include <utility>

#include "amesh/generate/edge_measure.h"
#include "amesh/generate/inserter.h"
#include "amesh/generate/keyset.h"
#include "amesh/generate/placement.h"

namespace amesh::gen {

int repair_long_edges(Tri& tri, Context& ctx, AdvanceStats& stats, const KeySet* measured,
                      int max_rounds, const std::vector<std::array<Index, 2>>* seeds) {
  const bool exhaustive = seeds != nullptr;
  Inserter ins(tri, ctx, stats);
  ins.set_wall_metric_at_foot(exhaustive);
  // The split points' closeness in their own bend-capped metric, as the vertices around were
  // placed: the field's own long size, which no BendScope caps here, is up to several times
  // theirs across a curved layer. A thin ring layer meeting a wall near right angles leaves a
  // strip 0.6 of the capped size tall between the wall's points and a row, crossed by fans of
  // long edges; every split point there was 0.04-0.12 from the wall in the field's metric, and
  // the fans stayed: 16 of 40 rings about points near the square's corner kept edges of
  // 2.3-129 (test Adapt.RepairSplitsFansAtAWallInTheBendCappedMetric: 23.7), none now.
  ins.set_own_metric_near(true);
  struct Long {
    double len;
    Index a, b;
  };
  std::vector<Long> longs;
  std::vector<Index> ring, fresh, cand;
  int added = 0;
  for (int round = 0; round < max_rounds; ++round) {
    longs.clear();
    // After the first round only the edges near the points just inserted can have changed.
    cand.clear();
    if (round == 0 && seeds) {
      for (const auto& e : *seeds) {
        if (e[0] < 0 || e[1] < 0 || e[0] >= tri.num_vertices() || e[1] >= tri.num_vertices())
          continue;
        const Index t = triangle_with_edge(tri, e[0], e[1], ring);
        if (t == kNone) continue;
        cand.push_back(t);  // and its neighbours, whose edges the splits will change
        for (Index u : tri.nbr[t])
          if (u != kNone) cand.push_back(u);
      }
      std::sort(cand.begin(), cand.end());
      cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    } else if (round == 0) {
      for (Index t = 0; t < tri.num_tri_slots(); ++t) cand.push_back(t);
    } else {
      for (Index x : fresh) {
        ring.clear();
        tri.ring(x, ring);
        for (Index t : ring) {
          cand.push_back(t);
          for (Index u : tri.nbr[t])
            if (u != kNone) cand.push_back(u);
        }
      }
      std::sort(cand.begin(), cand.end());
      cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    }
    fresh.clear();
    KeySet seen;
    for (Index t : cand) {
      if (ctx.cancelled(4096)) return added;
      if (!tri.alive[t]) continue;
      for (int j = 0; j < 3; ++j) {
        const Index u = tri.nbr[t][j];
        if (tri.constrained(t, j)) continue;
        const Index a = tri.v[t][next3(j)], b = tri.v[t][prev3(j)];
        if (round == 0 && !seeds ? (u != kNone && u < t)
                                 : !seen.insert(edge_key(std::min(a, b), std::max(a, b))))
          continue;
        // Measured as the report measures (8-point quadrature of the field): the edges the
        // vertex metrics call long, and those near unit that no earlier pass has measured
        // (every edge from seeds: a fine zone can lie between the screens' points).
        LocateHint h = tri.hint[a];
        if (exhaustive) {
          const double l = edge_length(ctx.field(), tri.xy[a], tri.xy[b], h, 8);
          if (l > kRepairLong) longs.push_back({l, a, b});
          continue;
        }
        const EdgeEnds ends(tri, a, b);  // both thresholds from one pair of end lengths
        if (!ends.longer(1.2)) {
          if (!ends.longer(0.8)) continue;
          if (measured && measured->contains(edge_key(std::min(a, b), std::max(a, b)))) continue;
        }
        // The screen first (the 2-point Gauss rule, samples 0.58 of the edge apart, missed a
        // fine zone between them): an edge that far below the threshold there is not measured
        // again. (The fill's measure, when it took one below the screen, was the same.)
        if (measured && measured->marked(edge_key(std::min(a, b), std::max(a, b)))) continue;
        if (screen_length(ctx, tri.xy[a], ends, h) < kRepairScreen) continue;
        const double l = edge_length(ctx.field(), tri.xy[a], tri.xy[b], h, 8);
        if (l > kRepairLong) longs.push_back({l, a, b});
      }
    }
    if (longs.empty()) break;
    std::stable_sort(longs.begin(), longs.end(),
                     [](const Long& x, const Long& y) { return x.len > y.len; });
    int round_added = 0;
    for (const Long& e : longs) {
      if (tri.num_vertices() >= ctx.options().max_vertices || ctx.cancelled(256)) return added;
      const Index t = triangle_with_edge(tri, e.a, e.b, ring);
      if (t == kNone) continue;  // gone after earlier splits
      // The point at half the edge's field length, else at a third from either end; closer to
      // other vertices than the fill allows, since a long edge is the worse defect.
      const Vec2 pa = tri.xy[e.a], d = tri.xy[e.b] - tri.xy[e.a];
      Index x = kNone;
      if (exhaustive) {
        // Where half of the 8-point measure is reached: a fine zone that one quadrature point
        // fell into holds most of that measure, and the new vertex lands in it (the walk's own
        // points, elsewhere, may not see it; its midpoint then lies outside the zone). A zone
        // narrower than the coarse size next to a vertex or the boundary is closer to it than
        // the repair's usual limits: then half of them.
        LocateHint h = tri.hint[e.a];
        const Vec2 p = pa + d * edge_length_split(ctx.field(), pa, tri.xy[e.b], h, 0.5, 8);
        for (double shrink : {1.0, 0.5}) {
          x = ins.try_insert(p, t, tri.hint[e.a], 0.35 * shrink, 0.25 * shrink);
          if (x != kNone) break;
        }
      }
      for (double f : {0.5, 1.0 / 3.0, 2.0 / 3.0}) {
        if (x != kNone) break;
        LocateHint h = tri.hint[e.a];
        bool sh = false;
        const double s = step_for_length(ctx, pa, d, 1.0, f * e.len, h, &sh);
        x = ins.try_insert(pa + d * (sh ? s : f), t, tri.hint[e.a], 0.35, 0.25);
        if (x != kNone) break;
      }
      // A fine zone at a wall, under a row of wall vertices: the points above all fall too close
      // to the wall or to one of them. A third of the measure from either end with half the
      // limits, then the middle and the thirds with a quarter of them (an edge above 2 is the
      // worse defect), where both parts of the edge are then short (else a flip may do better).
      if (x == kNone && exhaustive) {
        struct Split {
          Vec2 p;
          bool short_parts;
        };
        const Vec2 pb = tri.xy[e.b];
        // The 8-point measures of the edge's two parts when split at p.
        const auto parts = [&](Vec2 p) {
          LocateHint ha = tri.hint[e.a], hb = tri.hint[e.b];
          return std::pair{edge_length(ctx.field(), pa, p, ha, 8),
                           edge_length(ctx.field(), p, pb, hb, 8)};
        };
        const auto split = [&](double f) {
          LocateHint h = tri.hint[e.a];
          const Vec2 p = pa + d * edge_length_split(ctx.field(), pa, pb, h, f, 8);
          const auto [la, lb] = parts(p);
          return Split{p, la <= kRepairLong && lb <= kRepairLong};
        };
        const Split third = split(1.0 / 3.0), two_thirds = split(2.0 / 3.0), middle = split(0.5);
        const std::pair<const Split*, double> tries[] = {{&third, 0.5},
                                                         {&two_thirds, 0.5},
                                                         {&middle, 0.25},
                                                         {&third, 0.25},
                                                         {&two_thirds, 0.25}};
        for (const auto& [sp, shrink] : tries) {
          if (x != kNone) break;
          if (sp->short_parts)
            x = ins.try_insert(sp->p, t, tri.hint[e.a], 0.35 * shrink, 0.25 * shrink);
        }
        // An edge grazing into a shock's core from a coarse vertex carries its 8-point measure
        // at the quadrature point next to the core, and the points above all lie among the
        // core's rows. Points at fixed fractions of the edge (sixteenths, and halvings towards
        // either end), where one part is short and the other shorter than the edge (the next
        // round splits it again), the split with the shorter longer part first.
        if (x == kNone) {
          struct Scan {
            double worst;
            Vec2 p;
          };
          std::vector<Scan> scan;
          const auto consider = [&](double f) {
            const Vec2 p = pa + d * f;
            const auto [la, lb] = parts(p);
            if (std::min(la, lb) <= kRepairLong && std::max(la, lb) < 0.9 * e.len)
              scan.push_back({std::max(la, lb), p});
          };
          for (int k = 1; k < 16; ++k) consider(k / 16.0);
          for (double f : {1.0 / 32, 1.0 / 64, 1.0 / 128}) {
            consider(f);
            consider(1 - f);
          }
          std::stable_sort(scan.begin(), scan.end(),
                           [](const Scan& p, const Scan& q) { return p.worst < q.worst; });
          for (double shrink : {0.5, 0.25}) {
            for (const Scan& sc : scan) {
              x = ins.try_insert(sc.p, t, tri.hint[e.a], 0.35 * shrink, 0.25 * shrink);
              if (x != kNone) break;
            }
            if (x != kNone) break;
          }
        }
      }
      if (x != kNone) {
        fresh.push_back(x);
        ++round_added;
        ++stats.fill_inserted;
      }
    }
    added += round_added;
    if (round_added == 0) break;
  }
  return added;
}

}  // namespace amesh::gen
