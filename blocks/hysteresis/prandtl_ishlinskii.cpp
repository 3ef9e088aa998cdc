// hysteresis.prandtl_ishlinskii: the classical Prandtl–Ishlinskii operator, Eq. (2.1)–(2.2).
#include "blocks/hysteresis/play_bank_block.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// y = Σ_i w_i z_i with the classical plays z_i(k) = max{u − r_i, min{u + r_i, z_i(k−1)}}
/// (Eq. (2.1)–(2.2) with ERRATA 1: each weight multiplies its operator's own state; the fed-back
/// value is z_i, not the weighted output). Static and rate independent: direct feedthrough,
/// inherited sample time; output() reads the committed states, commit() accepts the input.
class PrandtlIshlinskii final : public PlayBankBlock {
 public:
  static BlockDescription description();
  explicit PrandtlIshlinskii(const BlockArgs& args) : PlayBankBlock(args, /*has_eta=*/false) {}
};

BlockDescription PrandtlIshlinskii::description() {
  return BlockDescription{
      "hysteresis.prandtl_ishlinskii",
      "Classical Prandtl–Ishlinskii operator: weighted sum of play (backlash) operators, "
      "Eq. (2.1)–(2.2)."}
      .input("u", 1, "V", "operator input (voltage)")
      .output("y", 1, "m", "Σ w_i z_i (in the weights' output unit, e.g. µm)")
      .param(hysteresis::thresholds_param())
      .param(hysteresis::weights_param())
      .param(hysteresis::initial_states_param())
      .plot_as("hysteresis");
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::PrandtlIshlinskii);
