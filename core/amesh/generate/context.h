// File: amesh/generate/context.h  (internal)
//
// What every stage of the generator shares: the metric field (with the user's size clipping),
// the options, cancellation and progress.
#pragma once

#include <cstdint>
#include <limits>
#include <string_view>

#include "amesh/generate/adapt.h"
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
};

}  // namespace amesh::gen
