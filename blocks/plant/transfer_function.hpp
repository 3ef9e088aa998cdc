// plant.transfer_function: H(s) = num(s)/den(s), realised in controllable canonical form.
#pragma once

#include <vector>

#include "framework/block.hpp"

namespace piezosim::blocks {

/// num and den list coefficients in descending powers of s. After dividing by den[0]:
///   H(s) = (b0 sⁿ + b1 sⁿ⁻¹ + … + bn) / (sⁿ + a1 sⁿ⁻¹ + … + an),
/// with num padded on the left to n + 1 coefficients. The controllable canonical form is
///   x1' = x2, …, x(n−1)' = xn,   xn' = u − (an x1 + a(n−1) x2 + … + a1 xn),
///   y = Σ_i (b(n+1−i) − b0·a(n+1−i))·x_i + b0·u,
/// since (sI − A)⁻¹B = [1, s, …, sⁿ⁻¹]ᵀ/den(s) and num(s) − b0·den(s) is the strictly proper
/// remainder. u feeds y through only when deg num = deg den (b0 ≠ 0). The state starts at 0.
class TransferFunctionPlant final : public Block {
 public:
  static BlockDescription description();
  explicit TransferFunctionPlant(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;
  bool linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const override;

 private:
  std::vector<double> a_;  // a_[i] multiplies x_{i+1} in xn': a(n−i)
  std::vector<double> c_;  // c_[i] multiplies x_{i+1} in y
  double d_ = 0.0;         // b0
};

}  // namespace piezosim::blocks
