// hysteresis.modified_pi: the modified Prandtl–Ishlinskii operator, Eq. (2.3)–(2.4).
#include "blocks/hysteresis/play_bank_block.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// y = Σ_i w_i z_i with the modified plays z_i(k) = max{u − r_i, min{u + η_i r_i, z_i(k−1)}}:
/// Eq. (2.3) with ERRATA 1 (the weight multiplies the operator's own state), and the sum
/// Eq. (2.4) that the text references but never prints (ERRATA 2). η_i = 1 is the classical
/// operator; η_i = 0 is the one-sided play max{u − r, min{u, z}}, which is what the paper's
/// "conventional model, η = 0" computes. Static, rate independent, direct feedthrough.
class ModifiedPrandtlIshlinskii final : public PlayBankBlock {
 public:
  static BlockDescription description();
  explicit ModifiedPrandtlIshlinskii(const BlockArgs& args)
      : PlayBankBlock(args, /*has_eta=*/true) {}
};

BlockDescription ModifiedPrandtlIshlinskii::description() {
  return BlockDescription{
      "hysteresis.modified_pi",
      "Modified Prandtl–Ishlinskii operator: plays with a descending-threshold factor η_i, "
      "Eq. (2.3)–(2.4)."}
      .input("u", 1, "V", "operator input (voltage)")
      .output("y", 1, "m", "Σ w_i z_i (in the weights' output unit, e.g. µm)")
      .param(hysteresis::thresholds_param())
      .param(hysteresis::weights_param())
      .param(hysteresis::eta_param())
      .param(hysteresis::initial_states_param())
      .plot_as("hysteresis");
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::ModifiedPrandtlIshlinskii);
