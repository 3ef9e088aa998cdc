// math.product: elementwise product and quotient, one input per character of `ops`.
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/parameter_handle.hpp"
#include "framework/registry.hpp"

namespace piezosim::blocks {

/// `ops = "**/"` declares inputs u1, u2, u3 and computes y = 1·u1·u2/u3 elementwise (each
/// character multiplies or divides the running product, which starts at 1, so "/" alone is
/// 1/u1). Input widths are inferred and must agree. A division by zero gives ±inf or NaN,
/// which the engine reports as a non-finite output.
class Product final : public Block {
 public:
  static BlockDescription description();
  explicit Product(const BlockArgs& args);

  void finalize_widths() override;
  void output(const Context& ctx) const override;

 private:
  std::vector<bool> divide_;  // per input: true = divide, false = multiply
};

namespace {
const StringParam kOps = Param::string("ops", "one '*' or '/' per input, e.g. \"*/\" for u1/u2")
                             .defaults_to(std::string("**"));
}  // namespace

BlockDescription Product::description() {
  return BlockDescription{
      "math.product",
      "y = u1 · u2 · … elementwise; `ops` gives '*' (multiply) or '/' (divide) per input."}
      .variadic_input("u1, u2, …", "", "inputs, one per character of `ops` (same inferred width)")
      .output("y", kInferredWidth, "", "the product (width of the inputs)")
      .param(kOps);
}

Product::Product(const BlockArgs& args) : Block(args) {
  const std::string& ops = kOps.read(args);
  if (ops.empty()) {
    throw kOps.error("must have at least one character", "write e.g. \"**\"");
  }
  for (std::size_t i = 0; i < ops.size(); ++i) {
    if (ops[i] != '*' && ops[i] != '/') {
      throw kOps.error(std::string("character ") + std::to_string(i + 1) + " is '" + ops[i] +
                           "'; only '*' and '/' are allowed",
                       "write one '*' or '/' per input, e.g. \"*/\"");
    }
    divide_.push_back(ops[i] == '/');
    declare_input(numbered_port("u", i + 1), kInferredWidth, "", true);
  }
}

void Product::finalize_widths() {
  const int width = in_width(0);
  for (int i = 1; i < static_cast<int>(divide_.size()); ++i) {
    if (in_width(i) != width) {
      throw kOps.error("inputs must have the same width, but u1 has " + std::to_string(width) +
                           " and u" + std::to_string(i + 1) + " has " + std::to_string(in_width(i)),
                       "connect signals of equal width");
    }
  }
  set_output_width(0, width);
}

void Product::output(const Context& ctx) const {
  (void)ctx;
  double* y = out(0);
  const int width = out_width(0);
  for (int j = 0; j < width; ++j) y[j] = 1.0;
  for (std::size_t i = 0; i < divide_.size(); ++i) {
    const double* u = in(static_cast<int>(i));
    if (divide_[i]) {
      for (int j = 0; j < width; ++j) y[j] /= u[j];
    } else {
      for (int j = 0; j < width; ++j) y[j] *= u[j];
    }
  }
}

}  // namespace piezosim::blocks

PZ_REGISTER_BLOCK(piezosim::blocks::Product);
