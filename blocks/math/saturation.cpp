#include "blocks/math/saturation.hpp"

#include <limits>

#include "framework/registry.hpp"

namespace piezosim::blocks {

BlockDescription Saturation::description() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  BlockDescription d;
  d.type = "math.saturation";
  d.doc = "y = u clipped to [lower, upper], elementwise.";
  d.input("u", kInferredWidth, "", "input (width inferred)")
      .output("y", kInferredWidth, "", "the clipped input")
      .param(Param::number("lower", "", "lower limit (default: none)").defaults_to(-kInf))
      .param(Param::number("upper", "", "upper limit (default: none)").defaults_to(kInf));
  return d;
}

Saturation::Saturation(const BlockArgs& args)
    : Block(args), lower_(args.params->number("lower")), upper_(args.params->number("upper")) {
  if (!(lower_ <= upper_)) {
    throw ParameterError("upper", "must be >= `lower`", "swap `lower` and `upper`");
  }
}

void Saturation::output(const Context& ctx) {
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
