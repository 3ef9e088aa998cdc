// trajectory.sine: y = offset + amplitude·sin(2π·frequency·t + phase).
#pragma once

#include "framework/block.hpp"

namespace piezosim::blocks {

class SineTrajectory final : public Block {
 public:
  static BlockDescription description();
  explicit SineTrajectory(const BlockArgs& args);

  void output(const Context& ctx) override;

 private:
  double amplitude_;
  double omega_;  // rad/s
  double phase_;
  double offset_;
};

}  // namespace piezosim::blocks
