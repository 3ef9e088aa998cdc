// trajectory.noise: band-limited white noise, a Gaussian sample every `period`, held.
#include <cstdint>

#include "blocks/trajectory/trajectory_source.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/random.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// y_k = rms·n_k at t = offset + k·period, held in between (Simulink's Band-Limited White
/// Noise: white up to about 1/(2·period), power spectral density rms²·period), with n_k the
/// standard normal deviates of framework/random.hpp's NormalGenerator seeded with `seed`, so
/// that a seed gives the same bits on every machine; every run restarts the sequence. dy and
/// ddy are zero (the held output is piecewise constant).
class Noise final : public TrajectorySource {
 public:
  static BlockDescription description();
  explicit Noise(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void update(const Context& ctx) override;

 private:
  double rms_;
  std::uint64_t seed_;
  random::NormalGenerator normal_;
  double value_ = 0.0;  // y of the present (or next) hit
};

namespace {
constexpr int kY = 0;
constexpr int kDy = 1;
constexpr int kDdy = 2;
const NumberParam kRms =
    Param::number("rms", "", "standard deviation of the samples (in the unit of y)")
        .non_negative()
        .required();
const PeriodParam kPeriod =
    Param::period("period", "time between samples (the noise's correlation time)")
        .positive()
        .required();
const PeriodParam kOffset =
    Param::period("offset", "time of the first sample").non_negative().defaults_to(Rational{0, 1});
const IntegerParam kSeed =
    Param::integer("seed", "1", "seed of the portable generator").defaults_to(std::int64_t{1});
}  // namespace

BlockDescription Noise::description() {
  return describe(
      "trajectory.noise",
      "Band-limited white noise: a normal sample of standard deviation `rms` every "
      "`period`, held; reproducible from `seed` on every machine.",
      {1, "the held sample", "first time derivative: zero", "second time derivative: zero"},
      {kRms, kPeriod, kOffset, kSeed});
}

Noise::Noise(const BlockArgs& args)
    : TrajectorySource(args),
      rms_(kRms.read(args)),
      seed_(static_cast<std::uint64_t>(kSeed.read(args))),
      normal_(seed_) {
  set_sample_time(SampleTime::discrete(kPeriod.read(args), kOffset.read(args)));
}

void Noise::initialize(double* x0) {
  (void)x0;
  normal_.reseed(seed_);
  value_ = rms_ * normal_.next();
  // Before the first sample (offset > 0) the output is 0, also after an earlier run.
  for (int port : {kY, kDy, kDdy}) {
    if (double* y = out(port)) y[0] = 0.0;
  }
}

void Noise::output(const Context& ctx) const {
  (void)ctx;
  out(kY)[0] = value_;
  out(kDy)[0] = 0.0;
  out(kDdy)[0] = 0.0;
}

void Noise::update(const Context& ctx) {
  (void)ctx;
  value_ = rms_ * normal_.next();
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Noise);
