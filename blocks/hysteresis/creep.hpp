// hysteresis.creep: a multi-time-constant creep operator (§1.1.6: the slow, roughly
// logarithmic drift of a piezo after a step).
#pragma once

#include <vector>

#include "framework/block.hpp"

namespace piezosim::blocks {

/// A linear creep operator: an instantaneous part and a sum of first-order lags,
///   y = gain·u + Σ_k c_k z_k,   dz_k/dt = (u − z_k)/τ_k,
/// i.e. G(s) = gain + Σ_k c_k/(τ_k s + 1) (a chain of Kelvin–Voigt elements). The step
/// response to a step of height U from rest is U (gain + Σ_k c_k (1 − e^{−t/τ_k})); the DC
/// gain is gain + Σ c_k. Logarithmic creep y ≈ y_0 (1 + c log10 t) is approximated over a
/// span of decades by time constants spaced one per decade with equal c_k: each decade then
/// adds ≈ c_k·U (see docs/hysteresis.md). Place it after a hysteresis operator (input in
/// that operator's output unit) or directly on the voltage. Continuous state, one per lag.
class Creep final : public Block {
 public:
  static BlockDescription description();
  explicit Creep(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;

 private:
  double gain_;
  std::vector<double> c_;
  std::vector<double> tau_;
  double u0_;
};

}  // namespace piezosim::blocks
