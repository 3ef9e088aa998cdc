// supervisor.switching: the supervisory switch between two controllers of Chapter 4,
// Eq. (4.1)–(4.8).
#include <cmath>
#include <cstdint>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// At each hit k, with T the period:
///   e_k = r_k − y_k,   ė_k = (e_k − e_{k−1})/T   (ė_0 = 0: nothing to difference at the first)
/// Eq. (4.1), the switching rule, with mode 1 the controller for continuous tracking (the
/// robust adaptive one in the paper) and mode 2 the one for steps (the PID):
///   mode 1 → 2 when |ė_k| > e_dtr   (a jump of the reference)
///   mode 2 → 1 when |e_k| ≤ e_tr    (the step is tracked)
/// At a switch at hit k = t_si the supervisor holds v(t_si) = u_{k−1}, the control the DAC holds
/// at the switching instant (its own last output), and from that hit on outputs
///   u_k = v(t_si) + u_mode,k                                          Eq. (4.5)–(4.7)
/// The condition t_si < t of (4.5)–(4.7) is met by the interval (t_k, t_{k+1}) on which the
/// held u_k acts: the controller taking over answers at the hit that saw the jump (4.1), not
/// one period later. It restarts on the rising edge of its `active` input (its integrals reset,
/// its position origin moved to x(t_si)) and outputs the increment v_i(t_i) of (4.5), which at
/// t_i = 0⁺ is not 0 (the PID's kp·e + kd·ė, Eq. 4.6): u jumps at a switch as the paper's law
/// does. At t = 0 the initial mode's controller is in charge in the original coordinates with
/// v = 0 held.
///
/// `mode`, `active1` and `active2` depend on r and y only, and `u` on u1 and u2 (and on r, y
/// through the decision): the loop controller → u1 → supervisor → active1 → controller passes
/// through the supervisor on two independent paths, so it is no algebraic loop.
class Switching final : public Block {
 public:
  static BlockDescription description();
  explicit Switching(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void update(const Context& ctx) override;

 private:
  /// What hit k decides from r, y and the stored state of hit k − 1.
  struct Decision {
    double error;
    int mode;
    bool switched;
    double held;  // v(t_si) from this hit on
  };
  Decision decide() const;
  double control(const Decision& d) const;
  void write_mode(int mode) const;

  double e_tr_;   // m
  double e_dtr_;  // m/s
  int initial_mode_;
  double inverse_period_ = 0.0;  // 1/T, 1/s
  int mode_ = 1;                 // the mode of hit k − 1
  double error_ = 0.0;           // e_{k−1}
  double held_ = 0.0;            // v(t_si) of the last switch
  double u_ = 0.0;               // u_{k−1}
  bool first_hit_ = true;
};

namespace {
constexpr int kR = 0;
constexpr int kY = 1;
constexpr int kU1 = 2;
constexpr int kU2 = 3;
constexpr int kOutU = 0;
constexpr int kOutMode = 1;
constexpr int kOutActive1 = 2;
constexpr int kOutActive2 = 3;

const PeriodParam& kPeriod = sample_period_param();
const PeriodParam& kOffset = first_hit_offset_param();
const NumberParam kErrorThreshold =
    Param::number("e_tr", "m", "mode 2 → 1 when |e| ≤ e_tr (Eq. 4.1; 5 nm in §4.4)")
        .non_negative()
        .defaults_to(5e-9);
const NumberParam kErrorRateThreshold =
    Param::number("e_dtr", "m/s", "mode 1 → 2 when |ė| > e_dtr (Eq. 4.1; 5e-4 m/s in §4.4)")
        .non_negative()
        .defaults_to(5e-4);
const IntegerParam kInitialMode =
    Param::integer("initial_mode", "1", "the controller in charge at t = 0: 1 or 2")
        .at_least(1)
        .at_most(2)
        .defaults_to(std::int64_t{1});
}  // namespace

BlockDescription Switching::description() {
  return BlockDescription{
      "supervisor.switching",
      "Switches between a tracking controller (1) and a step controller (2) "
      "on |ė| > e_dtr and |e| ≤ e_tr: v(t_si) held plus the new one's increment "
      "(Eq. 4.1–4.8)."}
      .input("r", 1, "m", "reference x_d")
      .input("y", 1, "m", "measured position x")
      .input("u1", 1, "", "controller 1 (continuous tracking): its increment since its restart")
      .input("u2", 1, "", "controller 2 (steps): its increment since its restart")
      .output("u", 1, "", "the control v = v(t_si) + the increment of the one in charge")
      .reads({"r", "y", "u1", "u2"})
      .output("mode", 1, "1", "1.0 or 2.0: the controller in charge")
      .reads({"r", "y"})
      .output("active1", 1, "1", "1.0 while controller 1 is in charge, else 0.0")
      .reads({"r", "y"})
      .output("active2", 1, "1", "1.0 while controller 2 is in charge, else 0.0")
      .reads({"r", "y"})
      .param(kPeriod)
      .param(kOffset)
      .param(kErrorThreshold)
      .param(kErrorRateThreshold)
      .param(kInitialMode);
}

Switching::Switching(const BlockArgs& args)
    : Block(args),
      e_tr_(kErrorThreshold.read(args)),
      e_dtr_(kErrorRateThreshold.read(args)),
      initial_mode_(static_cast<int>(kInitialMode.read(args))) {
  inverse_period_ = 1.0 / kPeriod.read(args).to_double();
  set_sample_time(SampleTime::discrete(kPeriod.read(args), kOffset.read(args)));
}

void Switching::initialize(double* x0) {
  (void)x0;
  mode_ = initial_mode_;
  error_ = 0.0;
  held_ = 0.0;
  u_ = 0.0;
  first_hit_ = true;
  if (double* u = out(kOutU)) u[0] = 0.0;
  write_mode(mode_);
}

Switching::Decision Switching::decide() const {
  Decision d{};
  d.error = in(kR)[0] - in(kY)[0];
  const double rate = first_hit_ ? 0.0 : (d.error - error_) * inverse_period_;
  d.mode = mode_;
  // Eq. (4.1): a jump shows as a large backward difference of e; the step is over when e is
  // back near zero.
  if (mode_ == 1 && std::abs(rate) > e_dtr_) d.mode = 2;
  if (mode_ == 2 && std::abs(d.error) <= e_tr_) d.mode = 1;
  d.switched = d.mode != mode_;
  d.held = d.switched ? u_ : held_;
  return d;
}

double Switching::control(const Decision& d) const {
  // Eq. (4.6)/(4.7): v(t_si) plus the increment of the controller in charge, at the switch
  // hit too (its output is held over t_si < t < t_si + T).
  return d.held + in(d.mode == 1 ? kU1 : kU2)[0];
}

void Switching::write_mode(int mode) const {
  if (double* m = out(kOutMode)) m[0] = static_cast<double>(mode);
  if (double* a = out(kOutActive1)) a[0] = mode == 1 ? 1.0 : 0.0;
  if (double* a = out(kOutActive2)) a[0] = mode == 2 ? 1.0 : 0.0;
}

void Switching::output(const Context& ctx) const {
  (void)ctx;
  // Called once per evaluation group: first (mode, active) before the controllers, then (u)
  // after them. Both calls decide the same, from r, y and the state of hit k − 1.
  const Decision d = decide();
  write_mode(d.mode);
  out(kOutU)[0] = control(d);
}

void Switching::update(const Context& ctx) {
  (void)ctx;
  const Decision d = decide();
  u_ = control(d);
  held_ = d.held;
  mode_ = d.mode;
  error_ = d.error;
  first_hit_ = false;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Switching);
