#include "amesh/generate/inserter.h"

#include <algorithm>
#include <cmath>

#include "amesh/common/huge_pages.h"
#include "amesh/generate/edge_measure.h"
#include "amesh/generate/reconnect.h"
#include "amesh/generate/scaffold.h"
#include "amesh/geometry/predicates.h"

namespace amesh::gen {
namespace {

// Squared distance from p to the segment [a, b] in the metric m (the flood compares it with the
// square of its reach: no root per edge).
double segment_distance2(const Metric2& m, Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = m.length2(ab);
  const double s = len2 > 0 ? std::clamp(m.dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return std::max(0.0, m.length2(p - (a + ab * s)));
}
// Distance from p to the segment [a, b], in the metric m.
double segment_distance(const Metric2& m, Vec2 p, Vec2 a, Vec2 b) {
  return std::sqrt(segment_distance2(m, p, a, b));
}

}  // namespace

Inserter::Inserter(Tri& tri, Context& ctx, AdvanceStats& stats)
    : tri_(tri), ctx_(ctx), stats_(stats) {
  mark_.reserve(tri.v.capacity());
  vstamp_.reserve(tri.xy.capacity());
  advise_huge_pages(mark_);
  advise_huge_pages(vstamp_);
}

Index Inserter::try_insert(Vec2 p, Index start, LocateHint hint_seed, double too_close,
                           double edge_close) {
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

void Inserter::clear_scaffold_near(Index x) {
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

bool Inserter::remove_scaffold_vertex(Index y) {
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

bool Inserter::try_move(Index x, Vec2 q) {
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

bool Inserter::too_near(Vec2 p, const Metric2& mp, Index t0, double limit, double edge_close) {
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

bool Inserter::wall_near(Vec2 p, const Metric2& mp, Index ia, Index ib, double limit) const {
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

}  // namespace amesh::gen
