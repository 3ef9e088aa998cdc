// hysteresis.memory_exponential_inverse: the inverse memory-based model, Eq. (2.25)–(2.28),
// for feedforward hysteresis compensation (§2.3.5).
#pragma once

#include "blocks/hysteresis/memory_block.hpp"

namespace piezosim::blocks {

/// Input y (the desired displacement, inside `range`), output u (voltage, in `output_range`).
/// The same machine as hysteresis.memory_exponential with the axes exchanged: every curve is
/// v(x) = k' (1 + a' e^{−τ'(x − x1)})(x − x1) + v1, Eq. (2.27)–(2.28), with the inverse model's
/// own shaping parameters a', τ' (identified on the inverse response, Fig. 2.21; the paper's
/// −0.46, −0.20 ascending and −0.68, 0.18 descending). Turning points of the desired trajectory
/// are recorded, wiped and allocated exactly as in the direct model.
class MemoryExponentialInverse final
    : public MemoryModelBlock<hysteresis::ExponentialMappingFamily> {
 public:
  static BlockDescription description();
  explicit MemoryExponentialInverse(const BlockArgs& args);
};

}  // namespace piezosim::blocks
