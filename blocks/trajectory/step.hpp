// trajectory.step: `initial` before `time`, `final` from `time` on.
#pragma once

#include "blocks/trajectory/trajectory_source.hpp"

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

}  // namespace piezosim::blocks
