// math.gain: y = gain·u, elementwise for a scalar gain, a matrix product for a matrix gain.
#include <Eigen/Dense>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// A number k gives y = k·u elementwise with the width of u inferred. An m×n matrix G gives
/// y = G·u with u of width n and y of width m (so a single row [g1, …, gn] is a dot product,
/// and [[g1], …, [gm]] broadcasts a scalar input to m outputs).
class Gain final : public Block {
 public:
  static BlockDescription description();
  explicit Gain(const BlockArgs& args);

  void output(const Context& ctx) const override;

 private:
  Eigen::MatrixXd matrix_;
  double scalar_ = 1.0;
  bool is_scalar_ = true;
};

namespace {
const MatrixParam kGain =
    Param::matrix("gain", "", "a number, or a matrix written as a list of rows")
        .required()
        .non_empty();
}  // namespace

BlockDescription Gain::description() {
  return BlockDescription{
      "math.gain",
      "y = gain·u: a number scales elementwise, an m×n matrix multiplies (u width n, y width m)."}
      .input("u", kInferredWidth, "", "input (width inferred; n for an m×n matrix gain)")
      .output("y", kInferredWidth, "", "output (width of u; m for an m×n matrix gain)")
      .param(kGain);
}

Gain::Gain(const BlockArgs& args) : Block(args), matrix_(kGain.read(args)) {
  is_scalar_ = matrix_.rows() == 1 && matrix_.cols() == 1;
  if (is_scalar_) {
    scalar_ = matrix_(0, 0);
  } else {
    set_input_width(0, static_cast<int>(matrix_.cols()));
    set_output_width(0, static_cast<int>(matrix_.rows()));
  }
}

void Gain::output(const Context& ctx) const {
  (void)ctx;
  if (is_scalar_) {
    const double* u = in(0);
    double* y = out(0);
    for (int i = 0, n = out_width(0); i < n; ++i) y[i] = scalar_ * u[i];
    return;
  }
  Eigen::Map<Eigen::VectorXd> y(out(0), matrix_.rows());
  y.noalias() = matrix_ * Eigen::Map<const Eigen::VectorXd>(in(0), matrix_.cols());
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Gain);
