// observer.kalman: the steady-state Kalman filter (LQE), continuous or discrete at a period.
#include "blocks/observer/observer_design.hpp"
#include "blocks/observer/plant_model.hpp"
#include "framework/balancing.hpp"
#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// The model dx/dt = A x + B u + w, y = C x + v. w is white noise of intensity Q — given m×m
/// it enters through the input (w = B w_u, as an actuator's noise), given n×n on the states.
///   continuous: dx̂/dt = A x̂ + B u + L ν, ν = y − C x̂, L = P Cᵀ R⁻¹ with P from the filter
///               Riccati equation; R is the intensity of v.
///   period T:   at hit k, ν = y_k − C x̂⁻, x̂ = x̂⁻ + K ν (output), then x̂⁻ ← Φ x̂ + Γ u_k
///               (update), Φ = e^{AT}, Γ = ∫₀ᵀe^{Aτ}dτ B, K from the discrete Riccati equation
///               with Qd = ∫₀ᵀ e^{Aτ} W e^{Aᵀτ} dτ (Van Loan); R is the variance of a sample.
/// The innovation ν is an output (its whiteness is the filter's check). Design in scaled
/// coordinates (observer_design.hpp).
class KalmanObserver final : public Block, public ResolvesBlocks {
 public:
  static BlockDescription description();
  explicit KalmanObserver(const BlockArgs& args);

  void resolve(const BlockLookup& blocks) override;
  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void update(const Context& ctx) override;
  void derivatives(const Context& ctx, double* dxdt) const override;
  void report(MetricSink& sink) const override;

 private:
  void configure(const LinearModel& m);
  /// x̂ and ν from the prior `prior` and the present y (the discrete filter's measurement step).
  void correct(const double* prior) const;

  plant_model::PlantModel plant_;
  Eigen::MatrixXd q_, r_;
  double period_ = 0;  // 0: continuous
  std::vector<double> x0_;
  Eigen::MatrixXd a_, b_, c_;
  Eigen::MatrixXd gain_;  // L (continuous) or K (discrete)
  Eigen::MatrixXd phi_, gamma_;
  std::vector<double> prior_;  // discrete: x̂⁻ of the present hit
  mutable std::vector<double> corrected_;
  observer_design::Conditioning conditioning_;
};

namespace {
constexpr int kU = 0;
constexpr int kY = 1;
constexpr int kXHat = 0;
constexpr int kInnovation = 1;

const MatrixParam kQ =
    Param::matrix("Q", "",
                  "process noise intensity: m×m on the input (through B) or n×n on the states")
        .required()
        .non_empty();
const MatrixParam kR =
    Param::matrix("R", "",
                  "measurement noise, p×p: intensity (continuous) or variance of a sample (period)")
        .required()
        .non_empty();
const PeriodParam kPeriod =
    Param::period("period", "sample period of a discrete filter (default: continuous)").positive();
const NumbersParam kX0 = Param::numbers("x0", "", "initial estimate, n values (default: zero)")
                             .defaults_to(std::vector<double>{});

bool positive_definite(const Eigen::MatrixXd& m) {
  if (m.rows() != m.cols() || !m.isApprox(m.transpose())) return false;
  const Eigen::LLT<Eigen::MatrixXd> llt(m);
  return llt.info() == Eigen::Success;
}
}  // namespace

BlockDescription KalmanObserver::description() {
  return BlockDescription{"observer.kalman",
                          "Steady-state Kalman filter (LQE) from noise covariances Q, R; "
                          "continuous, or discrete at a period."}
      .input("u", kInferredWidth, "", "the plant's input (width m)", /*feedthrough=*/false)
      .input("y", kInferredWidth, "", "the plant's measured output (width p); feeds innovation")
      .output("x_hat", kInferredWidth, "", "the state estimate (width n)")
      .output("innovation", kInferredWidth, "", "ν = y − C x̂ (before the correction)")
      .param(plant_model::kA)
      .param(plant_model::kB)
      .param(plant_model::kC)
      .param(plant_model::kModel)
      .param(plant_model::kModelOutput)
      .param(kQ)
      .param(kR)
      .param(kPeriod)
      .param(kX0);
}

KalmanObserver::KalmanObserver(const BlockArgs& args)
    : Block(args), plant_(args), q_(kQ.read(args)), r_(kR.read(args)), x0_(kX0.read(args)) {
  if (kPeriod.given(args)) {
    period_ = kPeriod.read(args).to_double();
    set_sample_time(SampleTime::discrete(kPeriod.read(args)));
  } else {
    set_sample_time(SampleTime::continuous());
  }
  if (!plant_.from_block()) configure(plant_.matrices());
}

void KalmanObserver::resolve(const BlockLookup& blocks) {
  if (plant_.from_block()) configure(plant_.resolve(blocks));
}

void KalmanObserver::configure(const LinearModel& m) {
  a_ = m.a;
  b_ = m.b;
  c_ = m.c;
  const Eigen::Index n = a_.rows();
  const Eigen::Index p = c_.rows();
  if ((m.d.array() != 0.0).any()) {
    throw ParameterError(plant_.from_block() ? "model" : "C",
                         "the model has a direct feedthrough D ≠ 0",
                         "the observer expects y = C x");
  }
  Eigen::MatrixXd w;
  if (q_.rows() == b_.cols() && q_.cols() == b_.cols()) {
    w = b_ * q_ * b_.transpose();
  } else if (q_.rows() == n && q_.cols() == n) {
    w = q_;
  } else {
    throw kQ.error("must be " + std::to_string(b_.cols()) + "×" + std::to_string(b_.cols()) +
                   " (on the input) or " + std::to_string(n) + "×" + std::to_string(n) +
                   " (on the states)");
  }
  if (!w.isApprox(w.transpose()) ||
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(w).eigenvalues().minCoeff() <
          -1e-12 * w.norm()) {
    throw kQ.error("must be symmetric and positive semidefinite");
  }
  if (r_.rows() != p || r_.cols() != p || !positive_definite(r_)) {
    throw kR.error("must be a " + std::to_string(p) + "×" + std::to_string(p) +
                   " symmetric positive definite matrix (one row per output)");
  }
  try {
    if (period_ > 0) {
      // Φ and Γ from e^{[A B; 0 0]T}.
      const Eigen::Index mm = b_.cols();
      Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + mm, n + mm);
      aug.topLeftCorner(n, n) = a_;
      aug.topRightCorner(n, mm) = b_;
      const Eigen::MatrixXd e = balanced_exp(aug * period_);
      phi_ = e.topLeftCorner(n, n);
      gamma_ = e.topRightCorner(n, mm);
      const Eigen::MatrixXd qd = observer_design::discrete_process_noise(a_, w, period_);
      gain_ = observer_design::discrete_kalman_gain(phi_, c_, qd, r_,
                                                    observer_design::scaling_for(a_, c_).s);
    } else {
      gain_ = observer_design::continuous_kalman_gain(a_, c_, w, r_);
    }
  } catch (const std::invalid_argument& e) {
    throw kQ.error(std::string("and R give no filter: ") + e.what());
  }
  conditioning_ = observer_design::observability_conditioning(a_, c_);
  if (x0_.empty()) x0_.assign(static_cast<std::size_t>(n), 0.0);
  if (static_cast<Eigen::Index>(x0_.size()) != n) {
    throw kX0.error("must have " + std::to_string(n) + " values, got " +
                    std::to_string(x0_.size()));
  }
  prior_.assign(static_cast<std::size_t>(n), 0.0);
  corrected_.assign(static_cast<std::size_t>(n), 0.0);
  set_input_width(kU, static_cast<int>(b_.cols()));
  set_input_width(kY, static_cast<int>(p));
  set_output_width(kXHat, static_cast<int>(n));
  set_output_width(kInnovation, static_cast<int>(p));
  if (period_ <= 0) declare_continuous_state(static_cast<int>(n));
}

void KalmanObserver::initialize(double* x0) {
  if (period_ > 0) {
    prior_ = x0_;
    corrected_ = x0_;
    // Held before the first hit: the initial estimate and no innovation.
    if (double* xh = out(kXHat)) std::copy(x0_.begin(), x0_.end(), xh);
    if (double* nu = out(kInnovation)) std::fill_n(nu, out_width(kInnovation), 0.0);
  } else {
    std::copy(x0_.begin(), x0_.end(), x0);
  }
}

void KalmanObserver::correct(const double* prior) const {
  const Eigen::Index n = a_.rows();
  const Eigen::Index p = c_.rows();
  Eigen::Map<Eigen::VectorXd> nu(out(kInnovation), p);
  const Eigen::Map<const Eigen::VectorXd> xp(prior, n);
  nu = Eigen::Map<const Eigen::VectorXd>(in(kY), p);
  nu.noalias() -= c_ * xp;
  Eigen::Map<Eigen::VectorXd> xh(corrected_.data(), n);
  xh = xp;
  xh.noalias() += gain_ * nu;
}

void KalmanObserver::output(const Context& ctx) const {
  const Eigen::Index n = a_.rows();
  if (period_ > 0) {
    correct(prior_.data());
    std::copy_n(corrected_.data(), n, out(kXHat));
    return;
  }
  const double* x = state(ctx);
  std::copy_n(x, n, out(kXHat));
  Eigen::Map<Eigen::VectorXd> nu(out(kInnovation), c_.rows());
  nu = Eigen::Map<const Eigen::VectorXd>(in(kY), c_.rows());
  nu.noalias() -= c_ * Eigen::Map<const Eigen::VectorXd>(x, n);
}

void KalmanObserver::update(const Context& ctx) {
  (void)ctx;
  if (period_ <= 0) return;
  const Eigen::Index n = a_.rows();
  correct(prior_.data());  // x̂ at this hit, from the inputs the hit's outputs saw
  Eigen::Map<Eigen::VectorXd> xp(prior_.data(), n);
  xp.noalias() = phi_ * Eigen::Map<const Eigen::VectorXd>(corrected_.data(), n);
  xp.noalias() += gamma_ * Eigen::Map<const Eigen::VectorXd>(in(kU), b_.cols());
}

void KalmanObserver::derivatives(const Context& ctx, double* dxdt) const {
  const Eigen::Index n = a_.rows();
  const Eigen::Index p = c_.rows();
  const Eigen::Map<const Eigen::VectorXd> x(state(ctx), n);
  Eigen::Map<Eigen::VectorXd> dx(dxdt, n);
  dx.noalias() = a_ * x;
  dx.noalias() += b_ * Eigen::Map<const Eigen::VectorXd>(in(kU), b_.cols());
  // L (y − C x̂), with the innovation computed here: output() may not have run at this stage.
  for (Eigen::Index i = 0; i < p; ++i) {
    const double nu = in(kY)[i] - c_.row(i).dot(x);
    dx += gain_.col(i) * nu;
  }
}

void KalmanObserver::report(MetricSink& sink) const {
  sink.metric(name(), "observability_cond_raw", conditioning_.raw, "1");
  sink.metric(name(), "observability_cond_scaled", conditioning_.scaled, "1");
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::KalmanObserver);
