// control.notch: a discrete second-order notch filter (Tustin, pre-warped) at a sample period.
#include <cmath>
#include <numbers>
#include <vector>

#include "blocks/control/direct_form_filter.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// The notch at f_0 = `frequency` with width w and depth d, at the period T. Prototype in
/// the Tustin variable p = (1 − z⁻¹)/(1 + z⁻¹) (the bilinear map without its 2/T, so that
/// p = j·tan(ωT/2) on the unit circle: the pre-warping is exact at every frequency):
///   H(p) = (p² + d·B·p + Ω²)/(p² + B·p + Ω²),   Ω = tan(ω_0·T/2),  ω_0 = 2π·f_0.
/// At p = jΩ (z = e^{jω_0 T}) H = d exactly, at p = 0 (DC) H = 1. |H|² = (X + d²Y)/(X + Y)
/// with X = (Ω² − t²)², Y = B²t², t = tan(ωT/2), is midway between 1 and d², (1 + d²)/2
/// (−3 dB for d = 0), exactly where X = Y: at t_1 < Ω < t_2 with t_1·t_2 = Ω² and
/// t_2 − t_1 = B. The width is made exact in ω: with β = π·w·T (half the width in ωT/2),
/// asking ω_2 − ω_1 = 2π·w and tan(ω_1T/2)·tan(ω_2T/2) = Ω² gives
///   cos((ω_1 + ω_2)·T/2) = cos β·cos(ω_0 T),   B = tan β·(1 + Ω²),
/// so the midway points are at f_{1,2} = (acos(cos β·cos ω_0T) ∓ β)/(2π·T): exactly w apart,
/// centred slightly above f_0 (as the analog notch's √(f_0² + w²/4) ∓ w/2, which they approach
/// for w, f_0 ≪ 1/T), so f_0 ∓ w/2 only to about w²/(8·f_0). Substituting p and dividing by
/// (1 + Ω²)(1 + tan β) (with
/// (Ω² − 1)/(Ω² + 1) = −cos ω_0T):
///   b = [1 + d·tan β, −2 cos ω_0T, 1 − d·tan β]/(1 + tan β)
///   a = [1, −2 cos ω_0T/(1 + tan β), (1 − tan β)/(1 + tan β)]
/// realised in direct form II transposed at the hits of `period`, held between them.
class Notch final : public DirectFormFilterBlock {
 public:
  static BlockDescription description();
  explicit Notch(const BlockArgs& args);
};

namespace {
const NumberParam kFrequency =
    Param::number("frequency", "Hz", "centre frequency f_0 (below 1/(2·period))")
        .positive()
        .required();
const NumberParam kWidth =
    Param::number("width", "Hz",
                  "bandwidth between the points of gain² (1 + depth²)/2 (−3 dB for depth 0)")
        .positive()
        .required();
const NumberParam kDepth = Param::number("depth", "1", "gain at `frequency`; 0 = full notch")
                               .non_negative()
                               .at_most(1.0)
                               .defaults_to(0.0);
const PeriodParam& kPeriod = sample_period_param();
const PeriodParam& kOffset = first_hit_offset_param();
}  // namespace

BlockDescription Notch::description() {
  return BlockDescription{"control.notch",
                          "Discrete notch at `frequency` of `width` and `depth` (Tustin, "
                          "pre-warped) at `period`; held between hits."}
      .input("u", 1, "", "input, sampled at the hits")
      .output("y", 1, "", "filtered output, held between hits")
      .param(kFrequency)
      .param(kWidth)
      .param(kDepth)
      .param(kPeriod)
      .param(kOffset);
}

Notch::Notch(const BlockArgs& args) : DirectFormFilterBlock(args) {
  const double period = kPeriod.read(args).to_double();
  const double f0 = kFrequency.read(args);
  const double width = kWidth.read(args);
  const double depth = kDepth.read(args);
  const double nyquist = 0.5 / period;
  if (!(f0 < nyquist)) {
    throw kFrequency.error("must be below the Nyquist frequency 1/(2·period)");
  }
  if (!(width < nyquist)) {
    throw kWidth.error("must be below the Nyquist frequency 1/(2·period)");
  }
  const double c = std::cos(2.0 * std::numbers::pi * f0 * period);
  const double tb = std::tan(std::numbers::pi * width * period);
  const double scale = 1.0 / (1.0 + tb);
  filter_ =
      DirectFormFilter({(1.0 + depth * tb) * scale, -2.0 * c * scale, (1.0 - depth * tb) * scale},
                       {1.0, -2.0 * c * scale, (1.0 - tb) * scale});
  set_sample_time(SampleTime::discrete(kPeriod.read(args), kOffset.read(args)));
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Notch);
