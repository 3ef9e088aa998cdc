// control.pid: a discrete PID controller with output limits and anti-windup.
#pragma once

#include "framework/block.hpp"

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
  };
  Step compute() const;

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
  // A cache, not state: the step output() computed, with the inputs it saw, so that update()
  // at the same hit need not compute it again. update() uses it only when the inputs are still
  // those (a trial-stage or repeated output() in between cannot leave a stale step behind).
  mutable Step pending_{};
  mutable double pending_r_ = 0.0;
  mutable double pending_y_ = 0.0;
  mutable bool has_pending_ = false;
};

}  // namespace piezosim::blocks
