// plant.stepped_beam: the k-mode Active Probe, a stepped Euler–Bernoulli cantilever driven by
// a piezo layer (Chapter 6, Appendix B).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "framework/block.hpp"
#include "framework/linear_rhs.hpp"
#include "framework/modal/modal_structure.hpp"
#include "framework/modal/stepped_beam.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// A beam of N uniform segments (clamped–free by default), with an optional tip mass, truncated
/// to `modes` mass-normalised modes. State x = (q_1 … q_k, q̇_1 … q̇_k) (Eq. B.48); output
/// y = Σ φ_r(L) q_r (Eq. 6.15). The voltage drives the modes through the piezo layer's end
/// moment, f_r = ½ w_p E_p d31 (t_b + t_p) φ_r'(l_1) v (Eq. 6.14), or through `modal_input`.
class SteppedBeamPlant final : public Block, public modal::ModalStructure {
 public:
  static BlockDescription description();
  explicit SteppedBeamPlant(const BlockArgs& args);

  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;
  bool linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const override;

  modal::ModeTable mode_table(int points) const override;
  const modal::ModalModel& modal_model() const override { return model_; }
  const modal::SteppedBeamModes* beam_modes() const override { return &modes_; }
  bool absolute_masses() const override { return absolute_; }

 private:
  bool absolute_ = true;
  modal::SteppedBeamModes modes_;
  modal::ModalModel model_;
  LinearRhs rhs_;  // dx/dt = A x + B f of the modal state space
};

namespace {
const NumbersParam kLengths =
    Param::numbers("lengths", "m", "segment lengths h_1 … h_N from the clamped end")
        .required()
        .non_empty();
const NumbersParam kMassPerLength =
    Param::numbers("mass_per_length", "kg/m", "absolute form: m_n of each segment");
const NumbersParam kRigidity = Param::numbers(
    "flexural_rigidity", "N·m²",
    "absolute form: (EI)_n of each segment; ratio form: one value, (EI)_1, the absolute scale");
const NumbersParam kMassOverRigidity = Param::numbers(
    "mass_over_rigidity", "kg/(N·m³)", "ratio form (Table 6.1): m_n/(EI)_n of each segment");
const NumbersParam kRigidityRatios = Param::numbers(
    "rigidity_ratios", "1", "ratio form (Table 6.1): (EI)_{n+1}/(EI)_n, N − 1 values");
const StringParam kEnds =
    Param::string("ends",
                  "end conditions at x = 0 and x = L, \"<left>-<right>\" of clamped, pinned, "
                  "free, sliding")
        .defaults_to(std::string("clamped-free"));
const NumberParam kTipMass =
    Param::number("tip_mass", "kg", "tip mass m_e at x = L (or give `tip_mass_ratio`)")
        .non_negative();
const NumberParam kTipMassRatio =
    Param::number("tip_mass_ratio", "1", "tip mass as μ = m_e/(m_N L) (or give `tip_mass`)")
        .non_negative();
const IntegerParam kModes = Param::integer("modes", "1", "number of modes k kept (state 2k)")
                                .at_least(1)
                                .at_most(60)
                                .defaults_to(std::int64_t{4});
const NumberParam kDamping =
    Param::number("damping", "N·s/m²", "uniform viscous damping c, c_rs = c∫φ_rφ_s (Eq. 6.10)")
        .non_negative();
const NumbersParam kModalDamping = Param::numbers(
    "modal_damping", "1", "damping ratio ζ_r: one value for every mode, or one per mode");
const NumberParam kPiezoWidth =
    Param::number("piezo_width", "m", "piezo layer width w_p").positive();
const NumberParam kPiezoThickness =
    Param::number("piezo_thickness", "m", "piezo layer thickness t_p").positive();
const NumberParam kPiezoModulus =
    Param::number("piezo_youngs_modulus", "Pa", "piezo layer Young's modulus E_p").positive();
const NumberParam kD31 = Param::number("d31", "m/V", "piezoelectric coefficient d31");
const NumberParam kSubstrateThickness =
    Param::number("substrate_thickness", "m", "beam (substrate) thickness t_b").positive();
const NumbersParam kModalInput = Param::numbers(
    "modal_input", "",
    "instead of the piezo layer: f_r per volt for each kept mode (mass-normalised shapes)");

void positive_entries(const NumbersParam& p, const std::vector<double>& v) {
  for (double x : v) {
    if (!(x > 0.0)) {
      throw ParameterError(p.name, "every value must be positive, got " + std::to_string(x));
    }
  }
}

// What the constructor reads, in the order it needs it.
struct BeamInput {
  modal::SteppedBeamProperties beam;
  bool absolute = true;
};

BeamInput read_beam(const BlockArgs& args) {
  BeamInput in;
  modal::SteppedBeamProperties& b = in.beam;
  b.lengths = kLengths.read(args);
  positive_entries(kLengths, b.lengths);
  const std::size_t n = b.lengths.size();
  const auto count = [&](const NumbersParam& p, std::size_t expected) {
    const std::vector<double>& v = p.read(args);
    if (v.size() != expected) {
      throw ParameterError(p.name, "must have " + std::to_string(expected) + " values (" +
                                       std::to_string(n) + " segments in `lengths`), got " +
                                       std::to_string(v.size()));
    }
    return v;
  };
  const bool ratio_form = kMassOverRigidity.given(args);
  if (ratio_form) {
    if (kMassPerLength.given(args)) {
      throw kMassPerLength.error("is the absolute form; `mass_over_rigidity` is given",
                                 "give either mass_per_length + flexural_rigidity, or "
                                 "mass_over_rigidity + rigidity_ratios");
    }
    const std::vector<double> q = count(kMassOverRigidity, n);
    positive_entries(kMassOverRigidity, q);
    std::vector<double> ratios;
    if (n > 1 || kRigidityRatios.given(args)) ratios = count(kRigidityRatios, n - 1);
    positive_entries(kRigidityRatios, ratios);
    double ei = 1.0;  // reference (EI)_1 = 1 N·m² unless the scale is given
    in.absolute = kRigidity.given(args);
    if (in.absolute) {
      const std::vector<double> scale = count(kRigidity, 1);
      positive_entries(kRigidity, scale);
      ei = scale.front();
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) ei *= ratios[i - 1];
      b.flexural_rigidity.push_back(ei);
      b.mass_per_length.push_back(q[i] * ei);
    }
  } else {
    if (!kMassPerLength.given(args) || !kRigidity.given(args)) {
      throw ParameterError(kMassPerLength.given(args) ? "flexural_rigidity" : "mass_per_length",
                           "the segments' properties are missing",
                           "give mass_per_length + flexural_rigidity (N values each), or "
                           "mass_over_rigidity + rigidity_ratios as Table 6.1 does");
    }
    if (kRigidityRatios.given(args)) {
      throw kRigidityRatios.error("belongs to the ratio form (with mass_over_rigidity)");
    }
    b.mass_per_length = count(kMassPerLength, n);
    positive_entries(kMassPerLength, b.mass_per_length);
    b.flexural_rigidity = count(kRigidity, n);
    positive_entries(kRigidity, b.flexural_rigidity);
  }

  const std::string& ends = kEnds.read(args);
  const std::size_t dash = ends.find('-');
  try {
    if (dash == std::string::npos) throw std::invalid_argument("no '-'");
    b.left = modal::parse_beam_end(ends.substr(0, dash));
    b.right = modal::parse_beam_end(ends.substr(dash + 1));
  } catch (const std::invalid_argument&) {
    throw kEnds.error("expected \"<left>-<right>\", got \"" + ends + "\"",
                      "each end is clamped, pinned, free or sliding, e.g. \"clamped-free\"");
  }

  if (kTipMass.given(args) && kTipMassRatio.given(args)) {
    throw kTipMassRatio.error("give either `tip_mass` or `tip_mass_ratio`, not both");
  }
  if (kTipMass.given(args)) {
    if (!in.absolute) {
      throw kTipMass.error("needs absolute masses; the ratio form has none",
                           "give `tip_mass_ratio` (μ = m_e/(m_N L)), or `flexural_rigidity` = "
                           "[(EI)_1] to fix the scale");
    }
    b.tip_mass = kTipMass.read(args);
  } else if (kTipMassRatio.given(args)) {
    b.tip_mass = kTipMassRatio.read(args) * b.mass_per_length.back() * b.total_length();
  }
  if (b.tip_mass > 0.0 && b.right != modal::BeamEnd::kFree && b.right != modal::BeamEnd::kSliding) {
    throw ParameterError(kTipMass.given(args) ? "tip_mass" : "tip_mass_ratio",
                         "a tip mass needs a right end that moves (free or sliding)");
  }
  return in;
}

modal::BeamDamping read_damping(const BlockArgs& args, int modes) {
  modal::BeamDamping d;
  if (kDamping.given(args) && kModalDamping.given(args)) {
    throw kModalDamping.error("give either `damping` or `modal_damping`, not both");
  }
  if (kDamping.given(args)) d.distributed = kDamping.read(args);
  if (kModalDamping.given(args)) {
    d.modal_ratio = kModalDamping.read(args);
    const auto size = d.modal_ratio.size();
    if (size != 1 && size != static_cast<std::size_t>(modes)) {
      throw kModalDamping.error("must have 1 or " + std::to_string(modes) + " values, got " +
                                std::to_string(size));
    }
    for (double z : d.modal_ratio) {
      if (z < 0.0) throw kModalDamping.error("damping ratios must be ≥ 0");
    }
  }
  return d;
}

modal::SteppedBeamModes make_modes(const BlockArgs& args) {
  return {read_beam(args).beam, static_cast<int>(kModes.read(args))};
}

Eigen::VectorXd read_input(const BlockArgs& args, const modal::SteppedBeamModes& modes,
                           bool absolute) {
  const std::array<const NumberParam*, 5> piezo = {&kPiezoWidth, &kPiezoThickness, &kPiezoModulus,
                                                   &kD31, &kSubstrateThickness};
  const auto given = std::count_if(piezo.begin(), piezo.end(),
                                   [&](const NumberParam* p) { return p->given(args); });
  const int k = modes.count();
  if (kModalInput.given(args)) {
    if (given > 0) {
      throw kModalInput.error("give either the piezo layer or `modal_input`, not both");
    }
    const std::vector<double>& f = kModalInput.read(args);
    if (f.size() != static_cast<std::size_t>(k)) {
      throw kModalInput.error("must have one value per mode (" + std::to_string(k) + "), got " +
                              std::to_string(f.size()));
    }
    return Eigen::Map<const Eigen::VectorXd>(f.data(), k);
  }
  if (given != static_cast<long>(piezo.size())) {
    const auto missing = std::find_if(piezo.begin(), piezo.end(),
                                      [&](const NumberParam* p) { return !p->given(args); });
    throw ParameterError((*missing)->name, "the input is incomplete",
                         "give all of piezo_width, piezo_thickness, piezo_youngs_modulus, d31, "
                         "substrate_thickness (Eq. 6.14), or `modal_input`");
  }
  if (!absolute) {
    throw kRigidity.error("the piezo input needs the absolute scale",
                          "in the ratio form give flexural_rigidity = [(EI)_1 in N·m²]");
  }
  // Eqs. (6.2), (6.3), (6.14): the layer's moment ½ w_p E_p d31 (t_b + t_p) v, acting at the
  // end l_1 of the first segment, drives mode r with f̄_r = that moment per volt × φ_r'(l_1).
  const double moment = 0.5 * kPiezoWidth.read(args) * kPiezoModulus.read(args) * kD31.read(args) *
                        (kSubstrateThickness.read(args) + kPiezoThickness.read(args));
  const double l1 = modes.beam().lengths.front();
  Eigen::VectorXd f(k);
  for (int r = 0; r < k; ++r) f(r) = moment * modes.shape(r, l1, 1);
  return f;
}
}  // namespace

BlockDescription SteppedBeamPlant::description() {
  return BlockDescription{"plant.stepped_beam",
                          "Stepped Euler–Bernoulli beam (Active Probe), k modes, piezo-driven "
                          "(Ch. 6, App. B)."}
      .input("v", 1, "V", "piezo layer voltage (or the input `modal_input` weighs)",
             /*feedthrough=*/false)
      .output("y", 1, "m", "deflection at x = L")
      .output("x", kInferredWidth, "", "modal state (q_1 … q_k, q̇_1 … q̇_k), width 2·modes")
      .param(kLengths)
      .param(kMassPerLength)
      .param(kRigidity)
      .param(kMassOverRigidity)
      .param(kRigidityRatios)
      .param(kEnds)
      .param(kTipMass)
      .param(kTipMassRatio)
      .param(kModes)
      .param(kDamping)
      .param(kModalDamping)
      .param(kPiezoWidth)
      .param(kPiezoThickness)
      .param(kPiezoModulus)
      .param(kD31)
      .param(kSubstrateThickness)
      .param(kModalInput);
}

SteppedBeamPlant::SteppedBeamPlant(const BlockArgs& args)
    : Block(args), absolute_(read_beam(args).absolute), modes_(make_modes(args)) {
  model_ = modal::stepped_beam_model(modes_, read_damping(args, modes_.count()),
                                     read_input(args, modes_, absolute_));
  rhs_ = LinearRhs(model_.state_matrix(), model_.input_matrix());
  const int n = rhs_.states();
  set_output_width(1, n);
  declare_continuous_state(n);
  set_sample_time(SampleTime::continuous());
}

void SteppedBeamPlant::output(const Context& ctx) const {
  const int k = model_.modes();
  const double* x = state(ctx);
  double y = 0.0;
  for (int r = 0; r < k; ++r) y += model_.output(r) * x[r];  // Eq. (6.15)
  out(0)[0] = y;
  if (outputs()[1].needed) std::copy_n(x, 2 * k, out(1));
}

void SteppedBeamPlant::derivatives(const Context& ctx, double* dxdt) const {
  rhs_.evaluate(state(ctx), in(0), dxdt);
}

bool SteppedBeamPlant::linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const {
  return rhs_.write(a, b);
}

modal::ModeTable SteppedBeamPlant::mode_table(int points) const {
  return modal::sample_modes(modes_, modes_.beam().total_length(), points);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::SteppedBeamPlant);
