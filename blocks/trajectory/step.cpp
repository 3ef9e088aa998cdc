#include "blocks/trajectory/step.hpp"

#include "framework/registry.hpp"

namespace piezosim::blocks {

BlockDescription StepTrajectory::description() {
  BlockDescription d;
  d.type = "trajectory.step";
  d.doc = "A step from `initial` to `final` at t = `time` (a scheduled event).";
  d.output("y", 1, "", "initial for t < time, final for t >= time")
      .output("dy", 1, "/s", "first time derivative: zero on both sides of the step")
      .output("ddy", 1, "/s^2", "second time derivative: zero")
      .param(Param::period("time", "switching instant (a number or an exact fraction \"p/q\")")
                 .non_negative()
                 .defaults_to(Rational{0, 1}))
      .param(Param::number("initial", "", "value before the step").defaults_to(0.0))
      .param(Param::number("final", "", "value from the step on").defaults_to(1.0));
  d.param(TrajectorySource::unit_param());
  return d;
}

StepTrajectory::StepTrajectory(const BlockArgs& args)
    : TrajectorySource(args),
      time_(args.params->period("time")),
      initial_(args.params->number("initial")),
      final_(args.params->number("final")) {
  set_sample_time(SampleTime::continuous());
  declare_time_event({time_, Rational{0, 1}});
}

void StepTrajectory::initialize(double* x0) {
  (void)x0;
  // A step at t = 0 is already in effect at the first output, whether or not the engine fires
  // the event at 0 before evaluating it (on_time_event is idempotent).
  switched_ = time_.is_zero();
}

void StepTrajectory::output(const Context& ctx) {
  (void)ctx;
  out(0)[0] = switched_ ? final_ : initial_;
  out(1)[0] = 0.0;
  out(2)[0] = 0.0;
}

void StepTrajectory::on_time_event(const Context& ctx) {
  (void)ctx;
  switched_ = true;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::StepTrajectory);
