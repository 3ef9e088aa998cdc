// math.gain: y = gain·u, elementwise for a scalar gain, a matrix product for a matrix gain.
#pragma once

#include <Eigen/Dense>

#include "framework/block.hpp"

namespace piezosim::blocks {

/// A number k gives y = k·u elementwise with the width of u inferred. An m×n matrix G gives
/// y = G·u with u of width n and y of width m (so a single row [g1, …, gn] is a dot product,
/// and [[g1], …, [gm]] broadcasts a scalar input to m outputs).
class Gain final : public Block {
 public:
  static BlockDescription description();
  explicit Gain(const BlockArgs& args);

  void output(const Context& ctx) const override;

 private:
  Eigen::MatrixXd matrix_;
  double scalar_ = 1.0;
  bool is_scalar_ = true;
};

}  // namespace piezosim::blocks
