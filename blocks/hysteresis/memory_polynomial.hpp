// hysteresis.memory_polynomial: the memory-based hysteresis model with linear mapping of
// polynomial reference curves, Eq. (2.11)–(2.24), with memory allocation (§2.3.4).
#pragma once

#include "blocks/hysteresis/memory_block.hpp"

namespace piezosim::blocks {

/// Input u (V) in `range`, output y. The reference curves f_a (ascending) and f_d (descending)
/// are polynomials (Eq. (2.23)–(2.24), any degree) that rise strictly over the range; every
/// curve between two points (v1, x1) → (v2, x2) is the linear mapping Eq. (2.13),
///   x(v) = x1 + (x2 − x1)(f_r(v) − f_r(v1))/(f_r(v2) − f_r(v1)),
/// which satisfies curve alignment exactly (Theorem, Eq. (2.16)). The threshold points are
/// (v_min, f_a(v_min)) and (v_max, f_a(v_max)); the descending reference is the mapping of f_d
/// between them (f_d itself when f_d meets f_a at both ends). An input outside `range` is a
/// RunError. Static, rate independent, direct feedthrough.
class MemoryPolynomial final : public MemoryModelBlock<hysteresis::LinearMappingFamily> {
 public:
  static BlockDescription description();
  explicit MemoryPolynomial(const BlockArgs& args);
};

}  // namespace piezosim::blocks
