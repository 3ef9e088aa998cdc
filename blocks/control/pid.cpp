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
    double error;
    double integral;
    double derivative;
    double u;
    bool active;
  };
  Step compute() const;
  /// Whether `active` reads as in charge at this hit (always, when it is unconnected).
  bool active_now() const;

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
  double integral_ = 0.0;    // I_{k−1}
  double error_ = 0.0;       // e_{k−1}
  double derivative_ = 0.0;  // D_{k−1}
  bool was_active_ = true;   // `active` at hit k − 1 (true before the first: no restart there)
  // A cache, not state: the step output() computed, with the inputs it saw, so that update()
  // at the same hit need not compute it again. update() uses it only when the inputs are still
  // those (a trial-stage or repeated output() in between cannot leave a stale step behind).
  mutable Step pending_{};
  mutable double pending_r_ = 0.0;
  mutable double pending_y_ = 0.0;
  mutable bool pending_active_ = true;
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
  if (double* u = out(0)) u[0] = 0.0;  // held before the first hit, also after an earlier run
}

bool Pid::active_now() const { return !input_connected(kActive) || in(kActive)[0] > 0.5; }

Pid::Step Pid::compute() const {
  Step s{};
  s.active = active_now();
  s.error = in(kR)[0] - in(kY)[0];
  const double increment = trapezoidal_ ? period_ * (s.error + error_) * 0.5 : period_ * s.error;
  // Reciprocals precomputed: a division would sit on the path from e to u of every hit.
  s.derivative = tau_ > 0.0 ? (tau_ * derivative_ + s.error - error_) * inverse_tau_period_
                            : (s.error - error_) * inverse_period_;
  if (!s.active) {
    // Standing by: the output is not in use and the integral stands still.
    s.integral = integral_;
    s.u = 0.0;
    return s;
  }
  // The restart at t_si (rising edge): Eq. (4.4) integrates from t_si, so I = 0 at the switch
  // hit; the proportional and derivative terms of (4.6) act at once.
  const bool restart = !was_active_;
  s.integral = restart ? 0.0 : integral_ + increment;
  const double u = kp_ * s.error + ki_ * s.integral + kd_ * s.derivative;
  // Clamping anti-windup: integrating would only drive a saturated output further, so the
  // integral keeps its value; the output stays at the limit the controller asks for.
  const double push = restart ? 0.0 : ki_ * increment;
  if ((u > u_max_ && push > 0.0) || (u < u_min_ && push < 0.0)) s.integral = integral_;
  s.u = u < u_min_ ? u_min_ : (u > u_max_ ? u_max_ : u);
  return s;
}

void Pid::output(const Context& ctx) const {
  (void)ctx;
  pending_ = compute();
  pending_r_ = in(kR)[0];
  pending_y_ = in(kY)[0];
  pending_active_ = pending_.active;
  has_pending_ = true;
  out(0)[0] = pending_.u;
}

void Pid::update(const Context& ctx) {
  (void)ctx;
  // The engine updates after all outputs of the hit, with the inputs output() saw, so its step
  // is the one to store; computed afresh when update() comes without an output() or with other
  // inputs than the last output() saw. compute() depends only on the inputs and (I, e, D),
  // which change only here: equal inputs give the same step.
  const bool cached = has_pending_ && pending_r_ == in(kR)[0] && pending_y_ == in(kY)[0] &&
                      pending_active_ == active_now();
  const Step s = cached ? pending_ : compute();
  has_pending_ = false;
  integral_ = s.integral;
  error_ = s.error;
  derivative_ = s.derivative;
  was_active_ = s.active;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Pid);
