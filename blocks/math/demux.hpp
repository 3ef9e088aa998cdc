// math.demux: splits u into y1, y2, … of the given widths.
#pragma once

#include "framework/block.hpp"

namespace piezosim::blocks {

/// `widths = [2, 1]` declares y1 (width 2) and y2 (width 1); u must have width 3.
class Demux final : public Block {
 public:
  static BlockDescription description();
  explicit Demux(const BlockArgs& args);

  void output(const Context& ctx) const override;
};

}  // namespace piezosim::blocks
