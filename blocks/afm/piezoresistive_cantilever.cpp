// afm.piezoresistive_cantilever: §3.4.5's laser-free deflection sensor (PRC-400 in a
// Wheatstone bridge): the tip follows the surface through the cantilever's first mode.
#include <bit>
#include <cstdint>
#include <numbers>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/random.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// The first bending mode in contact, driven by the surface height z under the tip:
///   d'' + (ω/Q)·d' + ω²·d = ω²·z,   ω = 2π·frequency,
/// states (d, d'); below the resonance d ≈ z (§3.4.5: "the cantilever behaves similar to a
/// lumped-parameters system"). The bridge output is linear in the deflection [54]:
///   v = sensitivity·d + noise_rms·n,
/// n a standard normal deviate drawn afresh at every time the output is evaluated at: it is
/// a function of (seed, t) — framework/random.hpp's SplitMix64 seeded from the seed and the
/// bits of t, through its portable polar Box–Muller — so that output() stays pure (the same
/// instant gives the same sample, in every run and on every machine) and samples of the bridge
/// at distinct times are independent: white noise as the DAQ sees it. The outputs are states,
/// so z has no feedthrough, and the block is linear: the engine advances it exactly.
class PiezoresistiveCantilever final : public Block {
 public:
  static BlockDescription description();
  explicit PiezoresistiveCantilever(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;
  bool linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const override;

 private:
  /// The standard normal deviate of time t (see the class comment).
  double deviate(double t) const;

  double w2_;           // ω²
  double w_over_q_;     // ω/Q
  double sensitivity_;  // V/m
  double noise_rms_;    // V
  std::uint64_t seed_;
};

namespace {
constexpr int kD = 0;
constexpr int kV = 1;

const NumberParam kFrequency =
    Param::number("frequency", "Hz", "first resonance of the cantilever in contact")
        .positive()
        .required();
const NumberParam kQuality =
    Param::number("quality_factor", "1", "quality factor Q of that mode").positive().required();
const NumberParam kSensitivity =
    Param::number("sensitivity", "V/m", "bridge volts per metre of deflection").required();
const NumberParam kNoiseRms =
    Param::number("noise_rms", "V", "standard deviation of the bridge's Gaussian noise")
        .non_negative()
        .defaults_to(0.0);
const IntegerParam kSeed = Param::integer("seed", "1", "seed of the noise (portable generator)")
                               .non_negative()
                               .defaults_to(std::int64_t{1});
}  // namespace

BlockDescription PiezoresistiveCantilever::description() {
  return BlockDescription{"afm.piezoresistive_cantilever",
                          "Piezoresistive cantilever: d'' + (ω/Q)d' + ω²d = ω²z; bridge "
                          "v = sensitivity·d + Gaussian noise (§3.4.5)."}
      .input("z", 1, "m", "surface height under the tip", /*feedthrough=*/false)
      .output("d", 1, "m", "tip deflection")
      .output("v", 1, "V", "bridge output voltage")
      .param(kFrequency)
      .param(kQuality)
      .param(kSensitivity)
      .param(kNoiseRms)
      .param(kSeed);
}

PiezoresistiveCantilever::PiezoresistiveCantilever(const BlockArgs& args)
    : Block(args),
      sensitivity_(kSensitivity.read(args)),
      noise_rms_(kNoiseRms.read(args)),
      seed_(static_cast<std::uint64_t>(kSeed.read(args))) {
  const double w = 2.0 * std::numbers::pi * kFrequency.read(args);
  w2_ = w * w;
  w_over_q_ = w / kQuality.read(args);
  declare_continuous_state(2);
  set_sample_time(SampleTime::continuous());
}

void PiezoresistiveCantilever::initialize(double* x0) {
  x0[0] = 0.0;
  x0[1] = 0.0;
}

double PiezoresistiveCantilever::deviate(double t) const {
  // Two mixing rounds decorrelate neighbouring seeds and neighbouring times.
  const std::uint64_t key = random::splitmix64_mix(
      random::splitmix64_mix(seed_ + random::kSplitMixGamma) ^ std::bit_cast<std::uint64_t>(t));
  random::SplitMix64 g(key);
  double n = 0.0;
  double unused = 0.0;
  random::polar_normal_pair(g, n, unused);
  return n;
}

void PiezoresistiveCantilever::output(const Context& ctx) const {
  const double d = state(ctx)[0];
  out(kD)[0] = d;
  if (output_needed(kV)) {
    out(kV)[0] = sensitivity_ * d + (noise_rms_ > 0.0 ? noise_rms_ * deviate(ctx.t) : 0.0);
  }
}

void PiezoresistiveCantilever::derivatives(const Context& ctx, double* dxdt) const {
  const double* x = state(ctx);
  dxdt[0] = x[1];
  dxdt[1] = w2_ * (in(0)[0] - x[0]) - w_over_q_ * x[1];
}

bool PiezoresistiveCantilever::linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const {
  // The mode equation in state form, x = (d, d').
  a->resize(2, 2);
  *a << 0.0, 1.0, -w2_, -w_over_q_;
  b->resize(2, 1);
  *b << 0.0, w2_;
  return true;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::PiezoresistiveCantilever);
