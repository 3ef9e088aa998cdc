// trajectory.chirp: a linear frequency sweep from f0 to f1 over `duration`, then a sine at f1.
#include <cmath>
#include <numbers>

#include "blocks/trajectory/trajectory_source.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// y = offset + amplitude·sin φ(t), with
///   φ(t) = 2π(f0·t + (f1 − f0)·t²/(2·duration))          for 0 ≤ t < duration (sweep),
///   φ(t) = φ(duration) + 2π·f1·(t − duration)           for t ≥ duration,
/// so the instantaneous frequency φ'/2π rises linearly from f0 to f1 and then stays at f1:
/// y and dy are continuous at t = duration, ddy jumps (φ'' drops to 0). That instant is a
/// scheduled event; the mode is switched by it, not by comparing t.
class ChirpTrajectory final : public TrajectorySource {
 public:
  static BlockDescription description();
  explicit ChirpTrajectory(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void on_time_event(const Context& ctx) override;

 private:
  double amplitude_;
  double f0_;
  double f1_;
  double duration_;  // s
  double offset_;
  double sweep_rate_;  // (f1 − f0)/duration, Hz/s
  double phase_end_;   // φ(duration), rad
  bool sweeping_ = true;
};

namespace {
const NumberParam kAmplitude = Param::number("amplitude", "", "peak amplitude").defaults_to(1.0);
const NumberParam kF0 =
    Param::number("f0", "Hz", "instantaneous frequency at t = 0").non_negative().required();
const NumberParam kF1 =
    Param::number("f1", "Hz", "instantaneous frequency at t = duration").non_negative().required();
const PeriodParam kDuration =
    Param::period("duration", "length of the sweep").positive().required();
const NumberParam kOffset =
    Param::number("offset", "", "value added to the sweep").defaults_to(0.0);
}  // namespace

BlockDescription ChirpTrajectory::description() {
  return describe("trajectory.chirp",
                  "A linear sweep from f0 to f1 over `duration` (a sine at f1 afterwards, phase "
                  "continuous).",
                  {1, "the value", "first time derivative (analytic)",
                   "second time derivative (analytic; jumps at t = duration)"},
                  {kAmplitude, kF0, kF1, kDuration, kOffset});
}

ChirpTrajectory::ChirpTrajectory(const BlockArgs& args)
    : TrajectorySource(args),
      amplitude_(kAmplitude.read(args)),
      f0_(kF0.read(args)),
      f1_(kF1.read(args)),
      duration_(kDuration.read(args).to_double()),
      offset_(kOffset.read(args)) {
  sweep_rate_ = (f1_ - f0_) / duration_;
  phase_end_ = std::numbers::pi * duration_ * (f0_ + f1_);
  set_sample_time(SampleTime::continuous());
  declare_time_event({kDuration.read(args), Rational{0, 1}});
}

void ChirpTrajectory::initialize(double* x0) {
  (void)x0;
  sweeping_ = true;  // duration > 0, so the sweep is in effect at t = 0
}

void ChirpTrajectory::output(const Context& ctx) const {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double t = ctx.t;
  double phase = 0.0;
  double dphase = 0.0;   // rad/s
  double ddphase = 0.0;  // rad/s²
  if (sweeping_) {
    phase = kTwoPi * (f0_ * t + 0.5 * sweep_rate_ * t * t);
    dphase = kTwoPi * (f0_ + sweep_rate_ * t);
    ddphase = kTwoPi * sweep_rate_;
  } else {
    phase = phase_end_ + kTwoPi * f1_ * (t - duration_);
    dphase = kTwoPi * f1_;
  }
  const double s = std::sin(phase);
  const double c = std::cos(phase);
  out(0)[0] = offset_ + amplitude_ * s;
  out(1)[0] = amplitude_ * dphase * c;
  out(2)[0] = amplitude_ * (ddphase * c - dphase * dphase * s);
}

void ChirpTrajectory::on_time_event(const Context& ctx) {
  (void)ctx;
  sweeping_ = false;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::ChirpTrajectory);
