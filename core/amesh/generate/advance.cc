#include "amesh/generate/advance.h"

#include <algorithm>
#include <cmath>

#include "amesh/generate/reconnect.h"
#include "amesh/geometry/predicates.h"
#include "amesh/metric/sym2_spectral.h"

#include <climits>

namespace amesh::gen {
namespace {

constexpr double kFrontMin = 0.4;  // an active edge has metric length in [kFrontMin, kFrontMax]
constexpr double kFrontMax = 1.85;
constexpr double kLarge = 1.85;       // a triangle with an edge longer than this is still too large
constexpr double kTooClose = 0.7071;  // candidates closer than this to a vertex are rejected
constexpr double kMerge = 0.5;        // candidates from one vertex closer than this are merged
constexpr double kEdgeClose = 0.45;   // ... and closer than this to a constrained edge rejected
constexpr double kIsoRatio = 1.2;     // below this anisotropy the front normal is kept
constexpr double kQuickClose =
    0.0;  // > 0: a first guess this close to a vertex is not refined (off: see notes)
// An equilateral edge of advancing-point longer than this is split at its midpoint instead of
// advanced: a front that expands (sizes growing slower than its perimeter) stretches its edges,
// and an apex over a long edge leaves that edge in the mesh (median edge 1.14 around a corner
// singularity without the split, 1.01 with it).
constexpr double kSplitFront = 1.5;
constexpr double kSameNormal = 0.94;  // normals closer than ~20 degrees share one placement
// Two points of one generation from neighbouring vertices of a row, too close to each other,
// where the metric is anisotropic (at least this ratio at the first, as evaluate.py counts
// anisotropic edges) and the two steps were nearly parallel (cosine above kColumnSameStep): the
// row drops a column there, as a layer whose long size grows away from its wall must. The first
// point stays above its own source. Their midpoint, above the middle of the row's edge, made
// every triangle of the next row there flat in a thin layer (an apex over the middle of an
// edge 100 times longer than the triangle is tall has an angle near 180 degrees), where the
// column's end costs one such angle: a cylinder's layer with first cells of 1e-5 had 3.0% of
// its angles above 160 degrees and has 1.05%. Fronts that meet (steps far from parallel) still
// meet at the midpoint: the rows from both walls of a narrow channel share its middle row.
constexpr double kColumnAniso = 2.0;
constexpr double kColumnSameStep = 0.9;
// A wall that crosses a layer steeply lies nearly along the layer's fine direction in the
// metric: the placement from its points along that direction (the eigenvector nearest its
// normal in the metric) runs along the wall, and each candidate is refused as too close to it.
// Where the step leaves the wall at a metric sine below this (17.5 degrees), the wall's edge is
// queued a second time, at the level of the other eigenvector's step, and placed along that
// one then: after the fronts that cross the layer have come (their rows refuse it), or where
// none comes (a layer across a channel narrower than the coarse size), as the rows themselves.
constexpr double kAlongWall = 0.3;
// The fill's check of a triangle's centroid metric (once per triangle): a hidden fine spot when
// an edge is longer there than kFillSplit and kHidden times its length by the vertex metrics;
// a hole in the point set when every edge is longer there than kHoleEdge and the centroid is
// at least kHole from each vertex.
constexpr double kHidden = 1.2;
constexpr double kHoleEdge = 1.3;
constexpr double kHole = 0.8;

bool triangle_large(const Tri& tri, Index t) {
  const auto& v = tri.v[t];
  for (int j = 0; j < 3; ++j) {
    if (vertex_edge_longer(tri, v[next3(j)], v[prev3(j)], kLarge)) return true;
  }
  return false;
}

// The eigenvector a placement with normal n steps along (the one of the larger metric cosine
// with n), and whether that step leaves the edge (direction perp(n)) at a metric angle whose
// sine is below kAlongWall while the other eigenvector's step leaves it more steeply.
struct DirectionChoice {
  bool iso = false;    // below kIsoRatio: the normal itself
  bool first = false;  // v1 (else v2)
  bool along = false;  // the step runs nearly along the edge in the metric
  SymEigen e;
};
DirectionChoice direction_choice(const Metric2& m, Vec2 n, bool need_along = true) {
  DirectionChoice c;
  c.e = sym_eigenvectors(m.sym());
  if (c.e.lambda2 > 0 && c.e.lambda1 < kIsoRatio * kIsoRatio * c.e.lambda2) {
    c.iso = true;
    return c;
  }
  // The metric cosine of an eigenvector v_i (lambda_i) with n is sqrt(lambda_i) (v_i . n) /
  // |n|_M: the candidate +-v_i nearest n is the larger sqrt(lambda_i) |v_i . n|, with its sign.
  const double d1 = dot(c.e.v1, n), d2 = dot(c.e.v2, n);
  const double r1 = std::sqrt(std::max(c.e.lambda1, 0.0));
  const double r2 = std::sqrt(std::max(c.e.lambda2, 0.0));
  c.first = r1 * std::abs(d1) >= r2 * std::abs(d2);
  if (!need_along) return c;
  // The edge perp(n) is (v1 . e, v2 . e) = (-d2, d1) in the eigenbasis: in the metric
  // (r1 d2, r2 d1) up to signs. A step along v1 leaves it at a metric sine of r2 |d1| / |e|_M,
  // one along v2 at r1 |d2| / |e|_M (the two sines' squares sum to 1).
  const double a1 = r2 * std::abs(d1), a2 = r1 * std::abs(d2);  // |e|_M times the sines
  const double em = std::sqrt(a1 * a1 + a2 * a2);
  c.along = c.first ? (a1 < kAlongWall * em && a2 > a1) : (a2 < kAlongWall * em && a1 > a2);
  return c;
}

// The placement direction: the eigenvector nearest n in the metric (DirectionChoice), or with
// `other` the other one where that one's step runs nearly along the edge.
Vec2 choose_direction(const Metric2& m, Vec2 n, bool aligned, bool other = false) {
  if (!aligned) return n;
  const DirectionChoice c = direction_choice(m, n, other);
  if (c.iso) return n;
  const bool first = other && c.along ? !c.first : c.first;
  const Vec2 v = first ? c.e.v1 : c.e.v2;
  return dot(v, n) >= 0 ? v : -v;
}

// Walks [t0, t1] of s + t d in `sub` pieces with 2-point Gauss each, accumulating metric length in
// *acc; returns the t where *acc reaches `target` (refining the piece where it does while that
// piece is long in the metric, so a thin feature inside one piece is located), or t1.
double walk_length(Context& ctx, Vec2 s, Vec2 d, double t0, double t1, int sub, double target,
                   double* acc, LocateHint& hint, int depth, bool* reached) {
  constexpr double g0 = 0.5 - 0.28867513459481287, g1 = 0.5 + 0.28867513459481287;
  const double h = (t1 - t0) / sub;
  double prev_l = 0;
  for (int i = 0; i < sub; ++i) {
    const double a = t0 + i * h;
    const Vec2 e = d * h;
    const double l = 0.5 * (ctx.metric(s + d * (a + g0 * h), hint).length(e) +
                            ctx.metric(s + d * (a + g1 * h), hint).length(e));
    if (*acc + l >= target) {
      if (l > 0.3 && depth < 6) {  // far above the 1/8 a piece of a unit step should have
        // Refine where the length is reached, from the previous piece on: a sharp feature that
        // starts between that piece's samples would otherwise be missed there.
        double from = a;
        if (i > 0) {
          from = a - h;
          *acc -= prev_l;
        }
        const double r = walk_length(ctx, s, d, from, a + h, i > 0 ? 8 : 4, target, acc, hint,
                                     depth + 1, reached);
        if (*reached) return r;
        prev_l = 0;
        continue;  // the finer pieces summed to less: go on
      }
      *reached = true;
      return a + h * std::clamp((target - *acc) / l, 0.0, 1.0);
    }
    *acc += l;
    prev_l = l;
  }
  return t1;
}

// The t in [0, tmax] where the metric length along s + t d reaches `target` (tmax if never).
double step_for_length(Context& ctx, Vec2 s, Vec2 d, double tmax, double target, LocateHint& hint,
                       bool* shortened) {
  double acc = 0;
  bool reached = false;
  const double t = walk_length(ctx, s, d, 0.0, tmax, 8, target, &acc, hint, 0, &reached);
  *shortened = reached;
  return reached ? t : tmax;
}

struct Candidate {
  Vec2 p;
  Index source;  // vertex it was placed from (kNone: edge midpoint)
  Index near_tri;
  int count = 1;
  bool walked = false;  // p is the end of the source's measured walk (not a merge of several)
};

}  // namespace

Placement1 place_point(Context& ctx, Vec2 s, const Metric2& ms, LocateHint& hint, Vec2 n,
                       double target, bool aligned, bool other) {
  return place_point(ctx, s, ms, ms.log(), hint, n, target, aligned, other);
}

Placement1 place_point(Context& ctx, Vec2 s, const Metric2& ms, const Sym2& ms_log,
                       LocateHint& hint, Vec2 n, double target, bool aligned, bool other) {
  Metric2 m = ms;
  Vec2 d = choose_direction(m, n, aligned, other);
  double t = target / std::max(1e-300, m.length(d));
  Vec2 p = s + d * t;
  const Sym2 ls = ms_log;
  const LocateHint at_source = hint;  // the walk below starts at s again
  for (int it = 0; it < 5; ++it) {
    // The direction is that of the chord's middle (averaged with the source's): at a curved
    // feature the end point can fall outside it, where the metric says nothing about the feature.
    const Metric2 mm = ctx.metric((s + p) * 0.5, hint);
    m = Metric2::exp((ls + mm.log()) * 0.5);
    const Vec2 d2 = choose_direction(m, n, aligned, other);
    const double t2 = target / std::max(1e-300, m.length(d2));
    const Vec2 p2 = s + d2 * t2;
    const double moved = m.length(p2 - p);
    d = d2;
    t = t2;
    p = p2;
    if (moved < 0.05) break;
  }
  // The middle's metric gives the direction, not the length: inside a thin feature it would stop
  // the step short of it. The walk measures the length from the source on, up to well past both
  // estimates.
  const double t_src = target / std::max(1e-300, ms.length(d));
  const double tmax = 1.5 * std::max(t, t_src);
  Placement1 r;
  bool shortened = false;
  hint = at_source;
  const double ts = step_for_length(ctx, s, d, tmax, target, hint, &shortened);
  r.p = s + d * ts;
  r.dir = d;
  r.shortened = shortened;
  return r;
}

namespace {

class Inserter {
 public:
  // The per-triangle and per-vertex marks are the mesh's (Tri::near_marks, shared by the
  // stages' Inserters); they grow with it within the room reserved for it (adapt() reserves the
  // estimated mesh): no copies as they grow.
  Inserter(Tri& tri, Context& ctx, AdvanceStats& stats)
      : tri_(tri),
        ctx_(ctx),
        stats_(stats),
        mark_(tri.near_marks.tri),
        stamp_(tri.near_marks.tri_stamp),
        vstamp_(tri.near_marks.vertex),
        vcall_(tri.near_marks.vertex_stamp) {}

  // Tries to insert p (walk from start triangle). Returns the new vertex or kNone.
  // Closer than `too_close` to a vertex, or than `edge_close` to a boundary edge (in the metric)
  // is refused.
  Index try_insert(Vec2 p, Index start, LocateHint hint_seed, double too_close,
                   double edge_close = kEdgeClose) {
    if (!is_finite(p)) return kNone;
    WalkResult w = tri_.walk(start, p, 1 << 16, go_around_);
    if (w.kind == WalkResult::kBlocked || w.kind == WalkResult::kFailed ||
        w.kind == WalkResult::kOnVertex) {
      ++stats_.rejected_outside;
      return kNone;
    }
    if (w.kind == WalkResult::kOnEdge && tri_.constrained(w.tri, w.local)) {
      ++stats_.rejected_outside;
      return kNone;
    }
    LocateHint h = hint_seed;
    const Metric2 m0 = ctx_.raw_metric(p, h);
    // Closeness in the vertex's own metric (its bend probe first), or in the scope's cap, with
    // no probe for a candidate refused.
    float rate = 0;
    Metric2 mp;
    if (own_metric_near_) mp = ctx_.vertex_metric(p, m0, h, &rate);
    if (too_near(p, own_metric_near_ ? mp : ctx_.capped(m0), w.tri, too_close, edge_close)) {
      ++stats_.rejected_close;
      return kNone;
    }
    if (!own_metric_near_) mp = ctx_.vertex_metric(p, m0, h, &rate);
    const Index x = tri_.add_vertex(p, mp, h, 0);
    tri_.set_bend(x, rate);
    stack_.clear();
    tri_.split_at(w, x, stack_);
    stats_.flips += reconnect_from(tri_, stack_, 256);
    clear_scaffold_near(x);
    return x;
  }

  // Removes the scaffold vertices closer than kScaffoldClear to the new vertex x (its
  // neighbours, and those the candidate check passed by), before the front reaches them: the
  // triangles ahead of a front row must stay large for its edges to be found.
  void clear_scaffold_near(Index x) {
    if (tri_.scaffold_alive == 0) return;
    ring_.clear();
    tri_.ring(x, ring_);
    for (Index t : ring_)
      for (Index y : tri_.v[t])
        if (tri_.vflag[y] & kVScaffold) scaffold_hit_.push_back(y);
    for (Index y : scaffold_hit_) {  // (a vertex may be listed more than once)
      if (!(tri_.vflag[y] & kVScaffold)) continue;
      const Vec2 e = tri_.xy[y] - tri_.xy[x];
      if (0.5 * (tri_.met[x].length(e) + tri_.met[y].length(e)) >= kScaffoldClear) continue;
      remove_scaffold_vertex(y);
    }
    scaffold_hit_.clear();
  }

  // Removes scaffold vertex y and reconnects where it was. A vertex Tri::remove_vertex() cannot
  // remove (none seen) stays as an ordinary vertex. Returns whether it was removed.
  bool remove_scaffold_vertex(Index y) {
    changed_.clear();
    const bool removed = tri_.remove_vertex(y, changed_);
    tri_.vflag[y] = static_cast<std::uint8_t>(tri_.vflag[y] & ~kVScaffold);
    --tri_.scaffold_alive;
    if (removed) ++stats_.scaffold_removed;
    stack_.clear();
    for (Index t : changed_)
      if (tri_.alive[t])
        for (int j = 0; j < 3; ++j) stack_.push_back({t, j});
    stats_.flips += reconnect_from(tri_, stack_, 256);
    return removed;
  }

  // Cheap test before a full placement: is p, with the metric m of its source, outside (walk
  // blocked) or closer than `limit` to an existing vertex?
  bool quick_reject(Vec2 p, const Metric2& m, Index start, double limit) {
    if (!is_finite(p)) return true;
    const WalkResult w = tri_.walk(start, p, 1 << 12);
    if (w.kind != WalkResult::kInside && w.kind != WalkResult::kOnEdge) return true;
    return too_near(p, m, w.tri, limit);
  }

  // Locate points by walks that go around holes and re-entrant corners (Tri::walk go_around):
  // for points known to be inside the domain, far from where the walk starts.
  void set_go_around(bool on) { go_around_ = on; }
  // Boundary edges' distances also in the metric at the foot (wall_near()).
  void set_wall_metric_at_foot(bool on) { wall_at_foot_ = on; }
  // Closeness measured in the candidate's own metric (capped by the turn rate at its point, as
  // the vertex will be), not in the current BendScope's cap: for the repair, which runs outside
  // the scopes of the stages that placed the vertices around.
  void set_own_metric_near(bool on) { own_metric_near_ = on; }

  // The vertex the last refused candidate was too close to (kNone: a boundary edge, or the
  // walk, refused it).
  Index last_near() const { return last_near_; }

  // Moves the interior vertex x to q when every triangle around it stays positive and q is
  // not too close to a boundary edge there; then reconnects around it.
  bool try_move(Index x, Vec2 q) {
    if (!is_finite(q) || (tri_.vflag[x] & (kVBoundary | kVCorner | kVBox))) return false;
    ring_.clear();
    tri_.ring(x, ring_);
    if (ring_.size() < 3) return false;
    LocateHint h = tri_.hint[x];
    float rate = 0;
    const Metric2 mq = ctx_.vertex_metric(q, ctx_.raw_metric(q, h), h, &rate);
    for (Index t : ring_) {
      const int i = tri_.vertex_index(t, x);
      const Vec2 a = tri_.xy[tri_.v[t][next3(i)]], b = tri_.xy[tri_.v[t][prev3(i)]];
      if (geometry::orient2d(q, a, b) <= 0) return false;
      if (tri_.constrained(t, i) && segment_distance(mq, q, a, b) < kEdgeClose) return false;
      // Not closer to a neighbour than a merged pair may be. (Edges made longer are left to
      // the fill: bounding them too refused most merges, and mirror images were decided by
      // the vertex numbering again: 32% of the cross's vertices mirrored, 98% without.)
      const Index y = tri_.v[t][next3(i)];
      const Vec2 e = tri_.xy[y] - q;
      if (0.5 * (mq.length(e) + tri_.met[y].length(e)) < kMerge) return false;
    }
    tri_.xy[x] = q;
    tri_.met[x] = mq;
    tri_.set_bend(x, rate);
    tri_.lm[x] = mq.log();
    tri_.hint[x] = h;
    stack_.clear();
    for (Index t : ring_)
      for (int j = 0; j < 3; ++j) stack_.push_back({t, j});
    stats_.flips += reconnect_from(tri_, stack_, 256);
    return true;
  }

 private:
  // Any vertex closer than `limit` in the metric, or a constrained edge closer than kEdgeClose:
  // those of the triangles that meet p's metric ball of 1.5 limit (a flood across the edges that
  // ball crosses, from t0 and its neighbours; at most kMaxVisit triangles). A fixed number of
  // steps from t0 missed vertices when p fell into a long triangle not yet refined: columns of
  // near-duplicate vertices 0.01 apart in the metric.
  bool too_near(Vec2 p, const Metric2& mp, Index t0, double limit, double edge_close = kEdgeClose) {
    constexpr std::size_t kMaxVisit = 512;
    const double reach = std::max(1.5 * limit, edge_close), reach2 = reach * reach;
    if (mark_.size() < static_cast<std::size_t>(tri_.num_tri_slots())) {
      mark_.resize(static_cast<std::size_t>(tri_.num_tri_slots()), 0);
    }
    if (++stamp_ == 0) {  // wrapped: clear the marks
      std::fill(mark_.begin(), mark_.end(), 0);
      stamp_ = 1;
    }
    // The answer is an "any": each vertex (shared by several of the triangles) is measured
    // once, by a per-call stamp.
    const std::size_t nv = static_cast<std::size_t>(tri_.num_vertices());
    if (vstamp_.size() < nv) vstamp_.resize(nv, 0);
    if (++vcall_ == 0) {  // wrapped: clear the stamps
      std::fill(vstamp_.begin(), vstamp_.end(), 0);
      vcall_ = 1;
    }
    // Whether a vertex of t is closer than `limit`, or a constrained edge of t than edge_close.
    scaffold_hit_.clear();
    const auto near_in = [&](Index t) {
      const auto& v = tri_.v[t];
      for (int j = 0; j < 3; ++j) {
        const Index x = v[j];
        if (vstamp_[static_cast<std::size_t>(x)] != vcall_) {
          vstamp_[static_cast<std::size_t>(x)] = vcall_;
          if (tri_.scaffold_alive > 0 && (tri_.vflag[x] & kVScaffold)) {
            scaffold_hit_.push_back(x);  // not a point of the mesh: cleared after insertion
          } else {
            const Vec2 e = tri_.xy[x] - p;
            const double l = 0.5 * (metric_length(mp, e) + metric_length(tri_.met[x], e));
            if (l < limit) {
              last_near_ = x;
              return true;
            }
          }
        }
        if (tri_.constrained(t, j) && wall_near(p, mp, v[next3(j)], v[prev3(j)], edge_close)) {
          last_near_ = kNone;
          return true;
        }
      }
      return false;
    };
    visited_.clear();
    const auto visit = [&](Index t) {
      if (t == kNone || mark_[static_cast<std::size_t>(t)] == stamp_) return;
      mark_[static_cast<std::size_t>(t)] = stamp_;
      visited_.push_back(t);
    };
    visit(t0);
    for (Index u : tri_.nbr[t0]) visit(u);
    // Breadth first; each triangle is tested when its turn comes, so a near vertex (most often
    // one of the first triangles') ends the search early. The order of the tests, and so the
    // vertex reported, is that of the whole flood's list.
    for (std::size_t i = 0; i < visited_.size(); ++i) {
      const Index t = visited_[i];
      if (near_in(t)) return true;
      if (visited_.size() >= kMaxVisit) continue;
      for (int j = 0; j < 3; ++j) {
        const Index u = tri_.nbr[t][j];
        if (u == kNone || mark_[static_cast<std::size_t>(u)] == stamp_) continue;
        const Vec2 a = tri_.xy[tri_.v[t][next3(j)]], b = tri_.xy[tri_.v[t][prev3(j)]];
        if (segment_distance2(mp, p, a, b) < reach2) visit(u);
      }
    }
    return false;
  }

  Tri& tri_;
  Context& ctx_;
  AdvanceStats& stats_;
  Index last_near_ = kNone;
  bool go_around_ = false;
  bool wall_at_foot_ = false;
  bool own_metric_near_ = false;
  std::vector<std::pair<Index, int>> stack_;
  std::vector<Index> ring_;
  // Whether p (metric mp) is closer than `limit` to the boundary edge (a, b): in mp, or, with
  // wall_at_foot_, in the mean of mp's distance and that in the metric at the foot of p on the
  // edge (as a vertex's distance is the mean of its and p's). For the report's repair: a metric
  // discontinuous across a corner's bisector (the boundary layers of two walls, each with the
  // normal of the nearest) is coarse across the other wall on either side, so every split point
  // near the corner was too close to one wall in its own metric, and the corner's edges stayed
  // at 3-5 in the metric.
  bool wall_near(Vec2 p, const Metric2& mp, Index ia, Index ib, double limit) const {
    const Vec2 a = tri_.xy[ia], b = tri_.xy[ib];
    const double d = segment_distance(mp, p, a, b);
    if (d >= limit || !wall_at_foot_) return d < limit;
    const Vec2 ab = b - a;
    const double len2 = mp.length2(ab);
    const double s = len2 > 0 ? std::clamp(mp.dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    LocateHint h = tri_.hint[ia];
    const Metric2 mf = ctx_.metric(a + ab * s, h);
    return 0.5 * (d + segment_distance(mf, p, a, b)) < limit;
  }
  // Distance from p to the segment [a, b], in the metric m.
  static double segment_distance(const Metric2& m, Vec2 p, Vec2 a, Vec2 b) {
    return std::sqrt(segment_distance2(m, p, a, b));
  }
  // Its square (the flood compares it with the square of its reach: no root per edge).
  static double segment_distance2(const Metric2& m, Vec2 p, Vec2 a, Vec2 b) {
    const Vec2 ab = b - a;
    const double len2 = m.length2(ab);
    const double s = len2 > 0 ? std::clamp(m.dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return std::max(0.0, m.length2(p - (a + ab * s)));
  }

  std::vector<Index> visited_;
  std::vector<Index> scaffold_hit_;  // scaffold vertices met by the last too_near()
  std::vector<Index> changed_;
  std::vector<std::uint32_t>& mark_;  // too_near(): triangle visited in flood number stamp_
  std::uint32_t& stamp_;
  std::vector<std::uint32_t>& vstamp_;  // too_near(): vertex measured in call number vcall_
  std::uint32_t& vcall_;
};

// A live triangle with the edge {a, b} (found in a's ring, which `ring` is left holding), or
// kNone when the edge is gone.
Index triangle_with_edge(const Tri& tri, Index a, Index b, std::vector<Index>& ring) {
  ring.clear();
  tri.ring(a, ring);
  for (Index r : ring)
    if (tri.edge_index(r, a, b) >= 0) return r;
  return kNone;
}

struct FrontEdge {
  Index a, b;  // the triangle to advance into is on the left of a -> b
  Index t;
  bool other = false;  // a wall's second pass (kAlongWall): along the other eigenvector
};

// Triangles marked during one collect_front() call (the marks set are cleared on the next).
struct TriMarks {
  std::vector<char> mark;
  std::vector<Index> set;
  void clear() {
    for (Index t : set) mark[static_cast<std::size_t>(t)] = 0;
    set.clear();
  }
  // True when t was not marked (it is now).
  bool insert(Index t) {
    const std::size_t i = static_cast<std::size_t>(t);
    if (i >= mark.size()) mark.resize(std::max(i + 1, 2 * mark.size()), 0);
    if (mark[i]) return false;
    mark[i] = 1;
    set.push_back(t);
    return true;
  }
};

// Adds to `front` the active edges of the triangles around the vertices in `fresh`.
void collect_front(const Tri& tri, const std::vector<Index>& fresh, KeySet& used,
                   std::vector<FrontEdge>& front, std::vector<Index>& ring, TriMarks& done) {
  done.clear();
  for (Index x : fresh) {
    ring.clear();
    tri.ring(x, ring);
    for (Index t : ring) {
      // A triangle around several fresh vertices would add nothing the second time: its edges
      // are in `used` already. The comparisons mostly without the logarithm.
      if (!done.insert(t)) continue;
      // triangle_large() and the two bounds of each edge, from one pair of end lengths per edge.
      EdgeEnds ends[3];
      bool large = false;
      for (int j = 0; j < 3; ++j) {
        ends[j] = EdgeEnds(tri, tri.v[t][next3(j)], tri.v[t][prev3(j)]);
        large = large || ends[j].longer(kLarge);
      }
      if (!large) continue;
      for (int j = 0; j < 3; ++j) {
        if (ends[j].longer(kFrontMax) || !ends[j].longer(kFrontMin)) continue;
        const Index a = tri.v[t][next3(j)], b = tri.v[t][prev3(j)];
        if (tri.scaffold_alive > 0 && ((tri.vflag[a] | tri.vflag[b]) & kVScaffold)) continue;
        if (!used.insert(edge_key(a, b))) continue;
        front.push_back({a, b, t});
      }
    }
  }
}

// The pending front by level of the step it asks for: the metric size along the edge's normal
// (the finer of its two vertices), in 1/kLevelsPerOctave octaves. Each generation advances the
// finest level present, so a front that has entered a fine zone crosses it before a coarser
// front moves on, and fronts meet where the steps are coarse (as AFLR takes the smallest faces
// first). Across a shock or a tanh layer the rows then come from one side; generation by
// generation from every side instead, two fronts met in the layer's middle with their columns
// staggered: a seam of triangles near 180 degrees (diag: 2.2% of angles above 120 before, 0.2%).
class FrontQueue {
 public:
  // `parent`: the level of the generation whose points made f (INT_MAX: none).
  void push(const Tri& tri, const FrontEdge& f, int parent = INT_MAX) {
    const Vec2 n = normalized(perp(tri.xy[f.b] - tri.xy[f.a]));
    push_at(f, std::max(tri.met[f.a].length2(n), tri.met[f.b].length2(n)), parent);
  }
  // f at the level of a step of size l2^-1/2 (a wall's second pass, kAlongWall, gives the
  // other eigenvector's eigenvalue).
  void push_at(const FrontEdge& f, double l2, int parent = INT_MAX) {
    // h = l2^-1/2, log2 h = -0.5 log2 l2
    const double level = std::floor(-0.5 * std::log2(std::max(l2, 1e-300)) * kLevelsPerOctave);
    int i = static_cast<int>(std::clamp(level, -kOffset + 0.0, kOffset - 1.0)) + kOffset;
    if (parent < INT_MAX - kCarry) i = std::min(i, parent + kCarry);
    buckets_[static_cast<std::size_t>(i)].push_back(f);
    ++size_;
    first_ = std::min(first_, static_cast<std::size_t>(i));
  }
  bool empty() const { return size_ == 0; }
  // The level pop_finest() last moved out.
  int last_popped() const { return static_cast<int>(popped_); }
  // Moves the finest non-empty level into *out (empty when the queue is). Only that level: a
  // window of the levels up to an octave above it moved the fronts more in step and brought
  // the seams back (diag: 0.2% of angles above 120 degrees with none, 0.8% with a quarter
  // octave, 2.0% with an octave).
  void pop_finest(std::vector<FrontEdge>* out) {
    out->clear();
    for (; first_ < buckets_.size(); ++first_) {
      if (buckets_[first_].empty()) continue;
      out->swap(buckets_[first_]);
      size_ -= out->size();
      popped_ = first_;
      return;
    }
  }

 private:
  static constexpr double kLevelsPerOctave = 16;
  // A front edge is queued no coarser than kCarry levels (3 octaves) above the generation that
  // made it. Past the finest point of a feature (a shock's core) the steps grow, and by its
  // own level alone the front that crossed it stopped there; the front from the other side
  // then came all the way to the core and the two met in it with their columns staggered.
  // Angles above 120 degrees without -> with the carry: straight Gaussian shock (hn = 1e-4)
  // 4.7 -> 2.4%, a curved one around a hole (hn = 2e-3) 2.9 -> 1.5%, (hn = 5e-4) 3.8 -> 2.5%,
  // diag 0.26 -> 0.16%; but chi 3.1 -> 3.5% and chi on an L-shape 3.1 -> 4.1%. Carrying less
  // far (1/16 to 2 octaves) let fronts run along chi's curved layers (chi: 4.1-6.1%).
  static constexpr int kCarry = 3 * static_cast<int>(kLevelsPerOctave);
  static constexpr int kOffset = 16 * 64;  // sizes from 2^-64 to 2^64
  std::vector<std::vector<FrontEdge>> buckets_ = std::vector<std::vector<FrontEdge>>(2 * kOffset);
  std::size_t size_ = 0;
  std::size_t first_ = 2 * kOffset;
  std::size_t popped_ = 0;
};

// Whether the point p of this generation from `source`, refused as too close to y (also of this
// generation, from another vertex), ends a column of its row rather than meeting another front
// (kColumnAniso, kColumnSameStep).
bool drops_a_column(const Tri& tri, const AdvanceScratch& per_vertex, Index y, Vec2 p,
                    Index source) {
  const Index sy = per_vertex.source_of(y);
  if (sy == kNone || tri.met[y].anisotropy() < kColumnAniso) return false;
  const Vec2 dy = tri.xy[y] - tri.xy[sy], dp = p - tri.xy[source];
  return dot(dy, dp) > kColumnSameStep * norm(dy) * norm(dp);
}

}  // namespace

Status advance_front(Tri& tri, Context& ctx, AdvanceStats& stats, const std::vector<Index>* seeds,
                     KeySet* walked, AdvanceScratch* scratch) {
  const AdaptOptions& opt = ctx.options();
  const bool ap = opt.placement == Placement::kAdvancingPoint;
  AdvanceScratch own;
  AdvanceScratch& per_vertex = scratch ? *scratch : own;
  per_vertex.begin_call(tri.xy.capacity());
  // The edges ever in the front: ~1.8 per vertex the front inserts (room reserved at once: its
  // doublings faulted in 64 MB at 1M vertices).
  KeySet used;
  if (!seeds) used.reserve(2 * (tri.xy.capacity() - static_cast<std::size_t>(tri.num_vertices())));
  std::vector<FrontEdge> front, next_front;
  std::vector<Index> ring;
  TriMarks done;
  // Initial front: the boundary edges, advancing into the domain; or the edges around seeds.
  for (Index t = 0; t < tri.num_tri_slots(); ++t) {
    if (!tri.alive[t]) continue;
    for (int j = 0; j < 3; ++j) {
      if (!tri.constrained(t, j)) continue;
      const Index a = tri.v[t][next3(j)], b = tri.v[t][prev3(j)];
      used.insert(edge_key(a, b));
      if (!seeds && triangle_large(tri, t)) front.push_back({a, b, t});
    }
  }
  if (seeds) collect_front(tri, *seeds, used, front, ring, done);
  FrontQueue queue;
  for (const FrontEdge& f : front) queue.push(tri, f);
  if (!seeds && ap && opt.aligned) {
    // The walls' second pass (kAlongWall), at the level of the other eigenvector's step (the
    // finer of the two ends', as push() takes): the edges whose placement from either end runs
    // along them.
    for (const FrontEdge& f : front) {
      const Vec2 n = normalized(perp(tri.xy[f.b] - tri.xy[f.a]));
      double lambda = 0;
      bool along = false;
      for (Index x : {f.a, f.b}) {
        const DirectionChoice c = direction_choice(tri.met[x], n);
        if (c.iso || !c.along) continue;
        along = true;
        lambda = std::max(lambda, c.first ? c.e.lambda2 : c.e.lambda1);
      }
      if (!along) continue;
      FrontEdge g = f;
      g.other = true;
      queue.push_at(g, lambda);
    }
  }
  queue.pop_finest(&front);
  Inserter ins(tri, ctx, stats);
  std::vector<Candidate> cands;
  struct Request {
    Index source;
    Vec2 n;
    Index t;
    bool other;  // FrontEdge::other
  };
  std::vector<Request> requests;
  std::vector<Index> fresh;
  std::vector<std::pair<Index, Index>> walked_from;  // this generation's (point, source) walked
  std::vector<Index> moved;                          // this generation's merged (moved) points
  while (!front.empty()) {
    ++stats.generations;
    if (ctx.cancelled(1)) return cancelled("cancelled while advancing the front");
    cands.clear();
    for (const FrontEdge& f : front) {
      // The front triangle may have changed: find a live triangle left of a -> b.
      Index t = f.t;
      if (!tri.alive[t] || tri.edge_index(t, f.a, f.b) < 0) {
        ring.clear();
        tri.ring(f.a, ring);
        t = kNone;
        for (Index r : ring) {
          const int i = tri.vertex_index(r, f.a);
          if (tri.v[r][next3(i)] == f.b) {
            t = r;
            break;
          }
        }
        if (t == kNone) continue;
      }
      if (!triangle_large(tri, t)) continue;
      const Vec2 pa = tri.xy[f.a], pb = tri.xy[f.b];
      const Vec2 n = normalized(perp(pb - pa));
      const bool equilateral = ap && opt.equilateral_below > 1.0 && !f.other &&
                               tri.met[f.a].anisotropy() < opt.equilateral_below &&
                               tri.met[f.b].anisotropy() < opt.equilateral_below;
      if (ap && !equilateral) {
        requests.push_back({f.a, n, t, f.other});
        requests.push_back({f.b, n, t, f.other});
      } else {
        const Vec2 mid = (pa + pb) * 0.5;
        const Metric2 mm = Metric2::exp((tri.lm[f.a] + tri.lm[f.b]) * 0.5);
        if (equilateral && mm.length(pb - pa) > kSplitFront) {
          cands.push_back({mid, kNone, t});
          continue;
        }
        LocateHint h = tri.hint[f.a];
        const Context::BendScope bend(ctx, std::max(tri.bend_at(f.a), tri.bend_at(f.b)));
        // An equilateral edge of advancing-point steps along the edge's normal in the metric
        // (M^-1 n, M-orthogonal to the edge): an apex along an eigenvector off it makes one long
        // and one short side.
        const Vec2 dir =
            equilateral
                ? normalized(Vec2{mm.m22() * n.x - mm.m12() * n.y, mm.m11() * n.y - mm.m12() * n.x})
                : n;
        Placement1 pl =
            place_point(ctx, mid, mm, h, dir, std::sqrt(3.0) / 2.0, opt.aligned && !equilateral);
        cands.push_back({pl.p, kNone, t});
      }
    }
    if (ap) {
      // One placement per vertex and direction: the two front edges at a vertex usually have
      // nearly the same normal, and would propose the same point twice.
      std::stable_sort(requests.begin(), requests.end(),
                       [](const Request& x, const Request& y) { return x.source < y.source; });
      for (std::size_t i = 0; i < requests.size();) {
        std::size_t j = i;
        while (j < requests.size() && requests[j].source == requests[i].source) ++j;
        for (std::size_t k = i; k < j; ++k) {
          if (requests[k].t == kNone) continue;
          Vec2 nsum = requests[k].n;
          const bool other = requests[k].other;
          for (std::size_t m = k + 1; m < j; ++m) {
            if (requests[m].t != kNone && requests[m].other == other &&
                dot(requests[m].n, requests[k].n) > kSameNormal) {
              nsum += requests[m].n;
              requests[m].t = kNone;
            }
          }
          const Index src = requests[k].source;
          const Vec2 nn = normalized(nsum);
          const Metric2& ms = tri.met[src];
          const Vec2 d0 = choose_direction(ms, nn, opt.aligned, other);
          // A first guess with the source's metric: when it already lands clearly too close
          // to a vertex (fronts meeting, or the neighbour's point of this generation), the
          // iterated placement and its step check would be wasted. (Off, nothing to compute.)
          if (kQuickClose > 0) {
            const Vec2 p0 = tri.xy[src] + d0 * (1.0 / std::max(1e-300, ms.length(d0)));
            if (ins.quick_reject(p0, ms, tri.vt[src], kQuickClose)) {
              ++stats.rejected_close;
              continue;
            }
          }
          // The two front edges at a vertex are often at different levels, so in different
          // generations: a second placement in a direction already taken from this vertex
          // would land on the point the first made (or be refused as the first was).
          if (!per_vertex.seen_or_add(src, opt.aligned ? d0 : nn,
                                      opt.aligned ? 0.999 : kSameNormal))
            continue;
          LocateHint h = tri.hint[src];
          const Context::BendScope bend(ctx, tri.bend_at(src));
          Placement1 pl = place_point(ctx, tri.xy[src], tri.met[src], tri.lm[src], h,
                                      normalized(nsum), 1.0, opt.aligned, other);
          cands.push_back({pl.p, src, requests[k].t, 1, true});
        }
        i = j;
      }
      requests.clear();
    }
    stats.proposed += static_cast<std::int64_t>(cands.size());
    // Merge near-duplicates proposed from the same vertex by neighbouring edges.
    if (ap) {
      std::stable_sort(cands.begin(), cands.end(),
                       [](const Candidate& x, const Candidate& y) { return x.source < y.source; });
      std::vector<Candidate> merged;
      merged.reserve(cands.size());
      for (std::size_t i = 0; i < cands.size();) {
        std::size_t j = i;
        while (j < cands.size() && cands[j].source == cands[i].source) ++j;
        const std::size_t first_out = merged.size();
        for (std::size_t k = i; k < j; ++k) {
          if (cands[k].source == kNone) {  // an equilateral edge's point: nothing to merge with
            merged.push_back(cands[k]);
            continue;
          }
          bool absorbed = false;
          const Metric2& ms = tri.met[cands[k].source];
          for (std::size_t m = first_out; m < merged.size(); ++m) {
            Candidate& c = merged[m];
            if (ms.length(c.p * (1.0 / c.count) - cands[k].p) < kMerge) {
              c.p += cands[k].p;
              ++c.count;
              c.walked = false;
              absorbed = true;
              break;
            }
          }
          if (!absorbed) {
            merged.push_back(cands[k]);
          }
        }
        for (std::size_t m = first_out; m < merged.size(); ++m) {
          merged[m].p = merged[m].p * (1.0 / merged[m].count);
          merged[m].count = 1;
        }
        i = j;
      }
      // Keep the processing order along the front (by proposing triangle creation order).
      cands.swap(merged);
    }
    fresh.clear();
    walked_from.clear();
    for (const Candidate& c : cands) {
      if (tri.num_vertices() >= opt.max_vertices) {
        return resource_exhausted("mesh reached max_vertices = " +
                                  std::to_string(opt.max_vertices));
      }
      if (ctx.cancelled(256)) return cancelled("cancelled while inserting points");
      Index start = c.near_tri;
      if (!tri.alive[start]) start = c.source != kNone ? tri.vt[c.source] : 0;
      if (c.source != kNone) start = tri.vt[c.source];
      const LocateHint hs = c.source != kNone ? tri.hint[c.source] : LocateHint{};
      const Context::BendScope bend(ctx, c.source != kNone ? tri.bend_at(c.source) : 0.0f);
      const Index x = ins.try_insert(c.p, start, hs, kTooClose);
      if (x != kNone) {
        fresh.push_back(x);
        ++stats.inserted;
        per_vertex.set_born(x, stats.generations, c.source);
        if (walked && c.walked) walked_from.push_back({x, c.source});
      } else if (c.source != kNone) {
        // Too close to a point of this generation from another vertex: both become their
        // midpoint, whichever came first (so mirror images of a symmetric input are merged
        // alike, not decided by the order of the vertex numbers), but for a row that drops a
        // column (kColumnAniso).
        const Index y = ins.last_near();
        if (y != kNone && per_vertex.born_elsewhere(y, stats.generations, c.source)) {
          if (drops_a_column(tri, per_vertex, y, c.p, c.source)) {
            ++stats.columns_dropped;
          } else if (ins.try_move(y, (tri.xy[y] + c.p) * 0.5)) {
            ++stats.merged;
            moved.push_back(y);
          }
        }
      }
    }
    if (walked) {
      std::sort(moved.begin(), moved.end());
      for (const auto& [x, src] : walked_from) {
        if (!std::binary_search(moved.begin(), moved.end(), x))
          walked->insert(edge_key(std::min(x, src), std::max(x, src)));
      }
      moved.clear();
    }
    next_front.clear();
    collect_front(tri, fresh, used, next_front, ring, done);
    const int parent = queue.last_popped();
    for (const FrontEdge& f : next_front) queue.push(tri, f, parent);
    queue.pop_finest(&front);
    ctx.progress("insert", 0.0, tri.num_vertices());
  }
  return {};
}

Status insert_scaffold(Tri& tri, Context& ctx, AdvanceStats& stats, const Mesh& coarse) {
  // Refusals here are not the front's: its counters are left as they were.
  const std::int64_t rejected_close = stats.rejected_close;
  const std::int64_t rejected_outside = stats.rejected_outside;
  Inserter ins(tri, ctx, stats);
  ins.set_go_around(true);
  Index first = 0;
  while (first < tri.num_tri_slots() && !tri.alive[first]) ++first;
  if (first >= tri.num_tri_slots()) return {};
  const std::size_t n = coarse.xy.size();
  std::vector<char> boundary(n, 0);
  for (const auto& e : coarse.edge) boundary[e[0]] = boundary[e[1]] = 1;
  // Each point is walked to from the triangle of an inserted neighbour in the coarse mesh (found
  // through the triangles around it, v2t): the coarse edge between them lies in the domain,
  // where a walk from the point inserted just before may be blocked by a hole or a re-entrant
  // corner in between.
  if (coarse.v2t_offsets.size() != n + 1)
    return invalid_argument("scaffold mesh without adjacency");
  const auto& off = coarse.v2t_offsets;
  const auto neighbours = [&](std::size_t i, auto&& visit) {
    for (Index k = off[i]; k < off[i + 1]; ++k)
      for (Index y : coarse.tri[static_cast<std::size_t>(coarse.v2t[static_cast<std::size_t>(k)])])
        if (static_cast<std::size_t>(y) != i && visit(static_cast<std::size_t>(y))) return;
  };
  std::vector<Index> fine(n, kNone);  // the scaffold vertex made from coarse vertex i
  std::vector<char> seen(n, 0);
  std::vector<std::size_t> queue;
  Index last = first;  // triangle of the last scaffold vertex inserted
  LocateHint last_hint;
  // A point in the coarse mesh's breadth-first order, from up to 4 inserted neighbours'
  // triangles, then from the last one inserted.
  const auto place = [&](std::size_t i) {
    int tries = 0;
    const auto attempt = [&](Index start, LocateHint h) {
      ++tries;
      const std::int64_t outside = stats.rejected_outside;
      const Index x = ins.try_insert(coarse.xy[i], start, h, kScaffoldClear, kScaffoldClear);
      if (x != kNone) {
        tri.vflag[x] = static_cast<std::uint8_t>(tri.vflag[x] | kVScaffold);
        ++tri.scaffold_alive;
        ++stats.scaffold_inserted;
        fine[i] = x;
        last = tri.vt[x];
        last_hint = tri.hint[x];
        return true;
      }
      return stats.rejected_outside == outside;  // refused as too close: done with it
    };
    bool done = false;
    neighbours(i, [&](std::size_t j) {
      const Index y = fine[j];
      if (y != kNone && tri.vt[y] != kNone) done = attempt(tri.vt[y], tri.hint[y]);
      return done || tries >= 4;
    });
    if (!done) attempt(last, last_hint);
  };
  for (std::size_t root = 0; root < n; ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    queue.assign(1, root);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::size_t i = queue[q];
      if (ctx.cancelled(256)) return cancelled("cancelled while inserting the scaffold");
      if (!boundary[i]) place(i);
      neighbours(i, [&](std::size_t y) {
        if (!seen[y]) {
          seen[y] = 1;
          queue.push_back(y);
        }
        return false;
      });
    }
  }
  stats.rejected_close = rejected_close;
  stats.rejected_outside = rejected_outside;
  return {};
}

Index remove_scaffold(Tri& tri, Context& ctx, AdvanceStats& stats) {
  Inserter ins(tri, ctx, stats);
  Index kept = 0;
  for (Index x = 0; x < tri.num_vertices() && tri.scaffold_alive > 0; ++x) {
    if (!(tri.vflag[x] & kVScaffold)) continue;
    if (!ins.remove_scaffold_vertex(x)) ++kept;
  }
  return kept;
}

namespace {

// The edge a -> a + ends.e measured at its thirds, with the vertex metrics at its ends (Simpson's
// 3/8 rule): samples a third of the edge apart, as 4-point Gauss's (0.07, 0.33, 0.67, 0.93) are
// with the ends known, at half the field evaluations (a tenth of the run on chi at 850k
// vertices). The midpoint alone, samples half the edge apart, jumped a thin circular shock in
// the stress sweep.
double screen_length(const Context& ctx, Vec2 pa, const EdgeEnds& ends, LocateHint& h) {
  const double l1 = metric_length(ctx.capped(ctx.field().at(pa + ends.e * (1.0 / 3.0), h)), ends.e);
  const double l2 = metric_length(ctx.capped(ctx.field().at(pa + ends.e * (2.0 / 3.0), h)), ends.e);
  return (ends.la + 3.0 * (l1 + l2) + ends.lb) * 0.125;
}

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

int flip_long_edges(Tri& tri, Context& ctx, int max_sweeps, EdgeLengthMemo* memo) {
  const auto measured = [&](Index a, Index b) {
    if (memo) return memo->get(tri, ctx.field(), a, b);
    LocateHint h = tri.hint[a];
    return edge_length(ctx.field(), tri.xy[a], tri.xy[b], h, 8);
  };
  int total = 0;
  // Whether an edge is long by its vertex metrics depends on its ends only, and only flips make
  // new edges (in the two triangles they change): after the first sweep, the triangles worth
  // scanning are those that had a long edge, and those a flip changed (taken in the same index
  // order, within the sweep too), which keeps the later sweeps' flips those of full scans.
  std::vector<Index> scan, next;  // sorted triangle indices (after the first sweep)
  std::vector<char> listed;
  const auto note = [&](Index t) {  // t (not yet listed) has a long edge or was changed
    if (!listed[static_cast<std::size_t>(t)]) {
      listed[static_cast<std::size_t>(t)] = 1;
      next.push_back(t);
    }
  };
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    int flips = 0;
    const bool full = sweep == 0;
    listed.assign(static_cast<std::size_t>(tri.num_tri_slots()), 0);
    next.clear();
    std::size_t pos = 0;
    for (Index t = 0;; ++t) {
      if (!full) {  // the next listed triangle (the list may grow ahead of pos)
        if (pos >= scan.size()) break;
        t = scan[pos++];
      } else if (t >= tri.num_tri_slots()) {
        break;
      }
      if (ctx.cancelled(4096)) return total + flips;
      if (!tri.alive[t]) continue;
      for (int j = 0; j < 3; ++j) {
        const Index u = tri.nbr[t][j];
        if (u == kNone || tri.constrained(t, j)) continue;
        const Index b = tri.v[t][next3(j)], c = tri.v[t][prev3(j)];
        if (!vertex_edge_longer(tri, b, c, kFillSplit)) continue;
        note(t);
        const double l = measured(b, c);
        if (l <= kFillSplit) continue;
        const Index a = tri.v[t][j], d = tri.v[u][tri.nbr_index(u, t)];
        if (!tri.flippable(t, j) || measured(a, d) >= l) continue;
        tri.flip(t, j);
        ++flips;
        note(u);
        // u, changed, is scanned later in this sweep when its index is higher (as in a full
        // scan): insert it into the rest of the list.
        if (!full && u > t) {
          const auto rest = scan.begin() + static_cast<std::ptrdiff_t>(pos);
          const auto at = std::lower_bound(rest, scan.end(), u);
          if (at == scan.end() || *at != u) scan.insert(at, u);
        }
        break;  // t changed
      }
    }
    total += flips;
    if (flips == 0) break;
    std::sort(next.begin(), next.end());
    scan.swap(next);
  }
  return total;
}

}  // namespace amesh::gen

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

namespace amesh::gen {

int flip_flat_triangles(Tri& tri, int max_sweeps) {
  // Twice the area over the longest edge squared, computed as a reader of the written mesh
  // computes the area: (b - a) x (c - a) in doubles, in the stored vertex order.
  const auto flatness = [&](Index a, Index b, Index c) {
    const Vec2 pa = tri.xy[a], pb = tri.xy[b], pc = tri.xy[c];
    const double cr = (pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x);
    const double l2 = std::max({norm2(pb - pa), norm2(pc - pb), norm2(pa - pc)});
    return l2 > 0 ? cr / l2 : 0.0;
  };
  constexpr double kFlat = 1e-10;
  int total = 0;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    int flips = 0;
    for (Index t = 0; t < tri.num_tri_slots(); ++t) {
      if (!tri.alive[t]) continue;
      const auto v = tri.v[t];
      const double f = flatness(v[0], v[1], v[2]);
      if (f > kFlat) continue;
      // The edge opposite the flat angle is the longest.
      int j = 0;
      double best = -1;
      for (int k = 0; k < 3; ++k) {
        const double l2 = norm2(tri.xy[v[prev3(k)]] - tri.xy[v[next3(k)]]);
        if (l2 > best) {
          best = l2;
          j = k;
        }
      }
      if (!tri.flippable(t, j)) continue;
      const Index u = tri.nbr[t][j];
      const Index a = v[j], b = v[next3(j)], c = v[prev3(j)];
      const Index d = tri.v[u][tri.nbr_index(u, t)];
      // After the flip t = (a, b, d) and u = (d, c, a).
      if (std::min(flatness(a, b, d), flatness(d, c, a)) <= f) continue;
      tri.flip(t, j);
      ++flips;
    }
    total += flips;
    if (flips == 0) break;
  }
  return total;
}

}  // namespace amesh::gen
