// control.state_tracking: the second-order output-tracking laws of Chapter 5 (5.34), (5.44),
// (5.51) for SISO systems with CB = 0 and CAB ≠ 0 (a force-driven structure whose output is a
// displacement). Derivations and the corrected bound: docs/state-tracking.md.
#include <cmath>
#include <optional>

#include "blocks/observer/plant_model.hpp"
#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// e = r − C x and ė = ṙ − C A x (CB = 0, Eq. 5.32); then with g = {CAB}⁻¹
///   linear        u = g (r̈ − CA²x + k₁ė + k₂e)                        (5.34)
///   sliding       u = g (r̈ − CA²x + σė + η₁s + η₂ sgn s),  s = ė + σe  (5.43), (5.44)
///   soft_sliding  u = g (r̈ − CA²x + σė + η₁s + η₂ sat(s/ε))            (5.51), (5.52)
/// On the model itself the linear law leaves ë + k₁ė + k₂e = 0 (5.35). Continuous (evaluated
/// with its inputs) without `period`; with it, computed at the hits and held.
class StateTracking final : public Block, public ResolvesBlocks {
 public:
  static BlockDescription description();
  explicit StateTracking(const BlockArgs& args);

  void resolve(const BlockLookup& blocks) override;
  void output(const Context& ctx) const override;

 private:
  enum class Law { kLinear, kSliding, kSoftSliding };
  void configure(const LinearModel& m);

  plant_model::PlantModel plant_;
  Law law_ = Law::kLinear;
  double k1_ = 0, k2_ = 0;                  // 1/s, 1/s²
  double sigma_ = 0, eta1_ = 0, eta2_ = 0;  // 1/s, 1/s, m/s²
  double inverse_epsilon_ = 0;              // s/m
  double inverse_cab_ = 0;                  // {CAB}⁻¹
  Eigen::RowVectorXd c_, ca_, ca2_;         // C, CA, CA²
};

namespace {
constexpr int kR = 0;
constexpr int kDr = 1;
constexpr int kDdr = 2;
constexpr int kX = 3;

const StringParam kLaw =
    Param::string("law", "linear (5.34), sliding (5.44) or soft_sliding (5.51)")
        .one_of({"linear", "sliding", "soft_sliding"})
        .defaults_to(std::string("linear"));
const NumberParam kK1 = Param::number("k1", "1/s", "law = linear: gain of ė in (5.34)").positive();
const NumberParam kK2 = Param::number("k2", "1/s²", "law = linear: gain of e in (5.34)").positive();
const NumberParam kSigma =
    Param::number("sigma", "1/s", "sliding laws: slope σ of the sliding line s = ė + σe")
        .positive();
const NumberParam kEta1 = Param::number("eta1", "1/s", "sliding laws: gain η₁ of s").positive();
const NumberParam kEta2 =
    Param::number("eta2", "m/s²", "sliding laws: switching gain η₂ (≥ the disturbance bound, 5.45)")
        .non_negative();
const NumberParam kEpsilon =
    Param::number("epsilon", "m/s", "law = soft_sliding: boundary layer ε of sat(s/ε)").positive();
const PeriodParam kPeriod =
    Param::period("period", "sample period (default: continuous, evaluated with its inputs)")
        .positive();

std::string law_needs(const char* law, const char* what) {
  return std::string("law = \"") + law + "\" needs " + what;
}
}  // namespace

BlockDescription StateTracking::description() {
  return BlockDescription{"control.state_tracking",
                          "Output tracking u = {CAB}⁻¹(r̈ − CA²x + …) for CB = 0: linear (5.34), "
                          "sliding (5.44), soft_sliding (5.51)."}
      .input("r", 1, "m", "reference y_d")
      .input("dr", 1, "m/s", "its first derivative")
      .input("ddr", 1, "m/s²", "its second derivative")
      .input("x", kInferredWidth, "", "the state: a plant's x or an observer's x_hat (width n)")
      .output("u", 1, "N", "control input of the model (a force for a rod)")
      .param(plant_model::kA)
      .param(plant_model::kB)
      .param(plant_model::kC)
      .param(plant_model::kModel)
      .param(plant_model::kModelOutput)
      .param(kLaw)
      .param(kK1)
      .param(kK2)
      .param(kSigma)
      .param(kEta1)
      .param(kEta2)
      .param(kEpsilon)
      .param(kPeriod)
      .plot_as("tracking");
}

StateTracking::StateTracking(const BlockArgs& args) : Block(args), plant_(args) {
  const std::string& law = kLaw.read(args);
  law_ = law == "linear" ? Law::kLinear : law == "sliding" ? Law::kSliding : Law::kSoftSliding;
  const bool linear = law_ == Law::kLinear;
  for (const NumberParam* p : {&kK1, &kK2}) {
    if (linear && !p->given(args))
      throw ParameterError(p->name, "is missing", law_needs("linear", "k1 and k2"));
    if (!linear && p->given(args)) {
      throw ParameterError(p->name, "is used by law = \"linear\" only",
                           "the sliding laws take sigma, eta1, eta2 (and epsilon)");
    }
  }
  for (const NumberParam* p : {&kSigma, &kEta1, &kEta2}) {
    if (!linear && !p->given(args)) {
      throw ParameterError(p->name, "is missing", law_needs(law.c_str(), "sigma, eta1 and eta2"));
    }
    if (linear && p->given(args)) {
      throw ParameterError(p->name, "is used by the sliding laws only",
                           "law = \"linear\" takes k1, k2");
    }
  }
  if ((law_ == Law::kSoftSliding) != kEpsilon.given(args)) {
    throw kEpsilon.error(law_ == Law::kSoftSliding ? "is missing" : "is used by soft_sliding only",
                         "epsilon is the boundary layer of sat(s/ε) in (5.51)");
  }
  if (linear) {
    k1_ = kK1.read(args);
    k2_ = kK2.read(args);
  } else {
    sigma_ = kSigma.read(args);
    eta1_ = kEta1.read(args);
    eta2_ = kEta2.read(args);
    if (law_ == Law::kSoftSliding) inverse_epsilon_ = 1.0 / kEpsilon.read(args);
  }
  if (kPeriod.given(args)) set_sample_time(SampleTime::discrete(kPeriod.read(args)));
  if (!plant_.from_block()) configure(plant_.matrices());
}

void StateTracking::resolve(const BlockLookup& blocks) {
  if (plant_.from_block()) configure(plant_.resolve(blocks));
}

void StateTracking::configure(const LinearModel& m) {
  const char* where = plant_.from_block() ? "model" : "C";
  if (m.c.rows() != 1 || m.b.cols() != 1) {
    throw ParameterError(where,
                         "the model must have one input and one output, got " +
                             std::to_string(m.b.cols()) + " and " + std::to_string(m.c.rows()),
                         "the laws of Chapter 5 are for SISO systems");
  }
  if ((m.d.array() != 0.0).any()) {
    throw ParameterError(where, "the model has a direct feedthrough D ≠ 0",
                         "the laws need y = C x (relative degree two)");
  }
  const double cb = (m.c * m.b)(0, 0);
  const double cab = (m.c * m.a * m.b)(0, 0);
  // Eq. (5.32): the law needs CB = 0 (structural for force → displacement); relative to the
  // sizes of C and B, so that a rounding residue of a computed model passes.
  if (std::abs(cb) > 1e-12 * m.c.norm() * m.b.norm()) {
    throw ParameterError(where, "has CB = " + std::to_string(cb) + " ≠ 0",
                         "the second-order law (5.34) needs relative degree two (CB = 0)");
  }
  if (cab == 0.0 || !std::isfinite(cab)) {
    throw ParameterError(where, "has CAB = 0", "the law (5.34) divides by CAB");
  }
  inverse_cab_ = 1.0 / cab;
  c_ = m.c.row(0);
  ca_ = c_ * m.a;
  ca2_ = ca_ * m.a;
  set_input_width(kX, static_cast<int>(m.a.rows()));
}

void StateTracking::output(const Context& ctx) const {
  (void)ctx;
  const Eigen::Map<const Eigen::VectorXd> x(in(kX), c_.size());
  const double e = in(kR)[0] - c_.dot(x);     // (5.31)
  const double de = in(kDr)[0] - ca_.dot(x);  // (5.32), CB = 0
  double v = in(kDdr)[0] - ca2_.dot(x);       // r̈ − CA²x, common to (5.34), (5.44), (5.51)
  switch (law_) {
    case Law::kLinear:
      v += k1_ * de + k2_ * e;
      break;
    case Law::kSliding:
    case Law::kSoftSliding: {
      const double s = de + sigma_ * e;  // (5.43)
      double sw = 0;
      if (law_ == Law::kSliding) {
        sw = s > 0 ? 1.0 : (s < 0 ? -1.0 : 0.0);
      } else {
        const double z = s * inverse_epsilon_;  // (5.52)
        sw = z > 1 ? 1.0 : (z < -1 ? -1.0 : z);
      }
      v += sigma_ * de + eta1_ * s + eta2_ * sw;
      break;
    }
  }
  out(0)[0] = inverse_cab_ * v;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::StateTracking);
