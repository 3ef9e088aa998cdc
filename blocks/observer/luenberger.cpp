// observer.luenberger: the closed-loop state observer (5.36), its gain given or placed.
#include <complex>

#include "blocks/observer/observer_design.hpp"
#include "blocks/observer/plant_model.hpp"
#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// dx̂/dt = A x̂ + B u + L (y − C x̂) (5.36): the error x − x̂ obeys dx̃/dt = (A − LC) x̃ (5.38).
/// L is given, or placed from `poles` (one output) by Ackermann's formula in balanced, time-
/// scaled coordinates (observer_design.hpp): the rod model that Sect. 5.7 calls unobservable is
/// observable there (ERRATA 13). The conditioning of the observability matrix, raw and scaled,
/// is reported as metrics. A linear block: advanced exactly where its inputs are held.
class LuenbergerObserver final : public Block, public ResolvesBlocks {
 public:
  static BlockDescription description();
  explicit LuenbergerObserver(const BlockArgs& args);

  void resolve(const BlockLookup& blocks) override;
  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;
  bool linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const override;
  void report(MetricSink& sink) const override;

 private:
  void configure(const LinearModel& m);

  plant_model::PlantModel plant_;
  std::optional<Eigen::MatrixXd> gain_;  // L as given
  Eigen::MatrixXd poles_;                // 1×n real, or n×2 (re, im)
  std::vector<double> x0_;
  Eigen::MatrixXd a_lc_;  // A − L C
  Eigen::MatrixXd b_l_;   // [B L]
  observer_design::Conditioning conditioning_;
};

namespace {
constexpr int kU = 0;
constexpr int kY = 1;

const MatrixParam kL = Param::matrix("L", "1/s", "observer gain, n×p (or `poles`)");
const MatrixParam kPoles =
    Param::matrix("poles", "rad/s",
                  "eigenvalues of A − LC to place (one output): n real values, or n rows [re, im]");
const NumbersParam kX0 = Param::numbers("x0", "", "initial estimate, n values (default: zero)")
                             .defaults_to(std::vector<double>{});

std::vector<std::complex<double>> pole_list(const Eigen::MatrixXd& p) {
  std::vector<std::complex<double>> v;
  if (p.rows() == 1) {
    for (Eigen::Index j = 0; j < p.cols(); ++j) v.emplace_back(p(0, j), 0.0);
  } else if (p.cols() == 1) {
    for (Eigen::Index i = 0; i < p.rows(); ++i) v.emplace_back(p(i, 0), 0.0);
  } else {
    for (Eigen::Index i = 0; i < p.rows(); ++i) v.emplace_back(p(i, 0), p(i, 1));
  }
  return v;
}
}  // namespace

BlockDescription LuenbergerObserver::description() {
  return BlockDescription{"observer.luenberger",
                          "State observer dx̂/dt = A x̂ + B u + L(y − C x̂) (5.36); L given or "
                          "placed from `poles` in scaled coordinates."}
      .input("u", kInferredWidth, "", "the plant's input (width m)", /*feedthrough=*/false)
      .input("y", kInferredWidth, "", "the plant's measured output (width p)",
             /*feedthrough=*/false)
      .output("x_hat", kInferredWidth, "", "the state estimate (width n)")
      .param(plant_model::kA)
      .param(plant_model::kB)
      .param(plant_model::kC)
      .param(plant_model::kModel)
      .param(plant_model::kModelOutput)
      .param(kL)
      .param(kPoles)
      .param(kX0);
}

LuenbergerObserver::LuenbergerObserver(const BlockArgs& args) : Block(args), plant_(args) {
  if (kL.given(args) == kPoles.given(args)) {
    throw kL.error(kL.given(args) ? "and `poles` are both given" : "is missing",
                   "give the gain L, or the observer poles to place");
  }
  if (kL.given(args)) gain_ = kL.read(args);
  if (kPoles.given(args)) poles_ = kPoles.read(args);
  x0_ = kX0.read(args);
  set_sample_time(SampleTime::continuous());
  if (!plant_.from_block()) configure(plant_.matrices());
}

void LuenbergerObserver::resolve(const BlockLookup& blocks) {
  if (plant_.from_block()) configure(plant_.resolve(blocks));
}

void LuenbergerObserver::configure(const LinearModel& m) {
  const Eigen::Index n = m.a.rows();
  const Eigen::Index p = m.c.rows();
  if ((m.d.array() != 0.0).any()) {
    throw ParameterError(plant_.from_block() ? "model" : "C",
                         "the model has a direct feedthrough D ≠ 0",
                         "the observer expects y = C x");
  }
  Eigen::MatrixXd l;
  if (gain_) {
    l = *gain_;
    if (l.rows() == 1 && l.cols() == n && p == 1 && n > 1) l.transposeInPlace();
    if (l.rows() != n || l.cols() != p) {
      throw kL.error("must be " + std::to_string(n) + "×" + std::to_string(p) +
                     " (states × outputs), got " + std::to_string(l.rows()) + "×" +
                     std::to_string(l.cols()));
    }
  } else {
    if (p != 1) {
      throw kPoles.error("are placed for one output; the model has " + std::to_string(p),
                         "give L, or use observer.kalman for several outputs");
    }
    const auto poles = pole_list(poles_);
    if (static_cast<Eigen::Index>(poles.size()) != n) {
      throw kPoles.error("needs " + std::to_string(n) + " poles (one per state), got " +
                         std::to_string(poles.size()));
    }
    try {
      l = observer_design::place_observer(m.a, m.c, poles);
    } catch (const std::invalid_argument& e) {
      throw kPoles.error(std::string("cannot be placed: ") + e.what());
    }
  }
  conditioning_ = observer_design::observability_conditioning(m.a, m.c);
  a_lc_ = m.a - l * m.c;
  b_l_.resize(n, m.b.cols() + p);
  b_l_ << m.b, l;
  if (x0_.empty()) x0_.assign(static_cast<std::size_t>(n), 0.0);
  if (static_cast<Eigen::Index>(x0_.size()) != n) {
    throw kX0.error("must have " + std::to_string(n) + " values, got " +
                    std::to_string(x0_.size()));
  }
  set_input_width(kU, static_cast<int>(m.b.cols()));
  set_input_width(kY, static_cast<int>(p));
  set_output_width(0, static_cast<int>(n));
  declare_continuous_state(static_cast<int>(n));
}

void LuenbergerObserver::initialize(double* x0) { std::copy(x0_.begin(), x0_.end(), x0); }

void LuenbergerObserver::output(const Context& ctx) const {
  std::copy_n(state(ctx), out_width(0), out(0));
}

void LuenbergerObserver::derivatives(const Context& ctx, double* dxdt) const {
  // (A − LC) x̂ + [B L] [u; y], the form of (5.36) that needs no C x̂ of its own.
  const Eigen::Index n = a_lc_.rows();
  const Eigen::Index m = in_width(kU);
  const Eigen::Index p = in_width(kY);
  Eigen::Map<Eigen::VectorXd> dx(dxdt, n);
  dx.noalias() = a_lc_ * Eigen::Map<const Eigen::VectorXd>(state(ctx), n);
  dx.noalias() += b_l_.leftCols(m) * Eigen::Map<const Eigen::VectorXd>(in(kU), m);
  dx.noalias() += b_l_.rightCols(p) * Eigen::Map<const Eigen::VectorXd>(in(kY), p);
}

bool LuenbergerObserver::linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const {
  *a = a_lc_;
  *b = b_l_;
  return true;
}

void LuenbergerObserver::report(MetricSink& sink) const {
  sink.metric(name(), "observability_cond_raw", conditioning_.raw, "1");
  sink.metric(name(), "observability_cond_scaled", conditioning_.scaled, "1");
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::LuenbergerObserver);
