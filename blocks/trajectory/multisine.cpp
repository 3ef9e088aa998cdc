// trajectory.multisine: y = offset + Σ_i amplitudes[i]·sin(2π·frequencies[i]·t + phases[i]).
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "blocks/trajectory/trajectory_source.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

class MultisineTrajectory final : public TrajectorySource {
 public:
  static BlockDescription description();
  explicit MultisineTrajectory(const BlockArgs& args);

  void output(const Context& ctx) const override;

 private:
  std::vector<double> amplitudes_;
  std::vector<double> omegas_;  // rad/s
  std::vector<double> phases_;
  double offset_;
};

namespace {
const NumbersParam kAmplitudes =
    Param::numbers("amplitudes", "", "peak amplitude of each component").required().non_empty();
const NumbersParam kFrequencies =
    Param::numbers("frequencies", "Hz", "frequency of each component (same length)")
        .required()
        .non_negative();
const NumbersParam kPhases =
    Param::numbers("phases", "rad", "phase of each component; empty = all zero")
        .defaults_to(std::vector<double>{});
const NumberParam kOffset = Param::number("offset", "", "value added to the sum").defaults_to(0.0);
}  // namespace

BlockDescription MultisineTrajectory::description() {
  return describe(
      "trajectory.multisine",
      "A sum of sines: y = offset + Σ amplitudes[i]·sin(2π·frequencies[i]·t + phases[i]).",
      {1, "the value", "first time derivative (analytic)", "second time derivative (analytic)"},
      {kAmplitudes, kFrequencies, kPhases, kOffset});
}

MultisineTrajectory::MultisineTrajectory(const BlockArgs& args)
    : TrajectorySource(args),
      amplitudes_(kAmplitudes.read(args)),
      phases_(kPhases.read(args)),
      offset_(kOffset.read(args)) {
  const std::vector<double>& f = kFrequencies.read(args);
  const std::size_t n = amplitudes_.size();
  if (f.size() != n) {
    throw kFrequencies.error(
        "has " + std::to_string(f.size()) + " values but `amplitudes` has " + std::to_string(n),
        "give one frequency per amplitude");
  }
  if (phases_.empty()) {
    phases_.assign(n, 0.0);
  } else if (phases_.size() != n) {
    throw kPhases.error("has " + std::to_string(phases_.size()) + " values but `amplitudes` has " +
                            std::to_string(n),
                        "give one phase per amplitude, or leave `phases` out for all zero");
  }
  omegas_.reserve(n);
  for (double fi : f) omegas_.push_back(2.0 * std::numbers::pi * fi);
  set_sample_time(SampleTime::continuous());
}

void MultisineTrajectory::output(const Context& ctx) const {
  double y = offset_;
  double dy = 0.0;
  double ddy = 0.0;
  for (std::size_t i = 0; i < amplitudes_.size(); ++i) {
    const double arg = omegas_[i] * ctx.t + phases_[i];
    const double s = std::sin(arg);
    const double c = std::cos(arg);
    y += amplitudes_[i] * s;
    dy += amplitudes_[i] * omegas_[i] * c;
    ddy -= amplitudes_[i] * omegas_[i] * omegas_[i] * s;
  }
  out(0)[0] = y;
  out(1)[0] = dy;
  out(2)[0] = ddy;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::MultisineTrajectory);
