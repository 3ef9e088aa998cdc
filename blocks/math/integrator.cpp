// math.integrator: y = x, dx/dt = u.
#include <algorithm>
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// A continuous integrator, one state per input entry. A scalar `initial` leaves the width
/// inferred (the state size is then declared in finalize_widths()); a list fixes the width.
/// The output is the state: no feedthrough from u.
class Integrator final : public Block {
 public:
  static BlockDescription description();
  explicit Integrator(const BlockArgs& args);

  void finalize_widths() override;
  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;

 private:
  std::vector<double> initial_;
  bool broadcast_ = false;  // scalar initial, width inferred
};

namespace {
const MatrixParam kInitial =
    Param::matrix("initial", "", "initial value: a number (every entry) or a list")
        .defaults_to(0.0)
        .non_empty();
}  // namespace

BlockDescription Integrator::description() {
  return BlockDescription{"math.integrator",
                          "y(t) = initial + ∫ u dt (continuous state; no feedthrough)."}
      .input("u", kInferredWidth, "", "the rate (width inferred, or that of `initial`)",
             /*feedthrough=*/false)
      .output("y", kInferredWidth, "", "the integral")
      .param(kInitial);
}

Integrator::Integrator(const BlockArgs& args) : Block(args) {
  const Eigen::MatrixXd& init = kInitial.read(args);
  if (init.rows() != 1 && init.cols() != 1) {
    throw kInitial.error("must be a number or a list, got a " + std::to_string(init.rows()) + "×" +
                         std::to_string(init.cols()) + " matrix");
  }
  initial_.assign(init.data(), init.data() + init.size());
  broadcast_ = initial_.size() == 1;
  if (!broadcast_) {
    const int width = static_cast<int>(initial_.size());
    set_input_width(0, width);
    set_output_width(0, width);
    declare_continuous_state(width);
  }
  set_sample_time(SampleTime::continuous());
}

void Integrator::finalize_widths() {
  if (broadcast_) {
    const int width = in_width(0);
    set_output_width(0, width);
    declare_continuous_state(width);
    initial_.assign(static_cast<std::size_t>(width), initial_.front());
  }
}

void Integrator::initialize(double* x0) { std::copy(initial_.begin(), initial_.end(), x0); }

void Integrator::output(const Context& ctx) const { std::copy_n(state(ctx), out_width(0), out(0)); }

void Integrator::derivatives(const Context& ctx, double* dxdt) const {
  (void)ctx;
  std::copy_n(in(0), in_width(0), dxdt);
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Integrator);
