// hysteresis.modified_pi_inverse: the inverse of the modified PI operator, Eq. (2.5), built
// from the direct operator's parameters; analytic (the paper's) or exact (numerical).
#pragma once

#include "blocks/hysteresis/play_operator.hpp"
#include "framework/block.hpp"

namespace piezosim::blocks {

/// Input y (the desired output of the direct operator), output u (the input that produces it).
///
/// method = "analytic": Eq. (2.5), u = Σ w'_i max{y − r'_i, min{y + η_i r'_i, z'_i}} with
///   w'_0 = 1/w_0, w'_i = −w_i/(W_i W_{i−1}), r'_i = Σ_{j≤i} w_j (r_i − r_j), W_i = Σ_{j≤i} w_j,
///   and η shared with the direct operator as the paper says. Exact on the ascending (virgin)
///   branch and for a uniform η; with non-uniform η it leaves a residual on descending branches
///   (ERRATA 3: 0.269 V on Table 2.1's first descent from 60 V). Initial states from Eq. (2.5),
///   z'_i = Σ_{j≤i} w_j z_i(0) + Σ_{j>i} w_j z_j(0) (ERRATA 4: 0 for a zero direct state).
/// method = "exact": keeps the direct operator's states and, at every evaluation, solves
///   Σ w_i max{u − r_i, min{u + η_i r_i, z_i}} = y for u with the states frozen (the sum is
///   continuous, piecewise linear and strictly increasing in u); commit() then advances the
///   states with that u. Identity to rounding for any η.
/// Both need thresholds increasing from r_0 = 0 and w_0 > 0; analytic needs every partial sum
/// W_i > 0, exact needs every w_i ≥ 0. report() writes w'_i and r'_i as metrics.
class ModifiedPrandtlIshlinskiiInverse final : public Block {
 public:
  static BlockDescription description();
  explicit ModifiedPrandtlIshlinskiiInverse(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void commit(const Context& ctx) override;
  void report(MetricSink& sink) const override;

  bool exact() const { return exact_; }
  /// Eq. (2.5) parameters computed from the direct ones (also for method = "exact").
  const hysteresis::PiInverseParameters& inverse_parameters() const { return inverse_; }

 private:
  double solve(double y) const;

  bool exact_ = false;
  hysteresis::PiInverseParameters inverse_;
  hysteresis::PlayBank analytic_;  // the Eq. (2.5) operator (method = "analytic")
  hysteresis::PlayBank direct_;    // the direct operator (method = "exact")
  // Cache of the last evaluation, so that commit() need not solve again (allocation-free).
  mutable bool cached_ = false;
  mutable double cached_y_ = 0.0;
  mutable double cached_u_ = 0.0;
};

}  // namespace piezosim::blocks
