// trajectory.constant: a constant value, a number or a vector.
#pragma once

#include <vector>

#include "blocks/trajectory/trajectory_source.hpp"

namespace piezosim::blocks {

/// y = value, dy = ddy = 0. Its sample time is constant: the engine may evaluate it once.
class ConstantTrajectory final : public TrajectorySource {
 public:
  static BlockDescription description();
  explicit ConstantTrajectory(const BlockArgs& args);

  void output(const Context& ctx) const override;

 private:
  std::vector<double> value_;
};

}  // namespace piezosim::blocks
