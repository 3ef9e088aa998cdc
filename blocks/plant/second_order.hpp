// plant.second_order: the lumped stage dynamics of Eq. (3.4).
#pragma once

#include "framework/block.hpp"

namespace piezosim::blocks {

/// x'' + 2ζωn·x' + ωn²·x = gain·ωn²·u (Eq. 3.4), states (y, dy) = (x, x'). The outputs are
/// states, so there is no feedthrough from u: a plant never closes an algebraic loop.
class SecondOrderPlant final : public Block {
 public:
  static BlockDescription description();
  explicit SecondOrderPlant(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;
  bool linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const override;

 private:
  double wn_;
  double zeta_;
  double gain_;
  double y0_;
  double dy0_;
  double wn2_;          // ωn²
  double two_zeta_wn_;  // 2ζωn
};

}  // namespace piezosim::blocks
