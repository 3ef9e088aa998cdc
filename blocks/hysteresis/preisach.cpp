// hysteresis.preisach: the discretised (classical) Preisach operator on a threshold grid.
#include <algorithm>
#include <vector>

#include "framework/block.hpp"
#include "framework/error.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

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

namespace {
// The grid's limit: the prefix sums hold n(n+1)/2 doubles (4096 levels: 8.4 M, 67 MB) and every
// evaluation walks the n rows; a typo of 10^6 levels (4 TB) is refused before anything is built.
constexpr std::size_t kMaxThresholds = 4096;

const NumbersParam kThresholds =
    Param::numbers("thresholds", "V",
                   "grid of switching values, strictly increasing: relay (i, j) "
                   "switches on at u ≥ thresholds[i], off at u ≤ thresholds[j]")
        .non_empty()
        .required();
const MatrixParam kWeights =
    Param::matrix("weights", "m",
                  "n×n relay weights μ_ij (row i: up threshold, column j: down "
                  "threshold); only j ≤ i is used, the rest must be 0")
        .non_empty()
        .required();
}  // namespace

BlockDescription Preisach::description() {
  return BlockDescription{"hysteresis.preisach",
                          "Discretised Preisach operator: 0/1 relays on a threshold grid with a "
                          "lower-triangular weight matrix."}
      .input("u", 1, "V", "operator input (voltage)")
      .output("y", 1, "m", "Σ μ_ij γ_ij (in the weights' unit, e.g. µm)")
      .param(kThresholds)
      .param(kWeights)
      .plot_as("hysteresis");
}

Preisach::Preisach(const BlockArgs& args) : Block(args) {
  const std::vector<double>& thresholds = kThresholds.read(args);
  if (thresholds.size() > kMaxThresholds) {
    throw kThresholds.error(
        "a grid of " + std::to_string(thresholds.size()) + " × " +
            std::to_string(thresholds.size()) + " relays is larger than the limit of " +
            std::to_string(kMaxThresholds) + " × " + std::to_string(kMaxThresholds),
        "use fewer thresholds: the discretised operator converges with the grid (tens to "
        "hundreds of levels)");
  }
  thresholds_ = thresholds;
  const Eigen::MatrixXd& mu = kWeights.read(args);
  const int n = static_cast<int>(thresholds_.size());
  for (int i = 1; i < n; ++i) {
    if (!(thresholds_[i] > thresholds_[i - 1])) {
      throw kThresholds.error(
          "must be strictly increasing",
          "element " + std::to_string(i) + " is not larger than element " + std::to_string(i - 1));
    }
  }
  if (mu.rows() != n || mu.cols() != n) {
    throw kWeights.error("must be " + std::to_string(n) + "×" + std::to_string(n) +
                         " (one row and one column per threshold), got " +
                         std::to_string(mu.rows()) + "×" + std::to_string(mu.cols()));
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (mu(i, j) != 0.0) {
        throw kWeights.error("entry (" + std::to_string(i) + ", " + std::to_string(j) +
                                 ") is above the diagonal (α < β) but not 0",
                             "a relay needs α_i ≥ β_j: put the weights in the lower triangle");
      }
    }
  }
  row_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    row_[static_cast<std::size_t>(i)] = prefix_.size();
    double s = 0.0;
    prefix_.push_back(0.0);
    for (int j = 0; j <= i; ++j) {
      s += mu(i, j);
      prefix_.push_back(s);
    }
  }
  counts_.assign(static_cast<std::size_t>(n), 0);
  scratch_.assign(static_cast<std::size_t>(n), 0);
  set_needs_commit();
}

void Preisach::initialize(double* x0) {
  (void)x0;
  std::fill(counts_.begin(), counts_.end(), 0);  // negative saturation: every relay off
}

double Preisach::evaluate(double u, int* counts) const {
  const auto n = static_cast<int>(thresholds_.size());
  // Rows i < k_up have α_i ≤ u: every relay of the row is on.
  const int k_up = static_cast<int>(std::upper_bound(thresholds_.begin(), thresholds_.end(), u) -
                                    thresholds_.begin());
  // Relays with β_j ≥ u switch off: only j < k_down (β_j < u) can stay on.
  const int k_down = static_cast<int>(std::lower_bound(thresholds_.begin(), thresholds_.end(), u) -
                                      thresholds_.begin());
  double y = 0.0;
  for (int i = 0; i < n; ++i) {
    const int c = i < k_up ? i + 1 : std::min(counts_[static_cast<std::size_t>(i)], k_down);
    counts[i] = c;
    y += prefix_[row_[static_cast<std::size_t>(i)] + static_cast<std::size_t>(c)];
  }
  return y;
}

void Preisach::output(const Context& ctx) const {
  (void)ctx;
  out(0)[0] = evaluate(in(0)[0], scratch_.data());
}

void Preisach::commit(const Context& ctx) {
  (void)ctx;
  evaluate(in(0)[0], scratch_.data());
  counts_.swap(scratch_);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Preisach);
