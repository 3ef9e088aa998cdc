// math.mux: concatenates u1, u2, … into one vector y.
#pragma once

#include <vector>

#include "framework/block.hpp"

namespace piezosim::blocks {

/// `widths = [2, 1]` declares u1 (width 2) and u2 (width 1); without `widths`, `inputs`
/// declares that many inputs of inferred width. y has the sum of the input widths.
class Mux final : public Block {
 public:
  static BlockDescription description();
  explicit Mux(const BlockArgs& args);

  void finalize_widths() override;
  void output(const Context& ctx) const override;
};

}  // namespace piezosim::blocks
