// plant.state_space: x' = A x + B u, y = C x + D u.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "framework/block.hpp"

namespace piezosim::blocks {

/// A linear time-invariant plant. With n states, m inputs and p outputs, A is n×n, B n×m,
/// C p×n and D p×m (D defaults to zero). u has width m and y width p. u feeds y through only
/// when D has a nonzero entry; otherwise the plant breaks algebraic loops.
class StateSpacePlant final : public Block {
 public:
  static BlockDescription description();
  explicit StateSpacePlant(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;
  bool linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const override;

 private:
  /// Up to this many states plus inputs, the derivative is one small product on the stack.
  static constexpr int kMaxGathered = 32;

  Eigen::MatrixXd a_;
  Eigen::MatrixXd b_;
  Eigen::MatrixXd ab_;  ///< [A B] (column-major, as Eigen stores it), for derivatives()
  Eigen::MatrixXd c_;
  Eigen::MatrixXd d_;
  std::vector<double> x0_;
  bool has_feedthrough_ = false;
};

}  // namespace piezosim::blocks
