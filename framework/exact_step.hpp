// Exact discretisation of a linear block across hold intervals (issue #5).
//
// Where every input u of a block with dx/dt = A x + B u is held between two instants, its state
// after an interval T is exactly
//     x(t + T) = Φ(T) x(t) + Γ(T) u,   Φ = e^{AT},  Γ = ∫₀ᵀ e^{Aτ} dτ B,
// both read off one matrix exponential, exp([A B; 0 0]·T) = [Φ Γ; 0 I] (Van Loan). A run has
// few distinct interval lengths (the sample period, the gaps between rates), so the pairs are
// cached per interval length in ticks; advancing is then two small matrix-vector products.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "framework/block.hpp"

namespace piezosim {

class ExactLinearStep {
 public:
  /// `block` must return true from linear_dynamics(); its inputs' widths must be final.
  explicit ExactLinearStep(Block& block);

  Block& block() const { return block_; }
  /// Advances the block's slice of `x` by `ticks` (= `seconds`) with the inputs it holds now.
  void advance(double* x, std::int64_t ticks, double seconds);

 private:
  struct Transition {
    std::int64_t ticks;
    Eigen::MatrixXd phi;
    Eigen::MatrixXd gamma;
  };
  const Transition& transition(std::int64_t ticks, double seconds);

  Block& block_;
  Eigen::MatrixXd a_;
  Eigen::MatrixXd b_;
  std::vector<Transition> cache_;
  Eigen::VectorXd u_;
  Eigen::VectorXd next_;
};

}  // namespace piezosim
