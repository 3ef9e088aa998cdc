// hysteresis.memory_polynomial: the memory-based hysteresis model with linear mapping of
// polynomial reference curves, Eq. (2.11)–(2.24), with memory allocation (§2.3.4).
#pragma once

#include "blocks/hysteresis/memory_model.hpp"
#include "framework/block.hpp"

namespace piezosim::blocks {

/// Input u (V) in `range`, output y. The reference curves f_a (ascending) and f_d (descending)
/// are polynomials (Eq. (2.23)–(2.24), any degree) that rise strictly over the range; every
/// curve between two points (v1, x1) → (v2, x2) is the linear mapping Eq. (2.13),
///   x(v) = x1 + (x2 − x1)(f_r(v) − f_r(v1))/(f_r(v2) − f_r(v1)),
/// which satisfies curve alignment exactly (Theorem, Eq. (2.16)). The threshold points are
/// (v_min, f_a(v_min)) and (v_max, f_a(v_max)); the descending reference is the mapping of f_d
/// between them (f_d itself when f_d meets f_a at both ends). An input outside `range` is a
/// RunError. Static, rate independent, direct feedthrough.
class MemoryPolynomial final : public Block {
 public:
  using Machine = hysteresis::MemoryMachine<hysteresis::LinearMappingFamily>;

  static BlockDescription description();
  explicit MemoryPolynomial(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) override;
  void commit(const Context& ctx) override;
  /// Metric `peak_turning_points`: the most turning points stored at once (the memory_units
  /// an unlimited model needed on this run; with a limit, at most memory_units).
  void report(MetricSink& sink) const override;

  const Machine& machine() const { return machine_; }

 private:
  double checked_input(const Context& ctx) const;

  double v_min_, v_max_;
  Machine machine_;
};

}  // namespace piezosim::blocks
