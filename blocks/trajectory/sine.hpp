// trajectory.sine: y = offset + amplitude·sin(2π·frequency·t + phase).
#pragma once

#include "blocks/trajectory/trajectory_source.hpp"

namespace piezosim::blocks {

class SineTrajectory final : public TrajectorySource {
 public:
  static BlockDescription description();
  explicit SineTrajectory(const BlockArgs& args);

  void output(const Context& ctx) override;
  /// z = [sin θ, cos θ, 1], θ = ωt + φ: S = [[0, ω, 0], [−ω, 0, 0], [0, 0, 0]];
  /// y = A z₀ + offset z₂, dy = Aω z₁, ddy = −Aω² z₀.
  bool linear_generator(Eigen::MatrixXd* s, Eigen::MatrixXd* h) const override;
  void generator_state(double t, double* z) const override;

 private:
  double amplitude_;
  double omega_;  // rad/s
  double phase_;
  double offset_;
};

}  // namespace piezosim::blocks
