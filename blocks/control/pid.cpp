#include "blocks/control/pid.hpp"

#include <limits>

#include "framework/registry.hpp"

namespace piezosim::blocks {

namespace {
constexpr int kR = 0;
constexpr int kY = 1;
}  // namespace

BlockDescription Pid::description() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  BlockDescription d;
  d.type = "control.pid";
  d.doc = "Discrete PID: u = kp·e + ki·I + kd·D with e = r − y, output limits and anti-windup.";
  d.input("r", 1, "", "reference")
      .input("y", 1, "", "measurement")
      .output("u", 1, "", "control, held between hits")
      .param(Param::period("period", "sample period T").positive().required())
      .param(Param::period("offset", "time of the first hit")
                 .non_negative()
                 .defaults_to(Rational{0, 1}))
      .param(Param::number("kp", "", "proportional gain (u per unit e)").defaults_to(0.0))
      .param(Param::number("ki", "/s", "integral gain (u per unit e per second)").defaults_to(0.0))
      .param(Param::number("kd", "s", "derivative gain (u per unit de/dt)").defaults_to(0.0))
      .param(Param::number("derivative_filter", "s",
                           "time constant τ of the derivative's low-pass filter; 0 = none")
                 .non_negative()
                 .defaults_to(0.0))
      .param(Param::number("u_min", "", "lower output limit (default: none)").defaults_to(-kInf))
      .param(Param::number("u_max", "", "upper output limit (default: none)").defaults_to(kInf))
      .param(Param::string("discretisation", "integral rule: backward_euler or trapezoidal")
                 .one_of({"backward_euler", "trapezoidal"})
                 .defaults_to(std::string("backward_euler")));
  return d;
}

Pid::Pid(const BlockArgs& args)
    : Block(args),
      period_(args.params->period("period").to_double()),
      kp_(args.params->number("kp")),
      ki_(args.params->number("ki")),
      kd_(args.params->number("kd")),
      tau_(args.params->number("derivative_filter")),
      u_min_(args.params->number("u_min")),
      u_max_(args.params->number("u_max")),
      trapezoidal_(args.params->string("discretisation") == "trapezoidal") {
  inverse_period_ = 1.0 / period_;
  inverse_tau_period_ = 1.0 / (tau_ + period_);
  if (!(u_min_ <= u_max_)) {
    throw ParameterError("u_min", "must be <= `u_max`", "swap `u_min` and `u_max`");
  }
  set_sample_time(
      SampleTime::discrete(args.params->period("period"), args.params->period("offset")));
}

void Pid::initialize(double* x0) {
  (void)x0;
  integral_ = 0.0;
  error_ = 0.0;
  derivative_ = 0.0;
  has_pending_ = false;
  if (double* u = out(0)) u[0] = 0.0;  // held before the first hit, also after an earlier run
}

Pid::Step Pid::compute() const {
  Step s{};
  s.error = in(kR)[0] - in(kY)[0];
  const double increment = trapezoidal_ ? period_ * (s.error + error_) * 0.5 : period_ * s.error;
  // Reciprocals precomputed: a division would sit on the path from e to u of every hit.
  s.derivative = tau_ > 0.0 ? (tau_ * derivative_ + s.error - error_) * inverse_tau_period_
                            : (s.error - error_) * inverse_period_;
  s.integral = integral_ + increment;
  const double u = kp_ * s.error + ki_ * s.integral + kd_ * s.derivative;
  // Clamping anti-windup: integrating would only drive a saturated output further, so the
  // integral keeps its value; the output stays at the limit the controller asks for.
  const double push = ki_ * increment;
  if ((u > u_max_ && push > 0.0) || (u < u_min_ && push < 0.0)) s.integral = integral_;
  s.u = u < u_min_ ? u_min_ : (u > u_max_ ? u_max_ : u);
  return s;
}

void Pid::output(const Context& ctx) {
  (void)ctx;
  pending_ = compute();
  has_pending_ = true;
  out(0)[0] = pending_.u;
}

void Pid::update(const Context& ctx) {
  (void)ctx;
  // The engine updates after all outputs of the hit, with the inputs output() saw, so its step
  // is the one to store; computed afresh only when update() comes without an output().
  const Step s = has_pending_ ? pending_ : compute();
  has_pending_ = false;
  integral_ = s.integral;
  error_ = s.error;
  derivative_ = s.derivative;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Pid);
