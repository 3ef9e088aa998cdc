// Shared math of the Prandtl–Ishlinskii (PI) family (dissertation §2.2): the (modified) play
// operator, a bank of weighted plays with frozen-memory evaluation, the analytic inverse
// parameters of Eq. (2.5) and the exact numerical inverse. Not a block.
//
// Notation: input x (V), operator states z_i (V), thresholds r_i (V), descending factors η_i,
// weights w_i (output unit per V: the paper's µm/V give y in µm).
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "framework/parameter.hpp"
#include "framework/parameter_handle.hpp"

namespace piezosim::hysteresis {

/// One modified play, Eq. (2.3) with ERRATA 1: the operator's own state z_prev is fed back
/// (not the weighted output). η = 1 is the classical play of Eq. (2.1); η = 0 the one-sided
/// play max(x − r, min(x, z)) (ERRATA 2).
inline double modified_play(double x, double r, double eta, double z_prev) {
  return std::max(x - r, std::min(x + eta * r, z_prev));
}

/// Inverse parameters of Eq. (2.5) for thresholds sorted increasingly with r_0 = 0:
///   w'_0 = 1/w_0,  w'_i = −w_i / (W_i W_{i−1}),  r'_i = Σ_{j≤i} w_j (r_i − r_j),
/// with W_i = Σ_{j≤i} w_j. r'_i is the output of the virgin curve at x = r_i.
struct PiInverseParameters {
  std::vector<double> weights;     ///< w'_i, V per output unit
  std::vector<double> thresholds;  ///< r'_i, output unit
};
PiInverseParameters pi_inverse_parameters(const std::vector<double>& thresholds,
                                          const std::vector<double>& weights);

/// Descending factors of an inverse of the Eq. (2.5) form that matches the direct operator's
/// descending branches as well (docs/hysteresis.md, "The inverse with non-uniform η"):
///   η'_i = D_i / r'_i − 1,  D_i = Σ_{j≤i} w_j (d_i − d_j),  d_i = (1 + η_i) r_i,
/// (η'_0 = 1, it has no effect). Exact for every input history when d_i increases with i;
/// equal to η_i when η is uniform. Not used by the blocks (method "analytic" keeps the paper's
/// η' = η); offered for comparisons.
std::vector<double> pi_inverse_descending_factors(const std::vector<double>& thresholds,
                                                  const std::vector<double>& weights,
                                                  const std::vector<double>& eta);

/// Initial states of the Eq. (2.5) inverse for direct initial states z0 (ERRATA 4):
///   z'_i = Σ_{j≤i} w_j z0_i + Σ_{j>i} w_j z0_j   (0 for a zero direct state).
std::vector<double> pi_inverse_initial_states(const std::vector<double>& weights,
                                              const std::vector<double>& initial_states);

/// A bank of n weighted modified plays y = Σ w_i z_i with fixed-size storage.
class PlayBank {
 public:
  PlayBank() = default;
  PlayBank(std::vector<double> thresholds, std::vector<double> eta, std::vector<double> weights,
           std::vector<double> initial_states);

  int size() const { return static_cast<int>(r_.size()); }
  /// Output for input x with the committed states (the states are not changed).
  double output(double x) const {
    double y = 0.0;
    for (std::size_t i = 0; i < r_.size(); ++i)
      y += w_[i] * modified_play(x, r_[i], eta_[i], z_[i]);
    return y;
  }
  /// Accepts input x into the states.
  void commit(double x) {
    for (std::size_t i = 0; i < r_.size(); ++i) z_[i] = modified_play(x, r_[i], eta_[i], z_[i]);
  }
  void reset() { z_ = z0_; }

  /// The input x with output(x) = y (states frozen). Requires thresholds[0] = 0, w_0 > 0 and
  /// w_i ≥ 0 (then output(·) is continuous, piecewise linear and strictly increasing). Exact
  /// up to rounding: the piece containing the root is located among the 2n break points
  /// z_i + r_i, z_i − η_i r_i (sorted into allocation-free scratch) and solved linearly.
  double solve_input(double y) const;

  const std::vector<double>& states() const { return z_; }
  const std::vector<double>& thresholds() const { return r_; }
  const std::vector<double>& eta() const { return eta_; }
  const std::vector<double>& weights() const { return w_; }

 private:
  std::vector<double> r_, eta_, w_, z0_, z_;
  mutable std::vector<double> breaks_;  // scratch of size 2n for solve_input
};

/// Reads the PI family's list parameters: `thresholds` and `weights` of equal length n ≥ 1,
/// optional `eta` (length 1 = common, or n; when `has_eta` is false every η = 1) and optional
/// `initial_states` (length 1 or n; default 0). Throws ParameterError on a length mismatch.
struct PiParameters {
  std::vector<double> thresholds, weights, eta, initial_states;
};
PiParameters read_pi_parameters(const Parameters& params, bool has_eta);

/// Shared parameter handles, so that every PI block documents them identically and
/// read_pi_parameters reads them through the same handles.
const NumbersParam& thresholds_param();
const NumbersParam& weights_param();
const NumbersParam& eta_param();
const NumbersParam& initial_states_param();

}  // namespace piezosim::hysteresis
