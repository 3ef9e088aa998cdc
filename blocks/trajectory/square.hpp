// trajectory.square: offset + amplitude in the first half of each period, offset − amplitude
// in the second.
#pragma once

#include <cstdint>

#include "blocks/trajectory/trajectory_source.hpp"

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

}  // namespace piezosim::blocks
