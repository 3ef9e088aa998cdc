// control.robust_adaptive: the Lyapunov-based robust adaptive controller of §3.4.4, sampled.
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// One axis of Eq. (3.11), m ẍ + c ẋ + k x = v + r·y_c + p, controlled by the soft switching
/// law (3.23) with the projection adaptation (3.24)–(3.25); signs re-derived from the Lyapunov
/// function (3.17) in docs/control.md. At each hit k, with T the period:
///   ẋ_k = (x_k − x_{k−1})/T, low-passed when velocity_filter > 0 (ẋ_0 = 0)
///   e = r − x,  ė = dr − ẋ,  s = ė + σe,  ν = ddr + σė                       Eq. (3.12)
///   u = m̂ν + ĉẋ + k̂x − r̂y_c − p̂₀ + η₁s + η₂ sat(s/ε)   (sgn(s) when "sgn")  Eq. (3.23)/(3.14)
///   θ̂_{k+1} = clamp(θ̂_k + (T/kᵢ)·χᵢ, θmin, θmax),  χ = (sν, sẋ, sx, −s·y_c, −s)  Eq. (3.25)
/// The clamp is the sampled projection (3.24): a step outward at a bound is dropped, one that
/// would cross it ends on it. The estimates u used are θ̂_k; update() advances them.
/// `active` (rising edge, as the supervisor of §4.4 drives it): the estimates go back to their
/// initial values, the present position becomes the origin, x → x − x(t_si) (Eq. 4.7–4.8), and
/// u from then on is the increment vᵢ of Eq. (4.5). While active is 0 the estimates hold.
class RobustAdaptive final : public Block {
 public:
  static constexpr int kEstimates = 5;  // m̂, ĉ, k̂, r̂, p̂₀
  using Estimates = std::array<double, kEstimates>;

  static BlockDescription description();
  explicit RobustAdaptive(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void update(const Context& ctx) override;
  /// `ultimate_bound` β of Eq. (3.36) (sat only) and `boundary_layer_gain`, the sampled loop's
  /// (η₁ + η₂/ε)·T/m̂(0) (η₁·T/m̂(0) for sgn): the s-loop is stable below 2 (docs/control.md).
  void report(MetricSink& sink) const override;

 private:
  /// What one hit computes from the inputs and the stored state.
  struct Step {
    Estimates estimates;  // θ̂_k, the ones u uses
    Estimates next;       // θ̂_{k+1}
    double position;      // x_k in the controller's coordinates
    double velocity;      // ẋ_k
    double origin;        // x(t_si) in measured coordinates
    double sliding;       // s_k
    double u;
    bool active;
  };
  Step compute() const;
  /// Eq. (3.11) from ωn, ζ, a and b with p₀ = 0, or `initial_estimates`.
  static Estimates initial_estimates(const BlockArgs& args);

  double period_;  // T, s
  double sigma_;
  double epsilon_;
  double inverse_epsilon_;
  double eta1_;
  double eta2_;
  bool hard_switching_;
  double filter_alpha_;     // weight of the new backward difference; 1 = plain difference
  Estimates rate_scale_{};  // T/kᵢ
  Estimates initial_{};
  Estimates lower_{};
  Estimates upper_{};

  // Discrete state at hit k − 1.
  Estimates estimates_{};
  double previous_y_ = 0.0;  // measured x_{k−1}
  double velocity_ = 0.0;    // ẋ_{k−1}
  double origin_ = 0.0;
  bool first_hit_ = true;
  bool was_active_ = true;  // in charge at t = 0 keeps the original coordinates
};

namespace {
constexpr int kR = 0;
constexpr int kDr = 1;
constexpr int kDdr = 2;
constexpr int kY = 3;
constexpr int kCoupling = 4;
constexpr int kActive = 5;
constexpr int kOutU = 0;
constexpr int kOutS = 1;
constexpr int kOutEstimates = 2;
constexpr double kInf = std::numeric_limits<double>::infinity();
const char* const kEstimateNames[RobustAdaptive::kEstimates] = {"m", "c", "k", "r", "p0"};

const PeriodParam& kPeriod = sample_period_param();
const PeriodParam& kOffset = first_hit_offset_param();
const NumberParam kSigma =
    Param::number("sigma", "1/s", "σ of the sliding variable s = ė + σe (Eq. 3.12)")
        .positive()
        .defaults_to(500.0);
const NumberParam kEpsilon =
    Param::number("epsilon", "m/s", "boundary layer ε of sat(s/ε) (Eq. 3.22)")
        .positive()
        .defaults_to(0.01);
const NumberParam kEta1 = Param::number("eta1", "V·s/m", "gain η₁ of the linear term η₁s")
                              .non_negative()
                              .defaults_to(300.0);
const NumberParam kEta2 =
    Param::number("eta2", "V", "gain η₂ of the switching term; bounds |p̃| (Eq. 3.21)")
        .non_negative()
        .defaults_to(20.0);
const StringParam kSwitching =
    Param::string("switching", "sat: the soft law (3.23); sgn: the hard law (3.14)")
        .one_of({"sat", "sgn"})
        .defaults_to(std::string("sat"));
const NumbersParam kAdaptationGains =
    Param::numbers("adaptation_gains", "",
                   "k1…k5: each adaptation integral of Eq. (3.25) is scaled by 1/kᵢ (SI)")
        .of_length(RobustAdaptive::kEstimates)
        .positive()
        .defaults_to(std::vector<double>{20.0, 2e-9, 5e-14, 1e-10, 2e-6});
const NumbersParam kInitialEstimates =
    Param::numbers("initial_estimates", "",
                   "[m, c, k, r, p0] at t = 0 (V·s²/m, V·s/m, V/m, V/m, V); instead of wn, zeta, "
                   "gain, coupling_gain")
        .of_length(RobustAdaptive::kEstimates);
const NumberParam kWn =
    Param::number("wn", "rad/s", "ωn of the stage, for Eq. (3.11) (with zeta, gain)").positive();
const NumberParam kZeta =
    Param::number("zeta", "1", "ζ of the stage, for Eq. (3.11)").non_negative();
const NumberParam kGain =
    Param::number("gain", "m/V", "a of the stage, for Eq. (3.11): k = 1/a").positive();
const NumberParam kCouplingGain =
    Param::number("coupling_gain", "1", "b of the stage, for Eq. (3.11): r = b/a (default 0)");
const NumbersParam kLowerBounds =
    Param::numbers("lower_bounds", "", "θmin of the projection (3.24), 5 values (default: none)")
        .of_length(RobustAdaptive::kEstimates);
const NumbersParam kUpperBounds =
    Param::numbers("upper_bounds", "", "θmax of the projection (3.24), 5 values (default: none)")
        .of_length(RobustAdaptive::kEstimates);
const NumberParam kVelocityFilter =
    Param::number("velocity_filter", "Hz",
                  "cutoff of a first-order filter on the backward difference; 0 = none")
        .non_negative()
        .defaults_to(0.0);
}  // namespace

BlockDescription RobustAdaptive::description() {
  return BlockDescription{
      "control.robust_adaptive",
      "Robust adaptive sliding control (Eq. 3.23) with projection adaptation (Eq. 3.25)."}
      .input("r", 1, "m", "desired position x_d")
      .input("dr", 1, "m/s", "desired velocity")
      .input("ddr", 1, "m/s^2", "desired acceleration")
      .input("y", 1, "m", "measured position x")
      .optional_input("coupling", 1, "m", "the other axis' position y_c, for the r̂ term")
      .optional_input("active", 1, "1",
                      "rising edge: restart (Eq. 4.7–4.8); 0: output not in use (default 1)", 1.0)
      .output("u", 1, "V", "control voltage, held between hits")
      .output("s", 1, "m/s", "sliding variable s = ė + σe")
      .output("estimates", kEstimates, "", "m̂, ĉ, k̂, r̂, p̂₀ in use at this hit")
      .param(kPeriod)
      .param(kOffset)
      .param(kSigma)
      .param(kEpsilon)
      .param(kEta1)
      .param(kEta2)
      .param(kSwitching)
      .param(kAdaptationGains)
      .param(kInitialEstimates)
      .param(kWn)
      .param(kZeta)
      .param(kGain)
      .param(kCouplingGain)
      .param(kLowerBounds)
      .param(kUpperBounds)
      .param(kVelocityFilter);
}

RobustAdaptive::Estimates RobustAdaptive::initial_estimates(const BlockArgs& args) {
  const bool any_stage =
      kWn.given(args) || kZeta.given(args) || kGain.given(args) || kCouplingGain.given(args);
  if (kInitialEstimates.given(args)) {
    if (any_stage) {
      throw kInitialEstimates.error("is given together with wn/zeta/gain/coupling_gain",
                                    "give either initial_estimates or the stage's wn, zeta, gain");
    }
    const std::vector<double>& v = kInitialEstimates.read(args);
    return {v[0], v[1], v[2], v[3], v[4]};
  }
  for (const NumberParam* p : {&kWn, &kZeta, &kGain}) {
    if (!p->given(args)) {
      throw ParameterError(p->name, "is missing",
                           "give initial_estimates = [m, c, k, r, p0], or wn, zeta and gain "
                           "(and coupling_gain) from which Eq. (3.11) gives them");
    }
  }
  const double wn = kWn.read(args);
  const double a = kGain.read(args);
  const double b = kCouplingGain.given(args) ? kCouplingGain.read(args) : 0.0;
  // Eq. (3.11): the stage (3.9) divided by a·ωn².
  return {1.0 / (a * wn * wn), 2.0 * kZeta.read(args) / (a * wn), 1.0 / a, b / a, 0.0};
}

RobustAdaptive::RobustAdaptive(const BlockArgs& args)
    : Block(args),
      period_(kPeriod.read(args).to_double()),
      sigma_(kSigma.read(args)),
      epsilon_(kEpsilon.read(args)),
      inverse_epsilon_(1.0 / epsilon_),
      eta1_(kEta1.read(args)),
      eta2_(kEta2.read(args)),
      hard_switching_(kSwitching.read(args) == "sgn"),
      initial_(initial_estimates(args)) {
  const std::vector<double>& gains = kAdaptationGains.read(args);
  const std::vector<double> unbounded(kEstimates, kInf);
  const std::vector<double>& lower = kLowerBounds.given(args) ? kLowerBounds.read(args) : unbounded;
  const std::vector<double>& upper = kUpperBounds.given(args) ? kUpperBounds.read(args) : unbounded;
  for (int i = 0; i < kEstimates; ++i) {
    rate_scale_[i] = period_ / gains[i];
    lower_[i] = kLowerBounds.given(args) ? lower[i] : -kInf;
    upper_[i] = upper[i];
    if (!(lower_[i] <= upper_[i])) {
      throw kLowerBounds.error("element " + std::to_string(i) + " (" + kEstimateNames[i] +
                                   ") is above upper_bounds' element",
                               "make every lower bound <= its upper bound");
    }
    if (!(lower_[i] <= initial_[i] && initial_[i] <= upper_[i])) {
      throw ParameterError(kInitialEstimates.given(args) ? "initial_estimates" : "lower_bounds",
                           std::string("the initial estimate of ") + kEstimateNames[i] + " (" +
                               std::to_string(initial_[i]) + ") lies outside [" +
                               std::to_string(lower_[i]) + ", " + std::to_string(upper_[i]) + "]",
                           "widen lower_bounds/upper_bounds or change the initial estimate");
    }
  }
  const double cutoff = kVelocityFilter.read(args);
  // First-order low-pass 1/(τs + 1), τ = 1/(2π f_c), discretised exactly for a held input.
  filter_alpha_ = cutoff > 0.0 ? -std::expm1(-2.0 * std::numbers::pi * cutoff * period_) : 1.0;
  set_sample_time(SampleTime::discrete(kPeriod.read(args), kOffset.read(args)));
}

void RobustAdaptive::initialize(double* x0) {
  (void)x0;
  estimates_ = initial_;
  previous_y_ = 0.0;
  velocity_ = 0.0;
  origin_ = 0.0;
  first_hit_ = true;
  was_active_ = true;
  out(kOutU)[0] = 0.0;
  out(kOutS)[0] = 0.0;
  for (int i = 0; i < kEstimates; ++i) out(kOutEstimates)[i] = initial_[i];
}

RobustAdaptive::Step RobustAdaptive::compute() const {
  Step st{};
  const double measured = in(kY)[0];
  st.active = in(kActive)[0] > 0.5;
  const bool restart = st.active && !was_active_;
  st.origin = restart ? measured : origin_;
  st.estimates = restart ? initial_ : estimates_;
  // The backward difference does not see the change of origin: ẋᵢ = ẋ (Eq. 4.3).
  const double difference = first_hit_ ? 0.0 : (measured - previous_y_) / period_;
  st.velocity = first_hit_ ? 0.0 : velocity_ + filter_alpha_ * (difference - velocity_);
  st.position = measured - st.origin;

  const double e = in(kR)[0] - st.origin - st.position;  // x_d − x(t_si) − xᵢ = e (Eq. 4.3)
  const double de = in(kDr)[0] - st.velocity;
  const double s = de + sigma_ * e;
  const double nu = in(kDdr)[0] + sigma_ * de;
  const double coupling = in(kCoupling)[0];
  st.sliding = s;
  // Eq. (3.22): sat(s/ε); the hard law (3.14) uses sgn(s).
  double switching = 0.0;
  if (hard_switching_) {
    switching = s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0);
  } else {
    const double z = s * inverse_epsilon_;
    switching = z > 1.0 ? 1.0 : (z < -1.0 ? -1.0 : z);
  }
  const Estimates& th = st.estimates;
  // Eq. (3.23): the estimated model cancels the stage (m ẍ + c ẋ + k x − r y_c − p₀) and the
  // robust terms η₁s + η₂sat(s/ε) dominate what is left.
  st.u = th[0] * nu + th[1] * st.velocity + th[2] * st.position - th[3] * coupling - th[4] +
         eta1_ * s + eta2_ * switching;

  // Eq. (3.25), signs from V̇ of (3.17): each bracket of (3.19) must vanish.
  const Estimates regressor = {s * nu, s * st.velocity, s * st.position, -s * coupling, -s};
  for (int i = 0; i < kEstimates; ++i) {
    if (!st.active) {
      st.next[i] = th[i];
      continue;
    }
    // Eq. (3.24), sampled: clamping drops an outward step at a bound, ends one that crosses it.
    const double stepped = th[i] + rate_scale_[i] * regressor[i];
    st.next[i] = stepped < lower_[i] ? lower_[i] : (stepped > upper_[i] ? upper_[i] : stepped);
  }
  return st;
}

void RobustAdaptive::output(const Context& ctx) const {
  (void)ctx;
  const Step st = compute();
  out(kOutU)[0] = st.u;
  out(kOutS)[0] = st.sliding;
  for (int i = 0; i < kEstimates; ++i) out(kOutEstimates)[i] = st.estimates[i];
}

void RobustAdaptive::update(const Context& ctx) {
  (void)ctx;
  const Step st = compute();
  estimates_ = st.next;
  previous_y_ = in(kY)[0];
  velocity_ = st.velocity;
  origin_ = st.origin;
  was_active_ = st.active;
  first_hit_ = false;
}

void RobustAdaptive::report(MetricSink& sink) const {
  if (!hard_switching_) {
    // Eq. (3.36): β = λ/σ with λ = η₂ε/(η₁ε + η₂).
    sink.metric(name(), "ultimate_bound", eta2_ * epsilon_ / (sigma_ * (eta1_ * epsilon_ + eta2_)),
                "m");
  }
  const double layer_gain = hard_switching_ ? eta1_ : eta1_ + eta2_ * inverse_epsilon_;
  sink.metric(name(), "boundary_layer_gain", layer_gain * period_ / initial_[0], "1");
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::RobustAdaptive);
