// control.pid: a discrete PID controller with output limits and anti-windup.
#include <limits>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// At each hit k, with T the period and e_{−1} = 0, I_{−1} = 0, D_{−1} = 0:
///   e_k = r_k − y_k
///   I_k = I_{k−1} + T·e_k                         (discretisation = "backward_euler")
///   I_k = I_{k−1} + T·(e_k + e_{k−1})/2           (discretisation = "trapezoidal")
///   D_k = (e_k − e_{k−1})/T                       (derivative_filter τ = 0)
///   D_k = (τ·D_{k−1} + e_k − e_{k−1})/(τ + T)     (τ > 0: D(s) = s/(τs + 1)·E(s) with
///                                                  s ≈ (1 − z⁻¹)/T, backward Euler)
///   u_k = clamp(kp·e_k + ki·I_k + kd·D_k, u_min, u_max)
/// Anti-windup by conditional integration (clamping): when the unclamped u_k lies above u_max
/// and the integral's increment raised ki·I (or below u_min and lowered it), the output is the
/// limit as above but the integral is not advanced: the stored I_k is I_{k−1}. With the
/// defaults (no limits, no filter, backward Euler) this is exactly
///   u_k = kp·e_k + ki·I_k + kd·(e_k − e_{k−1})/T.
/// output() computes u_k from the inputs and the stored (I, e, D) of hit k − 1; update()
/// stores those of hit k. Before the first hit u is 0.
///
/// The optional `active` input (connected to supervisor.switching's active1/active2) is the
/// restart of Chapter 4. Unconnected, the controller is always active in the original
/// coordinates: the recursion above, unchanged. Connected:
///   - while active < 0.5 the output is 0 and not used: the integral stands still, e and D
///     keep following the measurement so that ė is the true ė(t) at the restart (Eq. 4.3);
///   - at the rising edge (hit t_si) I restarts from 0, ∫_{t_si}^{t_si} e dτ (Eq. 4.4), and
///     the output is the increment v_i(0⁺) = kp·e_k + kd·D_k of Eq. (4.6): held over the
///     period t_si < t after the hit, it answers a jump at the hit that saw it;
///   - after it u_k = kp·e_k + ki·I_k + kd·D_k with I = ∫_{t_si}^t e dτ (Eq. 4.4, 4.6).
/// The new position origin x(t_si) of (4.2) leaves e = x_d − x unchanged (both shift), so the
/// PID's increment needs no origin of its own. A block already active at its first hit (the
/// one in charge at t = 0) does not restart.
class Pid final : public Block {
 public:
  static BlockDescription description();
  explicit Pid(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void update(const Context& ctx) override;

 private:
  struct Step {
    double error;  // e = r − y: with `active`, all the step depends on of this hit's inputs
    double integral;
    double derivative;
    double u;
    bool active;
  };
  /// The step of this hit from the inputs and (I, e, D) of the last; written into `s` in place
  /// (the cache), not returned, so that no copy of it sits on the hit's path.
  void compute(Step& s) const;
  /// Whether `active` reads as in charge at this hit (always, when it is unconnected).
  bool active_now() const { return active_ == nullptr || active_[0] > 0.5; }

  double period_;  // T, s
  double kp_;
  double ki_;
  double kd_;
  double tau_;                       // derivative filter time constant, s
  double inverse_period_ = 0.0;      // 1/T, 1/s
  double inverse_tau_period_ = 0.0;  // 1/(τ + T), 1/s
  double u_min_;
  double u_max_;
  bool trapezoidal_ = false;
  bool plain_ = false;       // the defaults but the gains: no limits, no filter, backward Euler, no
                             // `active` (set per run in initialize(), when the wiring is known)
  double integral_ = 0.0;    // I_{k−1}
  double error_ = 0.0;       // e_{k−1}
  double derivative_ = 0.0;  // D_{k−1}
  bool was_active_ = true;   // `active` at hit k − 1 (true before the first: no restart there)
  // The inputs' signals, resolved once per run (initialize()): a hit reads them without going
  // through the port table. active_ is null when `active` is unconnected.
  const double* r_ = nullptr;
  const double* y_ = nullptr;
  const double* active_ = nullptr;
  // A cache, not state: the step output() computed (with the e and `active` it saw), so that
  // update() at the same hit need not compute it again. update() uses it only when e and
  // `active` are still those (a trial-stage or repeated output() in between cannot leave a
  // stale step behind).
  mutable Step pending_{};
  mutable bool has_pending_ = false;
};

namespace {
constexpr int kR = 0;
constexpr int kY = 1;
constexpr int kActive = 2;
}  // namespace

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
const PeriodParam& kPeriod = sample_period_param();
const PeriodParam& kOffset = first_hit_offset_param();
const NumberParam kKp =
    Param::number("kp", "", "proportional gain (u per unit e); Table 4.2: 28e6 V/m chirp, 9e6 step")
        .defaults_to(0.0);
const NumberParam kKi =
    Param::number("ki", "/s",
                  "integral gain (u per unit e per second); Table 4.2: 11.5e10, 2.25e10 V/(m·s)")
        .defaults_to(0.0);
const NumberParam kKd =
    Param::number("kd", "s", "derivative gain (u per unit de/dt); Table 4.2: 1500, 500 V·s/m")
        .defaults_to(0.0);
const NumberParam kDerivativeFilter =
    Param::number("derivative_filter", "s",
                  "time constant τ of the derivative's low-pass filter; 0 = none")
        .non_negative()
        .defaults_to(0.0);
const NumberParam kUMin = Param::number("u_min", "", "lower output limit (default: none)")
                              .admits_minus_infinity()
                              .defaults_to(-kInf);
const NumberParam kUMax = Param::number("u_max", "", "upper output limit (default: none)")
                              .admits_infinity()
                              .defaults_to(kInf);
const StringParam kDiscretisation =
    Param::string("discretisation", "integral rule: backward_euler or trapezoidal")
        .one_of({"backward_euler", "trapezoidal"})
        .defaults_to(std::string("backward_euler"));
}  // namespace

BlockDescription Pid::description() {
  return BlockDescription{
      "control.pid",
      "Discrete PID: u = kp·e + ki·I + kd·D with e = r − y, output limits and anti-windup."}
      .input("r", 1, "", "reference")
      .input("y", 1, "", "measurement")
      .optional_input("active", 1, "1",
                      "1 = in charge, 0 = standing by; its rising edge restarts the integral "
                      "from 0, u from kp·e + kd·ė (Eq. 4.4–4.6); unconnected: always active",
                      1.0)
      .output("u", 1, "", "control, held between hits")
      .param(kPeriod)
      .param(kOffset)
      .param(kKp)
      .param(kKi)
      .param(kKd)
      .param(kDerivativeFilter)
      .param(kUMin)
      .param(kUMax)
      .param(kDiscretisation);
}

Pid::Pid(const BlockArgs& args)
    : Block(args),
      period_(kPeriod.read(args).to_double()),
      kp_(kKp.read(args)),
      ki_(kKi.read(args)),
      kd_(kKd.read(args)),
      tau_(kDerivativeFilter.read(args)),
      u_min_(kUMin.read(args)),
      u_max_(kUMax.read(args)),
      trapezoidal_(kDiscretisation.read(args) == "trapezoidal") {
  inverse_period_ = 1.0 / period_;
  inverse_tau_period_ = 1.0 / (tau_ + period_);
  if (!(u_min_ <= u_max_)) {
    throw kUMin.error("must be <= `u_max`", "swap `u_min` and `u_max`");
  }
  set_sample_time(SampleTime::discrete(kPeriod.read(args), kOffset.read(args)));
}

void Pid::initialize(double* x0) {
  (void)x0;
  integral_ = 0.0;
  error_ = 0.0;
  derivative_ = 0.0;
  was_active_ = true;
  has_pending_ = false;
  r_ = in(kR);
  y_ = in(kY);
  active_ = input_connected(kActive) ? in(kActive) : nullptr;
  plain_ = active_ == nullptr && !trapezoidal_ && tau_ == 0.0 && u_min_ == -kInf && u_max_ == kInf;
  if (double* u = out(0)) u[0] = 0.0;  // held before the first hit, also after an earlier run
}

void Pid::compute(Step& s) const {
  // Locals first, `s` written once at the end: `s` is the member pending_, and stores into it
  // would otherwise make the compiler reload the other members after each.
  const double error = r_[0] - y_[0];
  if (plain_) {
    // The defaults (no limits, no filter, backward Euler, `active` unconnected): the general
    // path below reduces to this, the same operations in the same order, bit for bit.
    const double integral = integral_ + period_ * error;
    const double derivative = (error - error_) * inverse_period_;
    s = Step{error, integral, derivative, kp_ * error + ki_ * integral + kd_ * derivative, true};
    return;
  }
  const bool active = active_now();
  const double increment = trapezoidal_ ? period_ * (error + error_) * 0.5 : period_ * error;
  // Reciprocals precomputed: a division would sit on the path from e to u of every hit.
  const double derivative = tau_ > 0.0 ? (tau_ * derivative_ + error - error_) * inverse_tau_period_
                                       : (error - error_) * inverse_period_;
  double integral = integral_;
  double u = 0.0;  // standing by: the output is not in use and the integral stands still
  if (active) {
    // The restart at t_si (rising edge): Eq. (4.4) integrates from t_si, so I = 0 at the switch
    // hit; the proportional and derivative terms of (4.6) act at once. Never without `active`.
    const bool restart = active_ != nullptr && !was_active_;
    integral = restart ? 0.0 : integral_ + increment;
    const double raw = kp_ * error + ki_ * integral + kd_ * derivative;
    // Clamping anti-windup: integrating would only drive a saturated output further, so the
    // integral keeps its value; the output stays at the limit the controller asks for.
    const double push = restart ? 0.0 : ki_ * increment;
    if ((raw > u_max_ && push > 0.0) || (raw < u_min_ && push < 0.0)) integral = integral_;
    u = raw < u_min_ ? u_min_ : (raw > u_max_ ? u_max_ : raw);
  }
  s = Step{error, integral, derivative, u, active};
}

void Pid::output(const Context& ctx) const {
  (void)ctx;
  compute(pending_);
  has_pending_ = true;
  out(0)[0] = pending_.u;
}

void Pid::update(const Context& ctx) {
  (void)ctx;
  // The engine updates after all outputs of the hit, with the inputs output() saw, so its step
  // is the one to store; computed afresh when update() comes without an output() or with other
  // inputs than the last output() saw. compute() depends only on e = r − y, `active` and
  // (I, e, D), which change only here: equal e and `active` give the same step.
  const bool cached =
      has_pending_ && pending_.error == r_[0] - y_[0] && pending_.active == active_now();
  if (!cached) compute(pending_);
  has_pending_ = false;
  integral_ = pending_.integral;
  error_ = pending_.error;
  derivative_ = pending_.derivative;
  was_active_ = pending_.active;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Pid);
