// trajectory.triangle: starts at `low`, rises at `rate` to `high`, falls back at `rate`, …
#include <cmath>
#include <cstdint>

#include "blocks/trajectory/event_time.hpp"
#include "blocks/trajectory/trajectory_source.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// Corners at t_k = k·(high − low)/rate (k = 1, 2, …) are scheduled events. Between corners
/// k and k+1 the output is the ramp of segment k, taken from the stored segment index, so the
/// solver stage at exactly t_{k+1} still sees segment k (it reaches the corner value) and the
/// next output after the event starts the opposite ramp.
class TriangleTrajectory final : public TrajectorySource {
 public:
  static BlockDescription description();
  explicit TriangleTrajectory(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void on_time_event(const Context& ctx) override;

 private:
  double low_;
  double high_;
  double rate_;                 // units/s
  Rational half_;               // (high − low)/rate exactly, s
  double half_seconds_;         // half_ as a double
  std::int64_t segment_ = 0;    // even: rising, odd: falling
  double segment_start_ = 0.0;  // t_segment, s
};

namespace {
const NumberParam kLow =
    Param::number("low", "", "lower corner value (the value at t = 0)").defaults_to(0.0);
const NumberParam kHigh = Param::number("high", "", "upper corner value (> low)").required();
const NumberParam kRate =
    Param::number("rate", "/s", "slope magnitude, units of y per second").positive().required();
}  // namespace

BlockDescription TriangleTrajectory::description() {
  return describe(
      "trajectory.triangle",
      "A triangle wave between `low` and `high` at slope ±`rate`; starts at `low`, rising.",
      {1, "the value", "first time derivative: +rate rising, −rate falling",
       "second time derivative: zero"},
      {kLow, kHigh, kRate});
}

TriangleTrajectory::TriangleTrajectory(const BlockArgs& args)
    : TrajectorySource(args),
      low_(kLow.read(args)),
      high_(kHigh.read(args)),
      rate_(kRate.read(args)) {
  if (!(high_ > low_)) {
    throw kHigh.error("must be greater than `low`",
                      "the wave runs between low and high; swap them or widen the span");
  }
  // The half period (high − low)/rate as an exact fraction of the decimal values the user
  // wrote, falling back to the double quotient when they have no small fraction.
  std::optional<Rational> half;
  const auto hi = Rational::from_double(std::abs(high_));
  const auto lo = Rational::from_double(std::abs(low_));
  const auto rate = Rational::from_double(rate_);
  if (hi && lo && rate) {
    std::optional<Rational> span;
    if (high_ >= 0 && low_ >= 0) {
      span = rational_sub(*hi, *lo);
    } else if (high_ >= 0) {
      span = rational_add(*hi, *lo);  // low < 0
    } else {
      span = rational_sub(*lo, *hi);  // both negative: |low| − |high|
    }
    if (span) half = rational_div(*span, *rate);
  }
  half_ = half && !half->is_zero() ? *half : event_time((high_ - low_) / rate_);
  half_seconds_ = half_.to_double();
  if (!(half_seconds_ > 0.0)) {
    throw kRate.error("gives a zero half period (high − low)/rate",
                      "use a smaller rate or a wider span");
  }
  set_sample_time(SampleTime::continuous());
  declare_time_event({half_, half_});
}

void TriangleTrajectory::initialize(double* x0) {
  (void)x0;
  segment_ = 0;
  segment_start_ = 0.0;
}

void TriangleTrajectory::output(const Context& ctx) const {
  const double ramp = rate_ * (ctx.t - segment_start_);
  if (segment_ % 2 == 0) {
    out(0)[0] = low_ + ramp;
    out(1)[0] = rate_;
  } else {
    out(0)[0] = high_ - ramp;
    out(1)[0] = -rate_;
  }
  out(2)[0] = 0.0;
}

void TriangleTrajectory::on_time_event(const Context& ctx) {
  // ctx.t is a corner t_k up to rounding: recover k rather than counting events, so a repeated
  // or initial call is harmless.
  segment_ = std::llround(ctx.t / half_seconds_);
  segment_start_ = multiple_of(half_, segment_);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::TriangleTrajectory);
