// math.dead_zone: zero output inside [lower, upper], the input's excess outside, elementwise.
#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// y = u − upper for u > upper, y = u − lower for u < lower, y = 0 in between (continuous,
/// slope 1 outside the zone).
class DeadZone final : public Block {
 public:
  static BlockDescription description();
  explicit DeadZone(const BlockArgs& args);

  void output(const Context& ctx) const override;

 private:
  double lower_;
  double upper_;
};

namespace {
// An infinite bound makes the zone one-sided (-inf: y = max(u − upper, 0)).
const NumberParam kLower =
    Param::number("lower", "", "start of the dead zone").admits_minus_infinity().required();
const NumberParam kUpper =
    Param::number("upper", "", "end of the dead zone").admits_infinity().required();
}  // namespace

BlockDescription DeadZone::description() {
  return BlockDescription{"math.dead_zone",
                          "y = 0 inside [lower, upper], u − upper above, u − lower below."}
      .input("u", kInferredWidth, "", "input (width inferred)")
      .output("y", kInferredWidth, "", "the input's excess over the dead zone")
      .param(kLower)
      .param(kUpper);
}

DeadZone::DeadZone(const BlockArgs& args)
    : Block(args), lower_(kLower.read(args)), upper_(kUpper.read(args)) {
  if (!(lower_ <= upper_)) {
    throw kUpper.error("must be >= `lower`", "swap `lower` and `upper`");
  }
}

void DeadZone::output(const Context& ctx) const {
  (void)ctx;
  const double* u = in(0);
  double* y = out(0);
  for (int j = 0, n = out_width(0); j < n; ++j) {
    y[j] = u[j] > upper_ ? u[j] - upper_ : (u[j] < lower_ ? u[j] - lower_ : 0.0);
  }
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::DeadZone);
