// math.product: elementwise product and quotient, one input per character of `ops`.
#pragma once

#include <vector>

#include "framework/block.hpp"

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

}  // namespace piezosim::blocks
