// plant.transfer_function: H(s) = num(s)/den(s), realised in controllable canonical form.
#include <algorithm>
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// num and den list coefficients in descending powers of s. After dividing by den[0]:
///   H(s) = (b0 sⁿ + b1 sⁿ⁻¹ + … + bn) / (sⁿ + a1 sⁿ⁻¹ + … + an),
/// with num padded on the left to n + 1 coefficients. The controllable canonical form is
///   x1' = x2, …, x(n−1)' = xn,   xn' = u − (an x1 + a(n−1) x2 + … + a1 xn),
///   y = Σ_i (b(n+1−i) − b0·a(n+1−i))·x_i + b0·u,
/// since (sI − A)⁻¹B = [1, s, …, sⁿ⁻¹]ᵀ/den(s) and num(s) − b0·den(s) is the strictly proper
/// remainder. u feeds y through only when deg num = deg den (b0 ≠ 0). The state starts at 0.
class TransferFunctionPlant final : public Block {
 public:
  static BlockDescription description();
  explicit TransferFunctionPlant(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;
  bool linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const override;

 private:
  std::vector<double> a_;  // a_[i] multiplies x_{i+1} in xn': a(n−i)
  std::vector<double> c_;  // c_[i] multiplies x_{i+1} in y
  double d_ = 0.0;         // b0
};

namespace {
const NumbersParam kNum =
    Param::numbers("num", "", "numerator coefficients, highest power of s first")
        .required()
        .non_empty();
const NumbersParam kDen = Param::numbers("den", "",
                                         "denominator coefficients, highest power of s first "
                                         "(den[0] ≠ 0)")
                              .required()
                              .non_empty();
}  // namespace

BlockDescription TransferFunctionPlant::description() {
  return BlockDescription{"plant.transfer_function",
                          "Linear plant H(s) = num(s)/den(s) (descending powers of s), proper."}
      .input("u", 1, "", "input; feeds y only when deg num = deg den")
      .output("y", 1, "", "output")
      .param(kNum)
      .param(kDen);
}

TransferFunctionPlant::TransferFunctionPlant(const BlockArgs& args) : Block(args) {
  std::vector<double> num = kNum.read(args);
  const std::vector<double>& den = kDen.read(args);
  if (den.front() == 0.0) {
    throw kDen.error("the leading coefficient den[0] must be nonzero",
                     "drop leading zeros: den lists the highest power of s first");
  }
  // Leading zeros of num do not raise its degree.
  const auto first = std::find_if(num.begin(), num.end(), [](double v) { return v != 0.0; });
  num.erase(num.begin(), first);
  if (num.empty()) num.push_back(0.0);
  const std::size_t n = den.size() - 1;
  if (num.size() > den.size()) {
    throw kNum.error("has degree " + std::to_string(num.size() - 1) +
                         ", above the degree of den (" + std::to_string(n) +
                         "): the transfer function is not proper",
                     "a physical plant needs deg num <= deg den");
  }
  const double lead = den.front();
  std::vector<double> a(n + 1);  // a[k]: coefficient of s^(n−k), a[0] = 1
  std::vector<double> b(n + 1, 0.0);
  for (std::size_t k = 0; k <= n; ++k) a[k] = den[k] / lead;
  std::copy(num.begin(), num.end(), b.begin() + static_cast<std::ptrdiff_t>(n + 1 - num.size()));
  for (double& v : b) v /= lead;

  d_ = b[0];
  a_.resize(n);
  c_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    a_[i] = a[n - i];
    c_[i] = b[n - i] - d_ * a[n - i];
  }
  mutable_inputs()[0].feedthrough = d_ != 0.0;
  declare_continuous_state(static_cast<int>(n));
  set_sample_time(n == 0 ? SampleTime::inherited() : SampleTime::continuous());
}

void TransferFunctionPlant::initialize(double* x0) { std::fill_n(x0, a_.size(), 0.0); }

void TransferFunctionPlant::output(const Context& ctx) const {
  const double* x = state(ctx);
  double y = 0.0;
  for (std::size_t i = 0; i < c_.size(); ++i) y += c_[i] * x[i];
  if (d_ != 0.0) y += d_ * in(0)[0];  // u is only read with feedthrough
  out(0)[0] = y;
}

void TransferFunctionPlant::derivatives(const Context& ctx, double* dxdt) const {
  const std::size_t n = a_.size();
  if (n == 0) return;
  const double* x = state(ctx);
  double last = in(0)[0];
  for (std::size_t i = 0; i < n; ++i) last -= a_[i] * x[i];
  for (std::size_t i = 0; i + 1 < n; ++i) dxdt[i] = x[i + 1];
  dxdt[n - 1] = last;
}

bool TransferFunctionPlant::linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const {
  // The controllable canonical form that derivatives() evaluates.
  const auto n = static_cast<Eigen::Index>(a_.size());
  if (n == 0) return false;
  *a = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i) (*a)(i, i + 1) = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) (*a)(n - 1, i) = -a_[static_cast<std::size_t>(i)];
  *b = Eigen::MatrixXd::Zero(n, 1);
  (*b)(n - 1, 0) = 1.0;
  return true;
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::TransferFunctionPlant);
