// hysteresis.modified_pi_inverse: the inverse of the modified PI operator, Eq. (2.5), built
// from the direct operator's parameters; analytic (the paper's) or exact (numerical).
#include "blocks/hysteresis/play_operator.hpp"
#include "framework/block.hpp"
#include "framework/error.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// Input y (the desired output of the direct operator), output u (the input that produces it).
///
/// method = "analytic": Eq. (2.5), u = Σ w'_i max{y − r'_i, min{y + η_i r'_i, z'_i}} with
///   w'_0 = 1/w_0, w'_i = −w_i/(W_i W_{i−1}), r'_i = Σ_{j≤i} w_j (r_i − r_j), W_i = Σ_{j≤i} w_j,
///   and η shared with the direct operator as the paper says. Exact on the ascending (virgin)
///   branch and for a uniform η; with non-uniform η it leaves a residual on descending branches
///   (ERRATA 3: 0.269 V on Table 2.1's first descent from 60 V). Initial states from Eq. (2.5),
///   z'_i = Σ_{j≤i} w_j z_i(0) + Σ_{j>i} w_j z_j(0) (ERRATA 4: 0 for a zero direct state).
/// method = "exact": keeps the direct operator's states and, at every evaluation, solves
///   Σ w_i max{u − r_i, min{u + η_i r_i, z_i}} = y for u with the states frozen (the sum is
///   continuous, piecewise linear and strictly increasing in u); commit() then advances the
///   states with that u. Identity to rounding for any η.
/// Both need thresholds increasing from r_0 = 0 and w_0 > 0; analytic needs every partial sum
/// W_i > 0, exact needs every w_i ≥ 0. report() writes w'_i and r'_i as metrics.
class ModifiedPrandtlIshlinskiiInverse final : public Block {
 public:
  static BlockDescription description();
  explicit ModifiedPrandtlIshlinskiiInverse(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void commit(const Context& ctx) override;
  void report(MetricSink& sink) const override;

  bool exact() const { return exact_; }
  /// Eq. (2.5) parameters computed from the direct ones (also for method = "exact").
  const hysteresis::PiInverseParameters& inverse_parameters() const { return inverse_; }

 private:
  double solve(double y) const;

  bool exact_ = false;
  hysteresis::PiInverseParameters inverse_;
  hysteresis::PlayBank analytic_;  // the Eq. (2.5) operator (method = "analytic")
  hysteresis::PlayBank direct_;    // the direct operator (method = "exact")
  // Cache of the last evaluation, so that commit() need not solve again (allocation-free).
  mutable bool cached_ = false;
  mutable double cached_y_ = 0.0;
  mutable double cached_u_ = 0.0;
};

namespace {
const StringParam kMethod =
    Param::string("method",
                  "\"analytic\": Eq. (2.5) with η shared (exact on rising branches or "
                  "for a uniform η); \"exact\": numerical inversion of the direct "
                  "operator at each sample")
        .one_of({"analytic", "exact"})
        .defaults_to(std::string("exact"));
}  // namespace

BlockDescription ModifiedPrandtlIshlinskiiInverse::description() {
  return BlockDescription{
      "hysteresis.modified_pi_inverse",
      "Inverse of the modified PI operator from the direct parameters: Eq. (2.5) "
      "(analytic) or a per-sample exact inversion."}
      .input("y", 1, "m", "desired output of the direct operator (the weights' output unit)")
      .output("u", 1, "V", "input of the direct operator that produces y")
      .param(hysteresis::thresholds_param())
      .param(hysteresis::weights_param())
      .param(hysteresis::eta_param())
      .param(hysteresis::initial_states_param())
      .param(kMethod)
      .plot_as("hysteresis");
}

ModifiedPrandtlIshlinskiiInverse::ModifiedPrandtlIshlinskiiInverse(const BlockArgs& args)
    : Block(args) {
  hysteresis::PiParameters p = hysteresis::read_pi_parameters(*args.params, /*has_eta=*/true);
  exact_ = kMethod.read(args) == "exact";
  const std::size_t n = p.thresholds.size();
  if (p.thresholds[0] != 0.0) {
    throw ParameterError(hysteresis::thresholds_param().name,
                         "must start with r_0 = 0 for the inverse",
                         "the inverse of Eq. (2.5) needs an operator without play "
                         "(w'_0 = 1/w_0); add a threshold 0");
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (!(p.thresholds[i] > p.thresholds[i - 1])) {
      throw ParameterError(hysteresis::thresholds_param().name,
                           "must be strictly increasing for the inverse",
                           "sort the operators by threshold (element " + std::to_string(i) +
                               " is not larger than element " + std::to_string(i - 1) + ")");
    }
  }
  if (!(p.weights[0] > 0.0)) {
    throw ParameterError(hysteresis::weights_param().name, "w_0 must be > 0 for the inverse",
                         "the zero-threshold operator's weight is the initial slope");
  }
  double partial = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    partial += p.weights[i];
    if (exact_ && p.weights[i] < 0.0) {
      throw ParameterError(hysteresis::weights_param().name,
                           "must be non-negative for method = \"exact\"",
                           "element " + std::to_string(i) +
                               " is negative: the direct operator would not be monotone");
    }
    if (!exact_ && !(partial > 0.0)) {
      throw ParameterError(hysteresis::weights_param().name,
                           "every partial sum Σ_{j≤i} w_j must be > 0",
                           "the partial sum up to element " + std::to_string(i) +
                               " is not positive: the virgin curve is not increasing");
    }
  }
  inverse_ = hysteresis::pi_inverse_parameters(p.thresholds, p.weights);
  if (exact_) {
    direct_ = hysteresis::PlayBank(p.thresholds, p.eta, p.weights, p.initial_states);
  } else {
    // Eq. (2.5) as the paper states it: the inverse reuses η_i (ERRATA 3).
    analytic_ =
        hysteresis::PlayBank(inverse_.thresholds, p.eta, inverse_.weights,
                             hysteresis::pi_inverse_initial_states(p.weights, p.initial_states));
  }
  set_needs_commit();
}

void ModifiedPrandtlIshlinskiiInverse::initialize(double* x0) {
  (void)x0;
  analytic_.reset();
  direct_.reset();
  cached_ = false;
}

double ModifiedPrandtlIshlinskiiInverse::solve(double y) const {
  if (cached_ && cached_y_ == y) return cached_u_;
  const double u = exact_ ? direct_.solve_input(y) : analytic_.output(y);
  cached_ = true;
  cached_y_ = y;
  cached_u_ = u;
  return u;
}

void ModifiedPrandtlIshlinskiiInverse::output(const Context& ctx) const {
  (void)ctx;
  out(0)[0] = solve(in(0)[0]);
}

void ModifiedPrandtlIshlinskiiInverse::commit(const Context& ctx) {
  (void)ctx;
  const double y = in(0)[0];
  if (exact_) {
    direct_.commit(solve(y));  // the direct states advance with the input that was output
  } else {
    analytic_.commit(y);
  }
  cached_ = false;
}

void ModifiedPrandtlIshlinskiiInverse::report(MetricSink& sink) const {
  for (std::size_t i = 0; i < inverse_.weights.size(); ++i) {
    sink.metric(name(), "w_prime_" + std::to_string(i), inverse_.weights[i], "V/m");
    sink.metric(name(), "r_prime_" + std::to_string(i), inverse_.thresholds[i], "m");
  }
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::ModifiedPrandtlIshlinskiiInverse);
