// trajectory.triangle: starts at `low`, rises at `rate` to `high`, falls back at `rate`, …
#pragma once

#include <cstdint>

#include "blocks/trajectory/trajectory_source.hpp"

namespace piezosim::blocks {

/// Corners at t_k = k·(high − low)/rate (k = 1, 2, …) are scheduled events. Between corners
/// k and k+1 the output is the ramp of segment k, taken from the stored segment index, so the
/// solver stage at exactly t_{k+1} still sees segment k (it reaches the corner value) and the
/// next output after the event starts the opposite ramp.
class TriangleTrajectory final : public TrajectorySource {
 public:
  static BlockDescription description();
  explicit TriangleTrajectory(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void on_time_event(const Context& ctx) override;

 private:
  double low_;
  double high_;
  double rate_;                 // units/s
  Rational half_;               // (high − low)/rate exactly, s
  double half_seconds_;         // half_ as a double
  std::int64_t segment_ = 0;    // even: rising, odd: falling
  double segment_start_ = 0.0;  // t_segment, s
};

}  // namespace piezosim::blocks
