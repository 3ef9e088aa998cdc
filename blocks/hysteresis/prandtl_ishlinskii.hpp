// hysteresis.prandtl_ishlinskii: the classical Prandtl–Ishlinskii operator, Eq. (2.1)–(2.2).
#pragma once

#include "blocks/hysteresis/play_operator.hpp"
#include "framework/block.hpp"

namespace piezosim::blocks {

/// y = Σ_i w_i z_i with the classical plays z_i(k) = max{u − r_i, min{u + r_i, z_i(k−1)}}
/// (Eq. (2.1)–(2.2) with ERRATA 1: each weight multiplies its operator's own state; the fed-back
/// value is z_i, not the weighted output). Static and rate independent: direct feedthrough,
/// inherited sample time; output() reads the committed states, commit() accepts the input.
class PrandtlIshlinskii final : public Block {
 public:
  static BlockDescription description();
  explicit PrandtlIshlinskii(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void commit(const Context& ctx) override;

  const hysteresis::PlayBank& bank() const { return bank_; }

 private:
  hysteresis::PlayBank bank_;
};

}  // namespace piezosim::blocks
