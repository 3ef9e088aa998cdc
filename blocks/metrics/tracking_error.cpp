// metrics.tracking_error: max |e|, RMS e and max |e| relative to the reference's range.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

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

namespace {
constexpr int kR = 0;
constexpr int kY = 1;
}  // namespace

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
const NumberParam kTFrom =
    Param::number("t_from", "s", "start of the window").non_negative().defaults_to(0.0);
const NumberParam kTTo = Param::number("t_to", "s", "end of the window (default: end of the run)")
                             .non_negative()
                             .admits_infinity()
                             .defaults_to(kInf);
const PeriodParam kPeriod = Param::period("period",
                                          "sample the error at these hits (default: every major "
                                          "time step)")
                                .positive();
const PeriodParam kOffset = Param::period("offset", "time of the first hit, with `period`")
                                .non_negative()
                                .defaults_to(Rational{0, 1});
const StringParam kUnit =
    Param::string("unit", "unit of r and y, for the reported values").defaults_to(std::string("m"));
}  // namespace

BlockDescription TrackingError::description() {
  return BlockDescription{
      "metrics.tracking_error",
      "Tracking metrics of e = r − y over [t_from, t_to]: max |e|, RMS e, max |e| in % of "
      "r's range."}
      .input("r", 1, "", "reference")
      .input("y", 1, "", "measured or plant output")
      .output("e", 1, "", "the error r − y")
      .param(kTFrom)
      .param(kTTo)
      .param(kPeriod)
      .param(kOffset)
      .param(kUnit)
      .plot_as("tracking");
}

TrackingError::TrackingError(const BlockArgs& args)
    : Block(args), t_from_(kTFrom.read(args)), t_to_(kTTo.read(args)), unit_(kUnit.read(args)) {
  if (!(t_from_ <= t_to_)) {
    throw kTTo.error("must be >= `t_from`", "the window is [t_from, t_to]");
  }
  discrete_ = kPeriod.given(args);
  if (discrete_) {
    set_sample_time(SampleTime::discrete(kPeriod.read(args), kOffset.read(args)));
  } else {
    set_sample_time(SampleTime::inherited());
    set_needs_commit();
  }
}

void TrackingError::Accumulator::add(double e, double r) {
  // No first-sample branch: r_min and r_max start at +inf and −inf (the header), max_abs at 0.
  max_abs = std::max(max_abs, std::abs(e));
  r_min = std::min(r_min, r);
  r_max = std::max(r_max, r);
  sum_sq += e * e;
  ++count;
}

void TrackingError::initialize(double* x0) {
  (void)x0;
  done_ = Accumulator{};
  has_pending_ = false;
  if (double* e = out(0); e != nullptr && discrete_) e[0] = 0.0;  // held before the first hit
}

void TrackingError::output(const Context& ctx) const {
  (void)ctx;
  if (output_needed(0)) out(0)[0] = in(kR)[0] - in(kY)[0];  // the metrics need no e signal
}

void TrackingError::take_sample(double t) {
  if (!in_window(t)) return;
  if (has_pending_ && t != pending_t_) done_.add(pending_e_, pending_r_);
  has_pending_ = true;
  pending_t_ = t;
  pending_r_ = in(kR)[0];
  pending_e_ = pending_r_ - in(kY)[0];
}

void TrackingError::update(const Context& ctx) {
  // At its hits, once per instant (the engine never updates a block twice at one instant): the
  // sample goes straight into the sums, without commit()'s replaceable pending sample.
  if (!discrete_ || !in_window(ctx.t)) return;
  const double r = in(kR)[0];
  done_.add(r - in(kY)[0], r);
}

void TrackingError::commit(const Context& ctx) {
  if (!discrete_) take_sample(ctx.t);
}

void TrackingError::report(MetricSink& sink) const {
  Accumulator all = done_;
  if (has_pending_) all.add(pending_e_, pending_r_);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool any = all.count > 0;
  const double span = all.r_max - all.r_min;
  sink.metric(name(), "max_abs_error", any ? all.max_abs : nan, unit_);
  sink.metric(name(), "rms_error",
              any ? std::sqrt(all.sum_sq / static_cast<double>(all.count)) : nan, unit_);
  sink.metric(name(), "max_error_percent", any && span > 0.0 ? 100.0 * all.max_abs / span : nan,
              "%");
  sink.metric(name(), "samples", static_cast<double>(all.count), "1");
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::TrackingError);
