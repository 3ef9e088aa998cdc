#include "blocks/hysteresis/preisach.hpp"

#include <algorithm>

#include "framework/error.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

namespace {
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
  thresholds_ = kThresholds.read(args);
  const Eigen::MatrixXd& mu = kWeights.read(args);
  const int n = static_cast<int>(thresholds_.size());
  for (int i = 1; i < n; ++i) {
    if (!(thresholds_[i] > thresholds_[i - 1])) {
      throw ParameterError(
          "thresholds", "must be strictly increasing",
          "element " + std::to_string(i) + " is not larger than element " + std::to_string(i - 1));
    }
  }
  if (mu.rows() != n || mu.cols() != n) {
    throw ParameterError("weights", "must be " + std::to_string(n) + "×" + std::to_string(n) +
                                        " (one row and one column per threshold), got " +
                                        std::to_string(mu.rows()) + "×" +
                                        std::to_string(mu.cols()));
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (mu(i, j) != 0.0) {
        throw ParameterError("weights",
                             "entry (" + std::to_string(i) + ", " + std::to_string(j) +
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
