// math.switch: y = u1 where the control input c ≥ threshold, else u2.
#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// y = u1 if c ≥ threshold, else u2 (Simulink's Switch with "u2 >= Threshold"; the ports in
/// its order u1, c, u2). u1 and u2 have one inferred width; c is a scalar that selects all.
class Switch final : public Block {
 public:
  static BlockDescription description();
  explicit Switch(const BlockArgs& args);

  void output(const Context& ctx) const override;

 private:
  double threshold_;
};

namespace {
constexpr int kU1 = 0;
constexpr int kC = 1;
constexpr int kU2 = 2;
const NumberParam kThreshold =
    Param::number("threshold", "", "u1 is passed where c ≥ threshold").defaults_to(0.0);
}  // namespace

BlockDescription Switch::description() {
  return BlockDescription{"math.switch", "y = u1 where the control input c ≥ threshold, else u2."}
      .input("u1", kInferredWidth, "", "passed where c ≥ threshold (width inferred)")
      .input("c", 1, "", "control input")
      .input("u2", kInferredWidth, "", "passed where c < threshold (width of u1)")
      .output("y", kInferredWidth, "", "the selected input")
      .param(kThreshold);
}

Switch::Switch(const BlockArgs& args) : Block(args), threshold_(kThreshold.read(args)) {}

void Switch::output(const Context& ctx) const {
  (void)ctx;
  const double* u = in(in(kC)[0] >= threshold_ ? kU1 : kU2);
  double* y = out(0);
  for (int j = 0, n = out_width(0); j < n; ++j) y[j] = u[j];
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Switch);
