// A first-order creep block: y = gain·u + creep·z with dz/dt = (u − z)/tau, i.e. a step of u
// makes y jump by gain·Δu and then creep by creep·Δu with time constant tau.
#include "framework/registry.hpp"

class FirstOrderCreep : public piezosim::Block {
 public:
  static piezosim::BlockDescription description() {
    using piezosim::Param;
    return piezosim::BlockDescription{"custom.first_order_creep", "First-order creep of a stack"}
        .input("u", 1, "V", "drive voltage")
        .output("y", 1, "m", "displacement")
        .param(Param::number("gain", "m/V", "instantaneous gain").required())
        .param(Param::number("creep", "m/V", "creep gain").defaults_to(0.0))
        .param(Param::number("tau", "s", "creep time constant").positive().required());
  }
  explicit FirstOrderCreep(const piezosim::BlockArgs& a)
      : Block(a),
        gain_(a.params->number("gain")),
        creep_(a.params->number("creep")),
        tau_(a.params->number("tau")) {
    set_sample_time(piezosim::SampleTime::continuous());
    declare_continuous_state(1);
  }
  void initialize(double* x0) override { x0[0] = 0.0; }
  void output(const piezosim::Context& ctx) override {
    out(0)[0] = gain_ * in(0)[0] + creep_ * state(ctx)[0];
  }
  void derivatives(const piezosim::Context& ctx, double* dx) const override {
    dx[0] = (in(0)[0] - state(ctx)[0]) / tau_;
  }

 private:
  double gain_, creep_, tau_;
};
PZ_REGISTER_BLOCK(FirstOrderCreep);
