// math.sum: y = Σ_i sign_i·u_i, elementwise, one input per character of `signs`.
#pragma once

#include <vector>

#include "framework/block.hpp"

namespace piezosim::blocks {

/// `signs = "+-"` declares inputs u1, u2 and computes y = u1 − u2. Every input's width is
/// inferred from its driver and all must agree (checked in finalize_widths()).
class Sum final : public Block {
 public:
  static BlockDescription description();
  explicit Sum(const BlockArgs& args);

  void finalize_widths() override;
  void output(const Context& ctx) const override;

 private:
  /// Inputs wider than one: out of line, so that the scalar case needs no saved registers.
  [[gnu::noinline]] void output_vector() const;

  std::vector<double> signs_;  // +1 or −1 per input
};

}  // namespace piezosim::blocks
