// hysteresis.modified_pi: the modified Prandtl–Ishlinskii operator, Eq. (2.3)–(2.4).
#pragma once

#include "blocks/hysteresis/play_operator.hpp"
#include "framework/block.hpp"

namespace piezosim::blocks {

/// y = Σ_i w_i z_i with the modified plays z_i(k) = max{u − r_i, min{u + η_i r_i, z_i(k−1)}}:
/// Eq. (2.3) with ERRATA 1 (the weight multiplies the operator's own state), and the sum
/// Eq. (2.4) that the text references but never prints (ERRATA 2). η_i = 1 is the classical
/// operator; η_i = 0 is the one-sided play max{u − r, min{u, z}}, which is what the paper's
/// "conventional model, η = 0" computes. Static, rate independent, direct feedthrough.
class ModifiedPrandtlIshlinskii final : public Block {
 public:
  static BlockDescription description();
  explicit ModifiedPrandtlIshlinskii(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void commit(const Context& ctx) override;

  const hysteresis::PlayBank& bank() const { return bank_; }

 private:
  hysteresis::PlayBank bank_;
};

}  // namespace piezosim::blocks
