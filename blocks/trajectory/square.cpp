// trajectory.square: offset + amplitude in the first half of each period, offset − amplitude
// in the second.
#include <cmath>
#include <cstdint>

#include "blocks/trajectory/event_time.hpp"
#include "blocks/trajectory/trajectory_source.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// y = offset + amplitude·sgn(sin 2πft), right-continuous: high on [k/f, k/f + 1/(2f)), low on
/// [k/f + 1/(2f), (k+1)/f). Every half period is a scheduled event; the level comes from the
/// stored half-period index.
class SquareTrajectory final : public TrajectorySource {
 public:
  static BlockDescription description();
  explicit SquareTrajectory(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void on_time_event(const Context& ctx) override;

 private:
  double amplitude_;
  double offset_;
  Rational half_;        // 1/(2f) exactly, s
  double half_seconds_;  // half_ as a double
  bool high_ = true;
};

namespace {
const NumberParam kAmplitude =
    Param::number("amplitude", "", "half the peak-to-peak swing").defaults_to(1.0);
const NumberParam kFrequency = Param::number("frequency", "Hz", "frequency").positive().required();
const NumberParam kOffset = Param::number("offset", "", "mean value").defaults_to(0.0);
}  // namespace

BlockDescription SquareTrajectory::description() {
  return describe(
      "trajectory.square",
      "A square wave: offset + amplitude for the first half of each period, offset − "
      "amplitude for the second.",
      {1, "the value (switches at every half period, a scheduled event)",
       "first time derivative: zero on both sides of every switch", "second time derivative: zero"},
      {kAmplitude, kFrequency, kOffset});
}

SquareTrajectory::SquareTrajectory(const BlockArgs& args)
    : TrajectorySource(args), amplitude_(kAmplitude.read(args)), offset_(kOffset.read(args)) {
  const double f = kFrequency.read(args);
  // 1/(2f) from the fraction the user wrote (50 Hz → 1/100 s), not from the double 0.5/f.
  std::optional<Rational> half;
  if (const auto fr = Rational::from_double(f)) half = rational_div(Rational{1, 2}, *fr);
  half_ = half && !half->is_zero() ? *half : event_time(0.5 / f);
  half_seconds_ = half_.to_double();
  if (!(half_seconds_ > 0.0)) {
    throw kFrequency.error("is too high: its half period rounds to zero");
  }
  set_sample_time(SampleTime::continuous());
  declare_time_event({half_, half_});
}

void SquareTrajectory::initialize(double* x0) {
  (void)x0;
  high_ = true;
}

void SquareTrajectory::output(const Context& ctx) const {
  (void)ctx;
  out(0)[0] = high_ ? offset_ + amplitude_ : offset_ - amplitude_;
  out(1)[0] = 0.0;
  out(2)[0] = 0.0;
}

void SquareTrajectory::on_time_event(const Context& ctx) {
  // ctx.t is k half periods up to rounding; the parity of k is the level (idempotent).
  high_ = std::llround(ctx.t / half_seconds_) % 2 == 0;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::SquareTrajectory);
