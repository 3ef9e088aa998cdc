#include "blocks/plant/second_order.hpp"

#include "framework/registry.hpp"

namespace piezosim::blocks {

BlockDescription SecondOrderPlant::description() {
  BlockDescription d;
  d.type = "plant.second_order";
  d.doc = "Second-order stage: x'' + 2ζωn x' + ωn² x = gain·ωn²·u (Eq. 3.4).";
  d.input("u", 1, "V", "drive (e.g. the actuator voltage)", /*feedthrough=*/false)
      .output("y", 1, "m", "displacement x")
      .output("dy", 1, "m/s", "velocity x'")
      .param(Param::number("wn", "rad/s", "natural frequency ωn").positive().required())
      .param(Param::number("zeta", "1", "damping ratio ζ").non_negative().required())
      .param(Param::number("gain", "m/V", "static gain (y per unit u at steady state)")
                 .defaults_to(1.0))
      .param(Param::number("y0", "m", "initial displacement").defaults_to(0.0))
      .param(Param::number("dy0", "m/s", "initial velocity").defaults_to(0.0));
  return d;
}

SecondOrderPlant::SecondOrderPlant(const BlockArgs& args)
    : Block(args),
      wn_(args.params->number("wn")),
      zeta_(args.params->number("zeta")),
      gain_(args.params->number("gain")),
      y0_(args.params->number("y0")),
      dy0_(args.params->number("dy0")) {
  wn2_ = wn_ * wn_;
  two_zeta_wn_ = 2.0 * zeta_ * wn_;
  declare_continuous_state(2);
  set_sample_time(SampleTime::continuous());
}

void SecondOrderPlant::initialize(double* x0) {
  x0[0] = y0_;
  x0[1] = dy0_;
}

void SecondOrderPlant::output(const Context& ctx) {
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
