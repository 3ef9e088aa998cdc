// control.feedforward: the dynamic part of the inverse feedforward law, Eq. (3.6).
#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// w = r + (2ζ/ωn)·dr + ddr/ωn², the argument of H⁻¹ in Eq. (3.6): the excitation that drives
/// the stage (3.1) along r. Composed with an inverse hysteresis block it is the paper's inverse
/// feedforward; with a math.gain of 1/a it inverts the linear stage (3.4). Continuous without
/// `period` (w follows its inputs), sampled and held with it.
class Feedforward final : public Block {
 public:
  static BlockDescription description();
  explicit Feedforward(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;

 private:
  double velocity_gain_;      // 2ζ/ωn, s
  double acceleration_gain_;  // 1/ωn², s²
  bool discrete_;
};

namespace {
const NumberParam kWn =
    Param::number("wn", "rad/s", "natural frequency ωn of the stage").positive().required();
const NumberParam kZeta =
    Param::number("zeta", "1", "damping ratio ζ of the stage").non_negative().required();
const PeriodParam kPeriod =
    Param::period("period", "sample period (default: continuous)").positive();
const PeriodParam kOffset = Param::period("offset", "time of the first hit, with `period`")
                                .non_negative()
                                .defaults_to(Rational{0, 1});
}  // namespace

BlockDescription Feedforward::description() {
  return BlockDescription{"control.feedforward",
                          "Feedforward of Eq. (3.6) without the inverse: w = r + 2ζ·dr/ωn + "
                          "ddr/ωn²."}
      .input("r", 1, "m", "desired position (a trajectory's y)")
      .input("dr", 1, "m/s", "desired velocity (the trajectory's dy)")
      .input("ddr", 1, "m/s^2", "desired acceleration (the trajectory's ddy)")
      .output("w", 1, "m", "the stage excitation that tracks r; feed an inverse model or 1/a")
      .param(kWn)
      .param(kZeta)
      .param(kPeriod)
      .param(kOffset);
}

Feedforward::Feedforward(const BlockArgs& args) : Block(args), discrete_(kPeriod.given(args)) {
  const double wn = kWn.read(args);
  velocity_gain_ = 2.0 * kZeta.read(args) / wn;
  acceleration_gain_ = 1.0 / (wn * wn);
  set_sample_time(discrete_ ? SampleTime::discrete(kPeriod.read(args), kOffset.read(args))
                            : SampleTime::inherited());
}

void Feedforward::initialize(double* x0) {
  (void)x0;
  if (discrete_) out(0)[0] = 0.0;  // held before the first hit
}

void Feedforward::output(const Context& ctx) const {
  (void)ctx;
  // Eq. (3.6): (3.1) solved for its excitation along x = r.
  out(0)[0] = in(0)[0] + velocity_gain_ * in(1)[0] + acceleration_gain_ * in(2)[0];
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Feedforward);
