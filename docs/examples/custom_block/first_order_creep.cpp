// A first-order creep block: y = gain·u + creep·z with dz/dt = (u − z)/tau, i.e. a step of u
// makes y jump by gain·Δu and then creep by creep·Δu with time constant tau.
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace {
using piezosim::NumberParam;
using piezosim::Param;
const NumberParam kGain = Param::number("gain", "m/V", "instantaneous gain").required();
const NumberParam kCreep = Param::number("creep", "m/V", "creep gain").defaults_to(0.0);
const NumberParam kTau = Param::number("tau", "s", "creep time constant").positive().required();
}  // namespace

class FirstOrderCreep : public piezosim::Block {
 public:
  static piezosim::BlockDescription description() {
    return piezosim::BlockDescription{"custom.first_order_creep", "First-order creep of a stack"}
        .input("u", 1, "V", "drive voltage")
        .output("y", 1, "m", "displacement")
        .param(kGain)
        .param(kCreep)
        .param(kTau);
  }
  explicit FirstOrderCreep(const piezosim::BlockArgs& a)
      : Block(a), gain_(kGain.read(a)), creep_(kCreep.read(a)), tau_(kTau.read(a)) {
    set_sample_time(piezosim::SampleTime::continuous());
    declare_continuous_state(1);
  }
  void initialize(double* x0) override { x0[0] = 0.0; }
  void output(const piezosim::Context& ctx) const override {
    out(0)[0] = gain_ * in(0)[0] + creep_ * state(ctx)[0];
  }
  void derivatives(const piezosim::Context& ctx, double* dx) const override {
    dx[0] = (in(0)[0] - state(ctx)[0]) / tau_;
  }

 private:
  double gain_, creep_, tau_;
};
PZ_REGISTER_BLOCK(FirstOrderCreep);
