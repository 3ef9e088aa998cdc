// metrics.tracking_error: max |e|, RMS e and max |e| relative to the reference's range.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "framework/block.hpp"

namespace piezosim::blocks {

/// e = r − y is sampled over the window t_from ≤ t ≤ t_to — at the hits of `period` when it is
/// given, otherwise at every major time of the run (the engine's commit() calls: sample hits,
/// events and accepted solver steps). A repeated call at the same instant replaces that
/// instant's sample, so each instant counts once, with its final (post-event) values.
/// Reported at the end of the run (`unit` is the unit of r and y):
///   max_abs_error      max |e|                                   [unit]
///   rms_error          sqrt(Σ e² / N)                           [unit]
///   max_error_percent  100 · max |e| / (max r − min r)           [%], NaN when r is constant
///   samples            N
/// With no sample in the window the three values are NaN.
class TrackingError final : public Block {
 public:
  static BlockDescription description();
  explicit TrackingError(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void update(const Context& ctx) override;
  void commit(const Context& ctx) override;
  void report(MetricSink& sink) const override;

 private:
  struct Accumulator {
    double max_abs = 0.0;
    double sum_sq = 0.0;
    double r_min = std::numeric_limits<double>::infinity();
    double r_max = -std::numeric_limits<double>::infinity();
    std::int64_t count = 0;
    void add(double e, double r);
  };
  void take_sample(double t);
  bool in_window(double t) const { return t >= t_from_ && t <= t_to_; }

  double t_from_;
  double t_to_;
  std::string unit_;
  bool discrete_ = false;
  Accumulator done_;          // samples before the pending instant
  bool has_pending_ = false;  // the latest instant, which a repeated call may still replace
  double pending_t_ = 0.0;
  double pending_e_ = 0.0;
  double pending_r_ = 0.0;
};

}  // namespace piezosim::blocks
