#include "blocks/trajectory/sine.hpp"

#include <cmath>
#include <numbers>

#include "framework/registry.hpp"

namespace piezosim::blocks {

BlockDescription SineTrajectory::description() {
  BlockDescription d;
  d.type = "trajectory.sine";
  d.doc = "A sine wave: y = offset + amplitude·sin(2π·frequency·t + phase).";
  d.output("y", 1, "", "the value")
      .output("dy", 1, "/s", "first time derivative (analytic)")
      .output("ddy", 1, "/s^2", "second time derivative (analytic)")
      .param(Param::number("amplitude", "", "peak amplitude").defaults_to(1.0))
      .param(Param::number("frequency", "Hz", "frequency").non_negative().required())
      .param(Param::number("phase", "rad", "phase at t = 0").defaults_to(0.0))
      .param(Param::number("offset", "", "value added to the sine").defaults_to(0.0));
  d.param(TrajectorySource::unit_param());
  return d;
}

SineTrajectory::SineTrajectory(const BlockArgs& args)
    : TrajectorySource(args),
      amplitude_(args.params->number("amplitude")),
      omega_(2.0 * std::numbers::pi * args.params->number("frequency")),
      phase_(args.params->number("phase")),
      offset_(args.params->number("offset")) {
  set_sample_time(SampleTime::continuous());
}

namespace {
// Out of line, so that the compiler does not fuse it with the sine into one sincos call that
// every evaluation would pay for.
[[gnu::noinline]] double cosine(double arg) { return std::cos(arg); }
}  // namespace

void SineTrajectory::output(const Context& ctx) {
  // Nothing reads the outputs when the only consumer is a plant advanced exactly with this
  // sine's generator state: then the sine is not evaluated at all.
  if (!output_needed(0) && !output_needed(1) && !output_needed(2)) return;
  const double arg = omega_ * ctx.t + phase_;
  const double s = std::sin(arg);
  out(0)[0] = offset_ + amplitude_ * s;
  // The cosine costs as much as the sine: only when dy is read.
  if (output_needed(1)) out(1)[0] = amplitude_ * omega_ * cosine(arg);
  out(2)[0] = -amplitude_ * omega_ * omega_ * s;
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
