// hysteresis.preisach: the discretised (classical) Preisach operator on a threshold grid.
#pragma once

#include <vector>

#include "framework/block.hpp"

namespace piezosim::blocks {

/// y = Σ_{j ≤ i} μ_ij γ_ij[u], a weighted sum of relays γ_ij with up-switching threshold
/// α_i = thresholds[i] and down-switching threshold β_j = thresholds[j] (α_i ≥ β_j): a relay is
/// 1 after u ≥ α_i, 0 after u ≤ β_j, unchanged in between (0/1 relays, so that the output is 0
/// in the initial state of negative saturation, all relays off). `weights` is the lower-
/// triangular grid μ (row i = α_i, column j = β_j); entries above the diagonal must be 0.
///
/// The state is the Preisach staircase: in row i the "on" relays are those with the smallest β,
/// so a count c_i per row suffices, and y = Σ_i (prefix sum of row i up to c_i). One evaluation
/// is O(n) for an n×n grid. A diagonal band μ(i, i−d) = w_d h on the half-grid
/// thresholds (k + ½)h reproduces the one-sided-play PI operator (η = 0, r_d = d h) exactly on
/// grid inputs. Static, rate independent, direct feedthrough.
class Preisach final : public Block {
 public:
  static BlockDescription description();
  explicit Preisach(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void commit(const Context& ctx) override;

 private:
  /// Relay counts per row after input u, written into `counts` (size n); returns y.
  double evaluate(double u, int* counts) const;

  std::vector<double> thresholds_;
  std::vector<double> prefix_;    // row i: prefix sums Σ_{j<c} μ_ij for c = 0..i+1
  std::vector<std::size_t> row_;  // start of row i in prefix_
  std::vector<int> counts_;       // committed staircase
  mutable std::vector<int> scratch_;
};

}  // namespace piezosim::blocks
