// math.saturation: y = min(max(u, lower), upper), elementwise.
#pragma once

#include "framework/block.hpp"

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

}  // namespace piezosim::blocks
