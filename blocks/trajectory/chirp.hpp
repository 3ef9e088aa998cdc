// trajectory.chirp: a linear frequency sweep from f0 to f1 over `duration`, then a sine at f1.
#pragma once

#include "blocks/trajectory/trajectory_source.hpp"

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

}  // namespace piezosim::blocks
