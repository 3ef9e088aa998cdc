// trajectory.step: `initial` before `time`, `final` from `time` on.
#include "blocks/trajectory/trajectory_source.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// A step whose switch is a scheduled time event: the output takes `final` at t = `time`
/// exactly (right-continuous), and the solver never integrates across the jump.
class StepTrajectory final : public TrajectorySource {
 public:
  static BlockDescription description();
  explicit StepTrajectory(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void on_time_event(const Context& ctx) override;

 private:
  Rational time_;
  double initial_;
  double final_;
  bool switched_ = false;  // the mode: set by the event, never by comparing t with time_
};

namespace {
const PeriodParam kTime =
    Param::period("time", "switching instant (a number or an exact fraction \"p/q\")")
        .non_negative()
        .defaults_to(Rational{0, 1});
const NumberParam kInitial = Param::number("initial", "", "value before the step").defaults_to(0.0);
const NumberParam kFinal = Param::number("final", "", "value from the step on").defaults_to(1.0);
}  // namespace

BlockDescription StepTrajectory::description() {
  return describe(
      "trajectory.step", "A step from `initial` to `final` at t = `time` (a scheduled event).",
      {1, "initial for t < time, final for t >= time",
       "first time derivative: zero on both sides of the step", "second time derivative: zero"},
      {kTime, kInitial, kFinal});
}

StepTrajectory::StepTrajectory(const BlockArgs& args)
    : TrajectorySource(args),
      time_(kTime.read(args)),
      initial_(kInitial.read(args)),
      final_(kFinal.read(args)) {
  set_sample_time(SampleTime::continuous());
  declare_time_event({time_, Rational{0, 1}});
}

void StepTrajectory::initialize(double* x0) {
  (void)x0;
  // A step at t = 0 is already in effect at the first output, whether or not the engine fires
  // the event at 0 before evaluating it (on_time_event is idempotent).
  switched_ = time_.is_zero();
}

void StepTrajectory::output(const Context& ctx) const {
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
