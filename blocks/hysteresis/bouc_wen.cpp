// hysteresis.bouc_wen: the Bouc–Wen hysteresis model (continuous state), for rate-dependent
// comparisons with the static operators.
#include <cmath>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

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

namespace {
constexpr int kU = 0;
constexpr int kDu = 1;
constexpr int kY = 0;
constexpr int kH = 1;
}  // namespace

namespace {
const NumberParam kD =
    Param::number("d", "m/V", "linear (piezo) gain; d·V in the output unit").required();
const NumberParam kAlpha =
    Param::number("alpha", "1", "α: scale of the hysteretic term").required();
const NumberParam kBeta = Param::number("beta", "1/V", "β (per V·m^(n−1) for n ≠ 1)").required();
const NumberParam kGamma = Param::number("gamma", "1/V", "γ (per V·m^(n−1) for n ≠ 1)").required();
const NumberParam kN = Param::number("n", "1", "exponent n ≥ 1 (sharpness of the transition)")
                           .at_least(1.0)
                           .defaults_to(1.0);
const NumberParam kH0 = Param::number("h0", "m", "initial hysteretic state h(0)").defaults_to(0.0);
}  // namespace

BlockDescription BoucWen::description() {
  return BlockDescription{"hysteresis.bouc_wen",
                          "Bouc–Wen hysteresis (continuous state): y = d·u − h, "
                          "dh/dt = α d u̇ − β|u̇||h|^(n−1) h − γ u̇ |h|^n."}
      .input("u", 1, "V", "input voltage")
      .input("du", 1, "V/s", "time derivative of u (e.g. a trajectory block's `dy`)",
             /*feedthrough=*/false)
      .output("y", 1, "m", "displacement d·u − h (in the unit of d·V, e.g. µm)")
      .output("h", 1, "m", "hysteretic state h")
      .param(kD)
      .param(kAlpha)
      .param(kBeta)
      .param(kGamma)
      .param(kN)
      .param(kH0)
      .plot_as("hysteresis");
}

BoucWen::BoucWen(const BlockArgs& args)
    : Block(args),
      d_(kD.read(args)),
      alpha_(kAlpha.read(args)),
      beta_(kBeta.read(args)),
      gamma_(kGamma.read(args)),
      n_(kN.read(args)),
      h0_(kH0.read(args)) {
  declare_continuous_state(1);
  set_sample_time(SampleTime::continuous());
}

void BoucWen::initialize(double* x0) { x0[0] = h0_; }

void BoucWen::output(const Context& ctx) const {
  const double h = state(ctx)[0];
  out(kY)[0] = d_ * in(kU)[0] - h;
  out(kH)[0] = h;
}

void BoucWen::derivatives(const Context& ctx, double* dxdt) const {
  const double h = state(ctx)[0];
  const double du = in(kDu)[0];
  const double abs_h = std::abs(h);
  const double pow_n1 = n_ == 1.0 ? 1.0 : std::pow(abs_h, n_ - 1.0);  // |h|^{n−1}
  dxdt[0] = alpha_ * d_ * du - beta_ * std::abs(du) * pow_n1 * h - gamma_ * du * pow_n1 * abs_h;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::BoucWen);
