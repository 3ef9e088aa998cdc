// trajectory.multisine: y = offset + Σ_i amplitudes[i]·sin(2π·frequencies[i]·t + phases[i]).
#pragma once

#include <vector>

#include "blocks/trajectory/trajectory_source.hpp"

namespace piezosim::blocks {

class MultisineTrajectory final : public TrajectorySource {
 public:
  static BlockDescription description();
  explicit MultisineTrajectory(const BlockArgs& args);

  void output(const Context& ctx) const override;

 private:
  std::vector<double> amplitudes_;
  std::vector<double> omegas_;  // rad/s
  std::vector<double> phases_;
  double offset_;
};

}  // namespace piezosim::blocks
