// math.relay: an on/off switch with hysteresis, switching at zero crossings located by the solver.
#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// Two modes: off → on where u rises to `on`, on → off where u falls to `off` (off ≤ on);
/// y = on_value in the on mode, off_value in the off mode; the first mode is off unless
/// u(0) ≥ on (Simulink's Relay).
/// Fed continuously, the switches are state events: g_0 = u − on (rising) and g_1 = u − off
/// (falling) are zero crossings the solver locates, and on_zero_crossing() switches the mode
/// there, so the switching time is the crossing's to the solver's root tolerance, not rounded
/// to a step (the engine runs a solver only for a diagram with continuous states: a relay in a
/// diagram without any sees u at the instants only). Inside a solver step (trial stages) y is the
/// held mode's value, so the right-hand side stays smooth up to the crossing. At major times y
/// follows the rule
///   u ≥ on → on,  u ≤ off → off,  else the held mode
/// and commit() stores that mode: so a relay fed by a held (discrete) signal, whose jumps no
/// solver sees, switches at the instant of the jump.
class Relay final : public Block {
 public:
  static BlockDescription description();
  explicit Relay(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void commit(const Context& ctx) override;
  void zero_crossings(const Context& ctx, double* g) const override;
  void on_zero_crossing(const Context& ctx, double* x, const int* fired) override;

 private:
  bool mode_at(double u) const { return u >= on_ ? true : (u <= off_ ? false : is_on_); }

  double on_;
  double off_;
  double on_value_;
  double off_value_;
  bool is_on_ = false;
};

namespace {
const NumberParam kOn =
    Param::number("on", "", "switch-on point: on where u rises to it").required();
const NumberParam kOff =
    Param::number("off", "", "switch-off point: off where u falls to it (≤ on)").required();
const NumberParam kOnValue = Param::number("on_value", "", "output when on").defaults_to(1.0);
const NumberParam kOffValue = Param::number("off_value", "", "output when off").defaults_to(0.0);
}  // namespace

BlockDescription Relay::description() {
  return BlockDescription{"math.relay",
                          "On/off with hysteresis: on where u rises to `on`, off where it falls "
                          "to `off`; switches located as zero crossings."}
      .input("u", 1, "", "input")
      .output("y", 1, "", "on_value or off_value")
      .param(kOn)
      .param(kOff)
      .param(kOnValue)
      .param(kOffValue);
}

Relay::Relay(const BlockArgs& args)
    : Block(args),
      on_(kOn.read(args)),
      off_(kOff.read(args)),
      on_value_(kOnValue.read(args)),
      off_value_(kOffValue.read(args)) {
  if (!(off_ <= on_)) {
    throw kOff.error("must be <= `on` (the hysteresis band is [off, on])", "swap `on` and `off`");
  }
  declare_zero_crossings(2, {+1, -1});
  set_needs_commit();
}

void Relay::initialize(double* x0) {
  (void)x0;
  is_on_ = false;
}

void Relay::output(const Context& ctx) const {
  const bool on = ctx.major ? mode_at(in(0)[0]) : is_on_;
  out(0)[0] = on ? on_value_ : off_value_;
}

void Relay::commit(const Context& ctx) {
  (void)ctx;
  is_on_ = mode_at(in(0)[0]);
}

void Relay::zero_crossings(const Context& ctx, double* g) const {
  (void)ctx;
  g[0] = in(0)[0] - on_;
  g[1] = in(0)[0] - off_;
}

void Relay::on_zero_crossing(const Context& ctx, double* x, const int* fired) {
  (void)ctx;
  (void)x;
  if (fired[0] > 0) is_on_ = true;
  if (fired[1] < 0) is_on_ = false;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Relay);
