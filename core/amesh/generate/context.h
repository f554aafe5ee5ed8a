// File: amesh/generate/context.h  (internal)
//
// What every stage of the generator shares: the metric field (with the user's size clipping),
// the options, cancellation and progress.
#pragma once

#include <cstdint>
#include <limits>
#include <string_view>

#include "amesh/generate/adapt.h"
#include "amesh/metric/bend_limit.h"
#include "amesh/metric/metric_field.h"

namespace amesh::gen {

class Context {
 public:
  Context(const MetricField& field, const AdaptOptions& options, const ProgressFn& progress,
          const CancelFn& cancel)
      : field_(field), options_(options), progress_(progress), cancel_(cancel) {}

  // The metric at p (clipped to the options' hmin/hmax when set). A tensor that is not finite
  // and positive definite is refused: the first such point is kept (bad_metric()), the
  // generator stops as when cancelled, and an isotropic unit metric stands in meanwhile.
  // Within a BendScope, its long size is capped by that scope's turn rate.
  Metric2 metric(Vec2 p, LocateHint& hint) const {
    const Metric2 m = raw_metric(p, hint);
    if (rate_ < 0) [[unlikely]] {
      LocateHint h = hint;
      return bend_cap(m, bend_rate(field_, p, m, h));
    }
    return capped(m);
  }
  // The metric of a vertex at p: raw_metric() `m0` (of the same p) capped by the turn rate of
  // the field's directions there (AdaptOptions::bend_limit; amesh/metric/bend_limit.h, one or
  // two more evaluations), which *rate receives when it lets the cap bind near p (else 0): the
  // rate for the steps and edge measures from that vertex (a BendScope).
  Metric2 vertex_metric(Vec2 p, const Metric2& m0, const LocateHint& hint, float* rate) const {
    *rate = 0;
    if (!options_.bend_limit) return m0;
    LocateHint h = hint;
    const double r = bend_rate(field_, p, m0, h);
    bool near = false;
    const Metric2 m = bend_cap(m0, r, nullptr, &near);
    if (near) *rate = static_cast<float>(r);
    return m;
  }
  // m capped by the current BendScope's rate (m itself outside one).
  Metric2 capped(const Metric2& m) const { return rate_ > 0 ? bend_cap(m, rate_) : m; }
  // A BendScope's rate that caps each metric() by the turn rate at its own point (three
  // evaluations each): for the boundary, where few points are measured.
  static constexpr double kBendEverywhere = -1.0;
  // Caps every metric() within its lifetime by the turn rate of the vertex the measures start
  // from (a placement's source, an edge's ends), so that the steps along a bend are measured in
  // the metric the vertices have, at no evaluation of the field's bend per sample.
  class BendScope {
   public:
    BendScope(const Context& ctx, double rate) : ctx_(ctx), saved_(ctx.rate_) { ctx_.rate_ = rate; }
    ~BendScope() { ctx_.rate_ = saved_; }
    BendScope(const BendScope&) = delete;
    BendScope& operator=(const BendScope&) = delete;

   private:
    const Context& ctx_;
    double saved_;
  };
  // The metric at p without a scope's cap.
  Metric2 raw_metric(Vec2 p, LocateHint& hint) const {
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
  mutable double rate_ = 0;  // the current BendScope's turn rate (0: none)
  mutable bool bad_metric_ = false;
  mutable Vec2 bad_at_{0, 0};
};

}  // namespace amesh::gen
