// hysteresis.memory_exponential: the memory-based hysteresis model with exponential mapping,
// Eq. (2.6)–(2.10), with memory allocation (§2.3.4).
#pragma once

#include "blocks/hysteresis/memory_block.hpp"

namespace piezosim::blocks {

/// Input u (V) in `range`, output y in `output_range`. Every curve between two points is
/// x(v) = k (1 + a e^{−τ(v − v1)})(v − v1) + x1 with k fixing the end point, Eq. (2.6)–(2.7);
/// (a, τ) are those of the ascending or the descending reference curve. Turning points are kept
/// in a fixed-capacity memory (see hysteresis::MemoryMachine); after passing a stored target
/// the path continues on the stored broken curve, as Eq. (2.8)/(2.10) do — for the exponential
/// mapping a curve restarted at the passed point would not coincide with it (no Theorem 2.16).
/// An input outside `range` is a RunError. Static, rate independent, direct feedthrough.
class MemoryExponential final : public MemoryModelBlock<hysteresis::ExponentialMappingFamily> {
 public:
  static BlockDescription description();
  explicit MemoryExponential(const BlockArgs& args);
};

}  // namespace piezosim::blocks
