// math.saturation: y = min(max(u, lower), upper), elementwise.
#include <limits>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

class Saturation final : public Block {
 public:
  static BlockDescription description();
  explicit Saturation(const BlockArgs& args);

  void output(const Context& ctx) const override;

 private:
  double lower_;
  double upper_;
};

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
const NumberParam kLower = Param::number("lower", "", "lower limit (default: none)")
                               .admits_minus_infinity()
                               .defaults_to(-kInf);
const NumberParam kUpper =
    Param::number("upper", "", "upper limit (default: none)").admits_infinity().defaults_to(kInf);
}  // namespace

BlockDescription Saturation::description() {
  return BlockDescription{"math.saturation", "y = u clipped to [lower, upper], elementwise."}
      .input("u", kInferredWidth, "", "input (width inferred)")
      .output("y", kInferredWidth, "", "the clipped input")
      .param(kLower)
      .param(kUpper);
}

Saturation::Saturation(const BlockArgs& args)
    : Block(args), lower_(kLower.read(args)), upper_(kUpper.read(args)) {
  if (!(lower_ <= upper_)) {
    throw kUpper.error("must be >= `lower`", "swap `lower` and `upper`");
  }
}

void Saturation::output(const Context& ctx) const {
  (void)ctx;
  const double* u = in(0);
  double* y = out(0);
  for (int i = 0, n = out_width(0); i < n; ++i) {
    const double v = u[i] < lower_ ? lower_ : u[i];
    y[i] = v > upper_ ? upper_ : v;
  }
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Saturation);
