// trajectory.sine: y = offset + amplitude·sin(2π·frequency·t + phase).
#include <cmath>
#include <numbers>

#include "blocks/trajectory/trajectory_source.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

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

namespace {
const NumberParam kAmplitude = Param::number("amplitude", "", "peak amplitude").defaults_to(1.0);
const NumberParam kFrequency =
    Param::number("frequency", "Hz", "frequency").non_negative().required();
const NumberParam kPhase = Param::number("phase", "rad", "phase at t = 0").defaults_to(0.0);
const NumberParam kOffset = Param::number("offset", "", "value added to the sine").defaults_to(0.0);
}  // namespace

BlockDescription SineTrajectory::description() {
  return describe(
      "trajectory.sine", "A sine wave: y = offset + amplitude·sin(2π·frequency·t + phase).",
      {1, "the value", "first time derivative (analytic)", "second time derivative (analytic)"},
      {kAmplitude, kFrequency, kPhase, kOffset});
}

SineTrajectory::SineTrajectory(const BlockArgs& args)
    : TrajectorySource(args),
      amplitude_(kAmplitude.read(args)),
      omega_(2.0 * std::numbers::pi * kFrequency.read(args)),
      phase_(kPhase.read(args)),
      offset_(kOffset.read(args)),
      // As −A·ω·ω·s and A·ω·c group from the left: the same bits, two products fewer.
      amplitude_omega_(amplitude_ * omega_),
      minus_amplitude_omega2_(-amplitude_ * omega_ * omega_) {
  set_sample_time(SampleTime::continuous());
}

namespace {
// Out of line, so that the compiler does not fuse it with the sine into one sincos call that
// every evaluation would pay for.
[[gnu::noinline]] double cosine(double arg) { return std::cos(arg); }
}  // namespace

void SineTrajectory::initialize(double* /*x0*/) {
  // A run starts afresh: nothing carries over from the last one, so a kept diagram gives the
  // bits of a new one.
  last_tick_ = -1;
  rotations_ = 0;
  rotation_ticks_ = -1;
  candidate_ticks_ = -1;
}

void SineTrajectory::rotation_for(std::int64_t ticks, const TimeBase& time_base) const {
  const double angle = omega_ * time_base.seconds(ticks);
  rotation_cos_ = std::cos(angle);
  rotation_sin_ = std::sin(angle);
  rotation_ticks_ = ticks;
}

void SineTrajectory::phase_at_instant(const Context& ctx) const {
  // At instants Δ ticks after the last, θ has grown by exactly ωΔ/ticks_per_second, so
  //   sin(θ + ωΔ) = sin θ cos ωΔ + cos θ sin ωΔ,  cos(θ + ωΔ) = cos θ cos ωΔ − sin θ sin ωΔ:
  // four products instead of a sine (W1: 20 000 instants, one Δ). Each rotation rounds by an
  // ulp or so; reading θ's closed form again every kResyncInstants instants bounds what they
  // add up to (< 1e-14 of the amplitude). A Δ is cached once it has come twice in a row, so a
  // schedule whose gaps alternate keeps the closed form and never pays for the rotations.
  const std::int64_t delta = ctx.tick - last_tick_;
  if (last_tick_ >= 0 && delta == 0) return;  // the same instant again
  if (last_tick_ >= 0 && delta > 0) {
    if (delta != rotation_ticks_) {
      if (delta == candidate_ticks_) {
        rotation_for(delta, *ctx.time_base);
      } else {
        candidate_ticks_ = delta;
      }
    }
    if (delta == rotation_ticks_ && rotations_ < kResyncInstants) {
      if (!cos_known_) cos_ = cosine(arg_);
      cos_known_ = true;
      rotate(ctx.tick);
      return;
    }
  }
  arg_ = omega_ * ctx.t + phase_;
  sin_ = std::sin(arg_);
  cos_known_ = false;
  rotations_ = 0;
  last_tick_ = ctx.tick;
}

void SineTrajectory::output(const Context& ctx) const {
  if (ctx.tick >= 0 && ctx.tick - last_tick_ == rotation_ticks_ && rotations_ < kResyncInstants &&
      cos_known_) {
    // The usual instant: one more rotation by the cached Δ (phase_at_instant() explains it).
    // Kept free of calls, so that it needs no stack frame.
    rotate(ctx.tick);
    write_outputs(sin_, cos_);
    return;
  }
  output_otherwise(ctx);
}

void SineTrajectory::output_otherwise(const Context& ctx) const {
  // Nothing reads the outputs when the only consumer is a plant advanced exactly with this
  // sine's generator state: then the sine is not evaluated at all.
  if (!output_needed(0) && !output_needed(1) && !output_needed(2)) return;
  const bool need_cos = output_needed(1);
  if (ctx.tick >= 0 && ctx.time_base != nullptr) {
    phase_at_instant(ctx);
    if (need_cos && !cos_known_) {
      cos_ = cosine(arg_);
      cos_known_ = true;
    }
    write_outputs(sin_, cos_);
    return;
  }
  // Solver stages and dense rows: the closed form, leaving the instants' state alone.
  const double arg = omega_ * ctx.t + phase_;
  // The cosine costs as much as the sine: only when dy is read.
  write_outputs(std::sin(arg), need_cos ? cosine(arg) : 0.0);
}

bool SineTrajectory::linear_generator(Eigen::MatrixXd* s, Eigen::MatrixXd* h) const {
  *s = Eigen::MatrixXd::Zero(3, 3);
  (*s)(0, 1) = omega_;
  (*s)(1, 0) = -omega_;
  *h = Eigen::MatrixXd::Zero(3, 3);
  (*h)(0, 0) = amplitude_;
  (*h)(0, 2) = offset_;
  (*h)(1, 1) = amplitude_ * omega_;
  (*h)(2, 0) = -amplitude_ * omega_ * omega_;
  return true;
}

void SineTrajectory::generator_state(double t, double* z) const {
  const double arg = omega_ * t + phase_;
  z[0] = std::sin(arg);
  z[1] = std::cos(arg);
  z[2] = 1.0;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::SineTrajectory);
