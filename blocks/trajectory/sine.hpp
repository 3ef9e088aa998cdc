// trajectory.sine: y = offset + amplitude·sin(2π·frequency·t + phase).
#pragma once

#include "blocks/trajectory/trajectory_source.hpp"

namespace piezosim::blocks {

class SineTrajectory final : public TrajectorySource {
 public:
  static BlockDescription description();
  explicit SineTrajectory(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  /// z = [sin θ, cos θ, 1], θ = ωt + φ: S = [[0, ω, 0], [−ω, 0, 0], [0, 0, 0]];
  /// y = A z₀ + offset z₂, dy = Aω z₁, ddy = −Aω² z₀.
  bool linear_generator(Eigen::MatrixXd* s, Eigen::MatrixXd* h) const override;
  void generator_state(double t, double* z) const override;

 private:
  /// output() off its fast path (the first instants, resyncs, solver stages), out of line.
  [[gnu::noinline]] void output_otherwise(const Context& ctx) const;
  /// y, dy (when read) and ddy from sin θ and cos θ.
  void write_outputs(double s, double c) const {
    out(0)[0] = offset_ + amplitude_ * s;
    if (output_needed(1)) out(1)[0] = amplitude_omega_ * c;
    out(2)[0] = minus_amplitude_omega2_ * s;
  }
  /// (sin_, cos_) one cached rotation on, now at instant `tick`.
  void rotate(std::int64_t tick) const {
    const double s = sin_ * rotation_cos_ + cos_ * rotation_sin_;
    cos_ = cos_ * rotation_cos_ - sin_ * rotation_sin_;
    sin_ = s;
    ++rotations_;
    last_tick_ = tick;
  }
  /// sin_ (and cos_ when cos_known_) at the instant `ctx`, θ = ωt + φ.
  void phase_at_instant(const Context& ctx) const;
  void rotation_for(std::int64_t ticks, const TimeBase& time_base) const;

  double amplitude_;
  double omega_;  // rad/s
  double phase_;
  double offset_;
  double amplitude_omega_;
  double minus_amplitude_omega2_;

  // Sample-based evaluation (as Simulink's sample-based Sine Wave): instants a constant Δ
  // ticks apart are a rotation of (sin θ, cos θ) by ωΔ; see phase_at_instant(). A cache, not
  // state (hence mutable): it holds sin θ and cos θ at the last instant output() saw, which is
  // what the closed form gives there to < 1e-14 of the amplitude, so the outputs do not depend
  // on whether or how often output() was called before. Solver stages (tick −1) leave it alone.
  static constexpr int kResyncInstants = 64;
  mutable std::int64_t last_tick_ = -1;  ///< the instant sin_ (and cos_) belong to; −1: none
  mutable double arg_ = 0.0;             ///< θ there, when read from the closed form
  mutable double sin_ = 0.0;
  mutable double cos_ = 1.0;
  mutable bool cos_known_ = false;             ///< cos_ is only computed once a rotation needs it
  mutable int rotations_ = 0;                  ///< since the closed form was last read
  mutable std::int64_t rotation_ticks_ = -1;   ///< Δ of the cached rotation (−1: none)
  mutable std::int64_t candidate_ticks_ = -1;  ///< a Δ seen once: cached when it comes again
  mutable double rotation_cos_ = 1.0;
  mutable double rotation_sin_ = 0.0;
};

}  // namespace piezosim::blocks
