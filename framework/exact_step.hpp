// Exact discretisation of a linear block across hold intervals (issue #5).
//
// Where every input u of a block with dx/dt = A x + B u is held between two instants, its state
// after an interval T is exactly
//     x(t + T) = Φ(T) x(t) + Γ(T) u,   Φ = e^{AT},  Γ = ∫₀ᵀ e^{Aτ} dτ B,
// both read off one matrix exponential, exp([A B; 0 0]·T) = [Φ Γ; 0 I] (Van Loan). A run has
// few distinct interval lengths (the sample period, the gaps between rates), so the pairs are
// cached per interval length in ticks; advancing is then one small matrix-vector product with
// [Φ Γ] on [x; u], written out as plain loops: at the sizes of plants (2–10 states) Eigen's
// dynamic-size kernels cost more in dispatch than in arithmetic.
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
  int state_size() const { return n_; }
  /// Advances the block's slice of `x` by `ticks` (= `seconds`) with the inputs it holds now.
  void advance(double* x, std::int64_t ticks, double seconds) {
    const Transition& tr = last_ < cache_.size() && cache_[last_].ticks == ticks
                               ? cache_[last_]
                               : transition(ticks, seconds);
    apply(tr, x + block_.state_offset());
  }
  /// Distinct interval lengths seen so far (each one matrix exponential).
  std::size_t cached_intervals() const { return cache_.size(); }

 private:
  struct Transition {
    std::int64_t ticks;
    std::vector<double> phi_gamma;  ///< n × (n + m), row-major: [Φ Γ]
  };
  /// The cached pair for `ticks`, computed on first use.
  const Transition& transition(std::int64_t ticks, double seconds);
  void apply(const Transition& tr, double* state);

  Block& block_;
  Eigen::MatrixXd a_;
  Eigen::MatrixXd b_;
  int n_ = 0;  ///< states
  int m_ = 0;  ///< inputs, all ports flattened
  std::vector<Transition> cache_;
  std::size_t last_ = 0;       ///< index of the transition used last
  std::vector<double> xu_;     ///< [x; u] of the step being taken
  std::vector<const double*> u_sources_;  ///< where each entry of u is read, port by port
};

}  // namespace piezosim
