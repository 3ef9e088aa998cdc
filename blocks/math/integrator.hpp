// math.integrator: y = x, dx/dt = u.
#pragma once

#include <vector>

#include "framework/block.hpp"

namespace piezosim::blocks {

/// A continuous integrator, one state per input entry. A scalar `initial` leaves the width
/// inferred (the state size is then declared in finalize_widths()); a list fixes the width.
/// The output is the state: no feedthrough from u.
class Integrator final : public Block {
 public:
  static BlockDescription description();
  explicit Integrator(const BlockArgs& args);

  void finalize_widths() override;
  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void derivatives(const Context& ctx, double* dxdt) const override;

 private:
  std::vector<double> initial_;
  bool broadcast_ = false;  // scalar initial, width inferred
};

}  // namespace piezosim::blocks
