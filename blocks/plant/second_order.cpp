// plant.second_order: the lumped stage dynamics of Eq. (3.4).
#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// x'' + 2ζωn·x' + ωn²·x = gain·ωn²·u (Eq. 3.4), states (y, dy) = (x, x'). The outputs are
/// states, so there is no feedthrough from u: a plant never closes an algebraic loop.
class SecondOrderPlant final : public Block {
 public:
  static BlockDescription description();
  explicit SecondOrderPlant(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;
  bool linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const override;

 private:
  double wn_;
  double zeta_;
  double gain_;
  double y0_;
  double dy0_;
  double wn2_;          // ωn²
  double two_zeta_wn_;  // 2ζωn
};

namespace {
const NumberParam kWn = Param::number("wn", "rad/s", "natural frequency ωn").positive().required();
const NumberParam kZeta = Param::number("zeta", "1", "damping ratio ζ").non_negative().required();
const NumberParam kGain =
    Param::number("gain", "m/V", "static gain (y per unit u at steady state)").defaults_to(1.0);
const NumberParam kY0 = Param::number("y0", "m", "initial displacement").defaults_to(0.0);
const NumberParam kDy0 = Param::number("dy0", "m/s", "initial velocity").defaults_to(0.0);
}  // namespace

BlockDescription SecondOrderPlant::description() {
  return BlockDescription{"plant.second_order",
                          "Second-order stage: x'' + 2ζωn x' + ωn² x = gain·ωn²·u (Eq. 3.4)."}
      .input("u", 1, "V", "drive (e.g. the actuator voltage)", /*feedthrough=*/false)
      .output("y", 1, "m", "displacement x")
      .output("dy", 1, "m/s", "velocity x'")
      .param(kWn)
      .param(kZeta)
      .param(kGain)
      .param(kY0)
      .param(kDy0);
}

SecondOrderPlant::SecondOrderPlant(const BlockArgs& args)
    : Block(args),
      wn_(kWn.read(args)),
      zeta_(kZeta.read(args)),
      gain_(kGain.read(args)),
      y0_(kY0.read(args)),
      dy0_(kDy0.read(args)) {
  wn2_ = wn_ * wn_;
  two_zeta_wn_ = 2.0 * zeta_ * wn_;
  declare_continuous_state(2);
  set_sample_time(SampleTime::continuous());
}

void SecondOrderPlant::initialize(double* x0) {
  x0[0] = y0_;
  x0[1] = dy0_;
}

void SecondOrderPlant::output(const Context& ctx) const {
  const double* x = state(ctx);
  out(0)[0] = x[0];
  out(1)[0] = x[1];
}

void SecondOrderPlant::derivatives(const Context& ctx, double* dxdt) const {
  const double* x = state(ctx);
  const double u = in(0)[0];
  dxdt[0] = x[1];
  // Eq. (3.4) solved for x''.
  dxdt[1] = wn2_ * (gain_ * u - x[0]) - two_zeta_wn_ * x[1];
}

bool SecondOrderPlant::linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const {
  // Eq. (3.4) in state form, x = (y, dy).
  a->resize(2, 2);
  *a << 0.0, 1.0, -wn2_, -two_zeta_wn_;
  b->resize(2, 1);
  *b << 0.0, wn2_ * gain_;
  return true;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::SecondOrderPlant);
