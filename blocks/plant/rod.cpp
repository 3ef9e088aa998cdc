// plant.rod: the k-mode state space of a rod-type actuator (Chapter 5, Eqs. 5.24–5.30).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "framework/block.hpp"
#include "framework/linear_rhs.hpp"
#include "framework/modal/modal_structure.hpp"
#include "framework/modal/rod.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// A rod fixed at x = 0 with a tip mass, spring and damper at x = L, driven by a tip force,
/// truncated to `modes` mass-normalised modes. State x = (q_1 … q_k, q̇_1 … q̇_k), the modal
/// coordinates and their rates (Eq. 5.29); outputs are states only, so f does not feed through.
class RodPlant final : public Block, public modal::ModalStructure {
 public:
  static BlockDescription description();
  explicit RodPlant(const BlockArgs& args);

  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;
  bool linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const override;

  modal::ModeTable mode_table(int points) const override;
  const modal::ModalModel& modal_model() const override { return model_; }

 private:
  modal::RodModes modes_;
  modal::ModalModel model_;
  LinearRhs rhs_;  // dx/dt = A x + B f of the modal state space
  Eigen::VectorXd tip_shape_;
};

namespace {
const NumberParam kLength = Param::number("length", "m", "rod length L").positive().required();
const NumberParam kArea =
    Param::number("area", "m²", "cross-section A (or give `diameter`)").positive();
const NumberParam kDiameter =
    Param::number("diameter", "m", "diameter d of a circular rod, A = πd²/4 (or give `area`)")
        .positive();
const NumberParam kDensity =
    Param::number("density", "kg/m³", "density; the mass per length is density × area")
        .positive()
        .required();
const NumberParam kYoungs =
    Param::number("youngs_modulus", "Pa", "Young's modulus E").positive().required();
const NumberParam kTipMass =
    Param::number("tip_mass", "kg", "boundary mass m at x = L").non_negative().defaults_to(0.0);
const NumberParam kTipStiffness =
    Param::number("tip_stiffness", "N/m", "boundary spring k at x = L")
        .non_negative()
        .defaults_to(0.0);
const NumberParam kTipDamping = Param::number("tip_damping", "N·s/m", "boundary damper C at x = L")
                                    .non_negative()
                                    .defaults_to(0.0);
const NumberParam kDamping =
    Param::number("damping", "N·s/m²", "distributed damping B of Eq. (5.2)")
        .non_negative()
        .defaults_to(0.0);
const IntegerParam kModes = Param::integer("modes", "1", "number of modes k kept (state 2k)")
                                .at_least(1)
                                .at_most(200)
                                .defaults_to(std::int64_t{4});

modal::RodProperties rod_properties(const BlockArgs& args) {
  const bool has_area = kArea.given(args);
  const bool has_diameter = kDiameter.given(args);
  if (has_area == has_diameter) {
    const NumberParam& culprit = has_area ? kDiameter : kArea;
    throw culprit.error(
        has_area ? "give either `area` or `diameter`, not both" : "the cross-section is missing",
        "set `area` (m²) or `diameter` (m) of the rod");
  }
  const double d = has_diameter ? kDiameter.read(args) : 0.0;
  const double area = has_area ? kArea.read(args) : std::numbers::pi * d * d / 4.0;
  modal::RodProperties rod;
  rod.length = kLength.read(args);
  rod.mass_per_length = kDensity.read(args) * area;  // ERRATA item 9: ρ_l = ρA
  rod.axial_rigidity = kYoungs.read(args) * area;
  rod.tip_mass = kTipMass.read(args);
  rod.tip_stiffness = kTipStiffness.read(args);
  rod.tip_damping = kTipDamping.read(args);
  rod.distributed_damping = kDamping.read(args);
  return rod;
}
}  // namespace

BlockDescription RodPlant::description() {
  return BlockDescription{"plant.rod",
                          "Rod actuator, fixed at 0, tip mass/spring/damper at L, k modes "
                          "(Eqs. 5.24–5.30)."}
      .input("f", 1, "N", "actuation force at x = L", /*feedthrough=*/false)
      .output("y", 1, "m", "tip displacement u(L, t)")
      .output("dy", 1, "m/s", "tip velocity")
      .output("x", kInferredWidth, "",
              "modal state (q_1 … q_k, q̇_1 … q̇_k), width 2·modes, q in m·√kg")
      .param(kLength)
      .param(kArea)
      .param(kDiameter)
      .param(kDensity)
      .param(kYoungs)
      .param(kTipMass)
      .param(kTipStiffness)
      .param(kTipDamping)
      .param(kDamping)
      .param(kModes);
}

RodPlant::RodPlant(const BlockArgs& args)
    : Block(args), modes_(rod_properties(args), static_cast<int>(kModes.read(args))) {
  model_ = modes_.model();
  rhs_ = LinearRhs(model_.state_matrix(), model_.input_matrix());
  tip_shape_ = model_.output;
  const int n = rhs_.states();
  set_output_width(2, n);
  declare_continuous_state(n);
  set_sample_time(SampleTime::continuous());
}

void RodPlant::output(const Context& ctx) const {
  const int k = model_.modes();
  const double* x = state(ctx);
  double y = 0.0;
  double dy = 0.0;
  for (int r = 0; r < k; ++r) {
    y += tip_shape_(r) * x[r];  // Eq. (5.30)
    dy += tip_shape_(r) * x[k + r];
  }
  out(0)[0] = y;
  out(1)[0] = dy;
  if (outputs()[2].needed) std::copy_n(x, 2 * k, out(2));
}

void RodPlant::derivatives(const Context& ctx, double* dxdt) const {
  rhs_.evaluate(state(ctx), in(0), dxdt);
}

bool RodPlant::linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const {
  return rhs_.write(a, b);
}

modal::ModeTable RodPlant::mode_table(int points) const {
  return modal::sample_modes(modes_, modes_.rod().length, points);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::RodPlant);
