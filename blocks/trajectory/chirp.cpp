#include "blocks/trajectory/chirp.hpp"

#include <cmath>
#include <numbers>

#include "framework/registry.hpp"

namespace piezosim::blocks {

BlockDescription ChirpTrajectory::description() {
  BlockDescription d;
  d.type = "trajectory.chirp";
  d.doc =
      "A linear sweep from f0 to f1 over `duration` (a sine at f1 afterwards, phase "
      "continuous).";
  d.output("y", 1, "", "the value")
      .output("dy", 1, "/s", "first time derivative (analytic)")
      .output("ddy", 1, "/s^2", "second time derivative (analytic; jumps at t = duration)")
      .param(Param::number("amplitude", "", "peak amplitude").defaults_to(1.0))
      .param(
          Param::number("f0", "Hz", "instantaneous frequency at t = 0").non_negative().required())
      .param(Param::number("f1", "Hz", "instantaneous frequency at t = duration")
                 .non_negative()
                 .required())
      .param(Param::period("duration", "length of the sweep").positive().required())
      .param(Param::number("offset", "", "value added to the sweep").defaults_to(0.0));
  d.param(TrajectorySource::unit_param());
  return d;
}

ChirpTrajectory::ChirpTrajectory(const BlockArgs& args)
    : TrajectorySource(args),
      amplitude_(args.params->number("amplitude")),
      f0_(args.params->number("f0")),
      f1_(args.params->number("f1")),
      duration_(args.params->period("duration").to_double()),
      offset_(args.params->number("offset")) {
  sweep_rate_ = (f1_ - f0_) / duration_;
  phase_end_ = std::numbers::pi * duration_ * (f0_ + f1_);
  set_sample_time(SampleTime::continuous());
  declare_time_event({args.params->period("duration"), Rational{0, 1}});
}

void ChirpTrajectory::initialize(double* x0) {
  (void)x0;
  sweeping_ = true;  // duration > 0, so the sweep is in effect at t = 0
}

void ChirpTrajectory::output(const Context& ctx) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double t = ctx.t;
  double phase = 0.0;
  double dphase = 0.0;   // rad/s
  double ddphase = 0.0;  // rad/s²
  if (sweeping_) {
    phase = kTwoPi * (f0_ * t + 0.5 * sweep_rate_ * t * t);
    dphase = kTwoPi * (f0_ + sweep_rate_ * t);
    ddphase = kTwoPi * sweep_rate_;
  } else {
    phase = phase_end_ + kTwoPi * f1_ * (t - duration_);
    dphase = kTwoPi * f1_;
  }
  const double s = std::sin(phase);
  const double c = std::cos(phase);
  out(0)[0] = offset_ + amplitude_ * s;
  out(1)[0] = amplitude_ * dphase * c;
  out(2)[0] = amplitude_ * (ddphase * c - dphase * dphase * s);
}

void ChirpTrajectory::on_time_event(const Context& ctx) {
  (void)ctx;
  sweeping_ = false;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::ChirpTrajectory);
