// plant.state_space: x' = A x + B u, y = C x + D u.
#include <Eigen/Dense>
#include <algorithm>
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/linear_rhs.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// A linear time-invariant plant. With n states, m inputs and p outputs, A is n×n, B n×m,
/// C p×n and D p×m (D defaults to zero). u has width m and y width p. u feeds y through only
/// when D has a nonzero entry; otherwise the plant breaks algebraic loops.
class StateSpacePlant final : public Block {
 public:
  static BlockDescription description();
  explicit StateSpacePlant(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;
  bool linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const override;

 private:
  /// Up to this many states plus inputs, the derivative is one small product on the stack.
  Eigen::MatrixXd a_;
  Eigen::MatrixXd b_;
  LinearRhs rhs_;  ///< dx/dt = A x + B u, for derivatives() and linear_dynamics()
  Eigen::MatrixXd c_;
  Eigen::MatrixXd d_;
  std::vector<double> x0_;
  bool has_feedthrough_ = false;
};

namespace {
std::string dims(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "×" + std::to_string(m.cols());
}
std::string dims(Eigen::Index r, Eigen::Index c) {
  return std::to_string(r) + "×" + std::to_string(c);
}
}  // namespace

namespace {
const MatrixParam kA =
    Param::matrix("A", "1/s", "state matrix, n×n, as a list of rows").required().non_empty();
const MatrixParam kB =
    Param::matrix("B", "", "input matrix, n×m (a single row of n values is read as a column)")
        .required()
        .non_empty();
const MatrixParam kC = Param::matrix("C", "", "output matrix, p×n").required().non_empty();
const MatrixParam kD = Param::matrix("D", "", "feedthrough matrix, p×m (default: zero)");
const NumbersParam kX0 = Param::numbers("x0", "", "initial state, n values (default: zero)")
                             .defaults_to(std::vector<double>{});
}  // namespace

BlockDescription StateSpacePlant::description() {
  return BlockDescription{"plant.state_space", "Linear plant x' = A x + B u, y = C x + D u."}
      .input("u", kInferredWidth, "", "input (width = columns of B); feeds y only when D ≠ 0")
      .output("y", kInferredWidth, "", "output (width = rows of C)")
      .param(kA)
      .param(kB)
      .param(kC)
      .param(kD)
      .param(kX0);
}

StateSpacePlant::StateSpacePlant(const BlockArgs& args)
    : Block(args), a_(kA.read(args)), b_(kB.read(args)), c_(kC.read(args)) {
  const Eigen::Index n = a_.rows();
  if (a_.cols() != n) {
    throw kA.error("must be square, got " + dims(a_), "write A as a list of n rows of n values");
  }
  if (b_.rows() == 1 && n > 1 && b_.cols() == n) b_.transposeInPlace();  // [b1, …, bn] → column
  if (b_.rows() != n) {
    throw kB.error(
        "must have " + std::to_string(n) + " rows (A is " + dims(a_) + "), got " + dims(b_),
        "B is n×m: one row per state, one column per input");
  }
  const Eigen::Index m = b_.cols();
  if (c_.cols() != n) {
    throw kC.error(
        "must have " + std::to_string(n) + " columns (A is " + dims(a_) + "), got " + dims(c_),
        "C is p×n: one row per output, one column per state");
  }
  const Eigen::Index p = c_.rows();
  if (kD.given(args)) {
    d_ = kD.read(args);
    if (d_.rows() == 1 && d_.cols() == 1 && d_(0, 0) == 0.0) d_ = Eigen::MatrixXd::Zero(p, m);
    if (d_.rows() != p || d_.cols() != m) {
      throw kD.error("must be " + dims(p, m) + " (C is " + dims(c_) + ", B is " + dims(b_) +
                         "), got " + dims(d_),
                     "D is p×m: one row per output, one column per input");
    }
  } else {
    d_ = Eigen::MatrixXd::Zero(p, m);
  }
  has_feedthrough_ = (d_.array() != 0.0).any();

  x0_ = kX0.read(args);
  if (x0_.empty()) x0_.assign(static_cast<std::size_t>(n), 0.0);
  if (static_cast<Eigen::Index>(x0_.size()) != n) {
    throw kX0.error("must have " + std::to_string(n) + " values (A is " + dims(a_) + "), got " +
                    std::to_string(x0_.size()));
  }

  rhs_ = LinearRhs(a_, b_);

  set_input_width(0, static_cast<int>(m));
  set_output_width(0, static_cast<int>(p));
  mutable_inputs()[0].feedthrough = has_feedthrough_;
  declare_continuous_state(static_cast<int>(n));
  set_sample_time(SampleTime::continuous());
}

void StateSpacePlant::initialize(double* x0) { std::copy(x0_.begin(), x0_.end(), x0); }

void StateSpacePlant::output(const Context& ctx) const {
  // y = C x (+ D u) as plain loops over C's columns: at plant sizes Eigen's dynamic-size
  // product costs more in dispatch than in arithmetic (W3: 1 × 8, evaluated at every row).
  const int p = static_cast<int>(c_.rows());
  const int n = static_cast<int>(c_.cols());
  const double* x = state(ctx);
  const double* c = c_.data();  // column-major
  double* y = out(0);
  if (p == 1) {
    // One output, the usual case: a dot product, two columns to an SSE2 register.
    using Pair = double __attribute__((vector_size(16), aligned(8), may_alias));
    Pair pairs = {0.0, 0.0};
    int j = 0;
    for (; j + 2 <= n; j += 2) {
      pairs += *reinterpret_cast<const Pair*>(c + j) * *reinterpret_cast<const Pair*>(x + j);
    }
    double sum = pairs[0] + pairs[1];
    if (j < n) sum += c[j] * x[j];
    y[0] = sum;
  } else {
    for (int i = 0; i < p; ++i) {
      double sum = 0.0;
      for (int j = 0; j < n; ++j) sum += c[static_cast<std::ptrdiff_t>(j) * p + i] * x[j];
      y[i] = sum;
    }
  }
  // Read u only with feedthrough: without it the engine may evaluate y before u is computed.
  if (has_feedthrough_) {
    const int m = static_cast<int>(d_.cols());
    const double* d = d_.data();
    const double* u = in(0);
    for (int i = 0; i < p; ++i) {
      double sum = y[i];
      for (int j = 0; j < m; ++j) sum += d[static_cast<std::ptrdiff_t>(j) * p + i] * u[j];
      y[i] = sum;
    }
  }
}

void StateSpacePlant::derivatives(const Context& ctx, double* dxdt) const {
  rhs_.evaluate(state(ctx), in(0), dxdt);
}

bool StateSpacePlant::linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const {
  return rhs_.write(a, b);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::StateSpacePlant);
