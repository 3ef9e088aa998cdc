// hysteresis.creep: a multi-time-constant creep operator (§1.1.6: the slow, roughly
// logarithmic drift of a piezo after a step).
#include <vector>

#include "framework/block.hpp"
#include "framework/error.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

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

namespace {
const NumberParam kGain =
    Param::number("gain", "1", "instantaneous gain (output per input unit)").defaults_to(1.0);
const NumbersParam kCreepGains =
    Param::numbers("creep_gains", "1", "c_k: creep amplitude of each lag (output per input unit)")
        .non_empty()
        .required();
const NumbersParam kTimeConstants =
    Param::numbers("time_constants", "s", "τ_k of each lag, one per creep gain")
        .positive()
        .non_empty()
        .required();
const NumberParam kInitialInput =
    Param::number("initial_input", "", "the input the stage has rested at before t = 0 (z_k(0))")
        .defaults_to(0.0);
}  // namespace

BlockDescription Creep::description() {
  return BlockDescription{"hysteresis.creep",
                          "Creep operator: instantaneous gain plus a sum of first-order lags, "
                          "y = gain·u + Σ c_k z_k, dz_k/dt = (u − z_k)/τ_k."}
      .input("u", 1, "", "input (a voltage, or a hysteresis operator's output)")
      .output("y", 1, "", "output (the unit of gain·u)")
      .param(kGain)
      .param(kCreepGains)
      .param(kTimeConstants)
      .param(kInitialInput)
      .plot_as("hysteresis");
}

Creep::Creep(const BlockArgs& args)
    : Block(args),
      gain_(kGain.read(args)),
      c_(kCreepGains.read(args)),
      tau_(kTimeConstants.read(args)),
      u0_(kInitialInput.read(args)) {
  if (tau_.size() != c_.size()) {
    throw kTimeConstants.error("has " + std::to_string(tau_.size()) +
                                   " values but `creep_gains` has " + std::to_string(c_.size()),
                               "give one time constant per creep gain");
  }
  declare_continuous_state(static_cast<int>(c_.size()));
  set_sample_time(SampleTime::continuous());
}

void Creep::initialize(double* x0) {
  for (std::size_t k = 0; k < c_.size(); ++k) x0[k] = u0_;
}

void Creep::output(const Context& ctx) const {
  const double* z = state(ctx);
  double y = gain_ * in(0)[0];
  for (std::size_t k = 0; k < c_.size(); ++k) y += c_[k] * z[k];
  out(0)[0] = y;
}

void Creep::derivatives(const Context& ctx, double* dxdt) const {
  const double* z = state(ctx);
  const double u = in(0)[0];
  for (std::size_t k = 0; k < c_.size(); ++k) dxdt[k] = (u - z[k]) / tau_[k];
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Creep);
