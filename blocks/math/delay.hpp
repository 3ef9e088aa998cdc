// math.delay: a discrete delay line, y_k = u_{k−samples}.
#pragma once

#include <cstdint>
#include <vector>

#include "framework/block.hpp"

namespace piezosim::blocks {

/// At hit k (t = offset + k·period) the output is the input sampled `samples` hits earlier,
/// `initial` before that. The output depends only on stored samples: no feedthrough, so a
/// delay breaks an algebraic loop. initialize() writes `initial` to y, the value held before the
/// first hit.
class Delay final : public Block {
 public:
  static BlockDescription description();
  explicit Delay(const BlockArgs& args);

  void finalize_widths() override;
  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void update(const Context& ctx) override;

 private:
  std::size_t samples_;
  double initial_;
  std::vector<double> line_;  // samples_ × width ring buffer; slot head_ is the oldest
  std::size_t head_ = 0;
};

}  // namespace piezosim::blocks
