// File: amesh/generate/context.h  (internal)
//
// What every stage of the generator shares: the metric field (with the user's size clipping),
// the options, cancellation and progress.
#pragma once

#include <chrono>
#include <cstdint>

#include "amesh/generate/adapt.h"
#include "amesh/metric/metric_field.h"

namespace amesh::gen {

class Context {
 public:
  Context(const MetricField& field, const AdaptOptions& options, const ProgressFn& progress,
          const CancelFn& cancel)
      : field_(field), options_(options), progress_(progress), cancel_(cancel) {}

  // The metric at p (clipped to the options' hmin/hmax when set).
  Metric2 metric(Vec2 p, LocateHint& hint) const {
    Metric2 m = field_.at(p, hint);
    if (options_.hmin > 0 || options_.hmax > 0) m = m.clipped(options_.hmin, options_.hmax);
    return m;
  }
  const MetricField& field() const { return field_; }
  const AdaptOptions& options() const { return options_; }

  // Polls the cancellation predicate at most every `stride` calls; true = stop.
  bool cancelled(int stride = 64) {
    if (cancelled_) return true;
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
};

}  // namespace amesh::gen
