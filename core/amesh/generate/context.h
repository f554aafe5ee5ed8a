// File: amesh/generate/context.h  (internal)
//
// What every stage of the generator shares: the metric field (with the user's size clipping),
// the options, cancellation and progress.
#pragma once

#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "amesh/generate/adapt.h"
#include "amesh/metric/metric_field.h"

namespace amesh::gen {

// Results of metric-length walks along rays, by their exact inputs (bit patterns): the
// generator places a point from the same vertex in the same direction again (requests of one
// vertex whose normals snap to the same eigenvector, and the next generation's requests), and
// the walk, a pure function of these inputs, would measure the same again. Direct-mapped, so
// bounded in memory; a miss just walks.
class WalkMemo {
 public:
  struct Key {
    Vec2 s, d;
    double tmax, target;
    std::int32_t hint;
  };
  bool find(const Key& k, double* t, bool* reached) const {
    if (slots_.empty()) return false;
    const Entry& e = slots_[slot(k)];
    if (!e.used || !same(e.key, k)) return false;
    *t = e.t;
    *reached = e.reached;
    return true;
  }
  void put(const Key& k, double t, bool reached) {
    if (slots_.size() < kMaxSlots && ++puts_ > slots_.size()) grow();
    slots_[slot(k)] = {k, t, reached, true};
  }

 private:
  // Grows with use (small meshes allocate little), up to 64k slots (4.7 MB).
  static constexpr std::size_t kMaxSlots = std::size_t{1} << 16;
  void grow() {
    std::vector<Entry> old = std::move(slots_);
    slots_.assign(old.empty() ? 1024 : 2 * old.size(), Entry{});
    for (const Entry& e : old)
      if (e.used) slots_[slot(e.key)] = e;
  }
  struct Entry {
    Key key{};
    double t = 0;
    bool reached = false, used = false;
  };
  static std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }
  static bool same(const Key& a, const Key& b) {
    return bits(a.s.x) == bits(b.s.x) && bits(a.s.y) == bits(b.s.y) && bits(a.d.x) == bits(b.d.x) &&
           bits(a.d.y) == bits(b.d.y) && bits(a.tmax) == bits(b.tmax) &&
           bits(a.target) == bits(b.target) && a.hint == b.hint;
  }
  std::size_t slot(const Key& k) const {
    std::uint64_t h = bits(k.s.x) * 0x9E3779B97F4A7C15ULL;
    h ^= bits(k.s.y) + 0x632BE59BD9B4E019ULL + (h << 6) + (h >> 2);
    h ^= bits(k.d.x) * 0xff51afd7ed558ccdULL;
    h ^= bits(k.d.y) * 0xc4ceb9fe1a85ec53ULL;
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
    return static_cast<std::size_t>(h) & (slots_.size() - 1);
  }
  std::vector<Entry> slots_;
  std::size_t puts_ = 0;
};

class Context {
 public:
  Context(const MetricField& field, const AdaptOptions& options, const ProgressFn& progress,
          const CancelFn& cancel)
      : field_(field), options_(options), progress_(progress), cancel_(cancel) {}

  // The metric at p (clipped to the options' hmin/hmax when set). A tensor that is not finite
  // and positive definite is refused: the first such point is kept (bad_metric()), the
  // generator stops as when cancelled, and an isotropic unit metric stands in meanwhile.
  Metric2 metric(Vec2 p, LocateHint& hint) const {
    Metric2 m = field_.at(p, hint);
    if (options_.hmin > 0 || options_.hmax > 0) m = m.clipped(options_.hmin, options_.hmax);
    // Positive diagonal and a positive finite determinant (NaN fails every comparison; an
    // infinite entry makes the determinant infinite or NaN). Metric2::is_spd() is the same test
    // out of line, with the compensated determinant (an fma call per evaluation on a build
    // without FMA): +3% of adapt()'s instructions on chi, against +1.1% here.
    const double det = m.m11() * m.m22() - m.m12() * m.m12();
    const bool spd =
        m.m11() > 0 && m.m22() > 0 && det > 0 && det <= std::numeric_limits<double>::max();
    if (!spd) [[unlikely]] {
      if (!bad_metric_) bad_at_ = p;
      bad_metric_ = true;
      return Metric2::isotropic(1.0);
    }
    return m;
  }
  // True (with the point in *at) when the field gave a tensor metric() refused.
  bool bad_metric(Vec2* at) const {
    if (bad_metric_ && at) *at = bad_at_;
    return bad_metric_;
  }
  const MetricField& field() const { return field_; }
  // Scratch of place_point() (see WalkMemo).
  WalkMemo& walk_memo() { return walk_memo_; }
  const AdaptOptions& options() const { return options_; }

  // Polls the cancellation predicate at most every `stride` calls; true = stop.
  bool cancelled(int stride = 64) {
    if (cancelled_ || bad_metric_) return true;
    if (!cancel_) return false;
    if (++poll_ % stride != 0) return false;
    cancelled_ = cancel_();
    return cancelled_;
  }
  bool was_cancelled() const { return cancelled_; }
  void progress(std::string_view stage, double fraction, std::int64_t vertices) const {
    if (progress_) progress_(Progress{stage, fraction, vertices});
  }

 private:
  const MetricField& field_;
  const AdaptOptions& options_;
  const ProgressFn& progress_;
  const CancelFn& cancel_;
  std::uint64_t poll_ = 0;
  bool cancelled_ = false;
  mutable bool bad_metric_ = false;
  mutable Vec2 bad_at_{0, 0};
  WalkMemo walk_memo_;
};

}  // namespace amesh::gen
