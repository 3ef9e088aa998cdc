// hysteresis.bouc_wen: the Bouc–Wen hysteresis model (continuous state), for rate-dependent
// comparisons with the static operators.
#pragma once

#include "framework/block.hpp"

namespace piezosim::blocks {

/// The piezo form of the Bouc–Wen model (e.g. Low & Guo 2009):
///   y = d·u − h,
///   dh/dt = α d u̇ − β |u̇| |h|^{n−1} h − γ u̇ |h|^n,
/// with u̇ taken from the required input `du` (trajectory blocks provide it as their `dy`
/// output; the model cannot differentiate its input itself). `du` has no feedthrough (y does
/// not depend on it); the state h is continuous. Because dh/dt is proportional to u̇, the loop
/// y(u) does not depend on the rate — rate dependence enters once the block is combined with
/// stage dynamics. For n = 1, β + γ > 0 and a rising input, h → α d/(β + γ) (1 − e^{−(β+γ)Δu}).
class BoucWen final : public Block {
 public:
  static BlockDescription description();
  explicit BoucWen(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;

 private:
  double d_, alpha_, beta_, gamma_, n_, h0_;
};

}  // namespace piezosim::blocks
