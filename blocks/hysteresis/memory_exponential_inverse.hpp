// hysteresis.memory_exponential_inverse: the inverse memory-based model, Eq. (2.25)–(2.28),
// for feedforward hysteresis compensation (§2.3.5).
#pragma once

#include "blocks/hysteresis/memory_model.hpp"
#include "framework/block.hpp"

namespace piezosim::blocks {

/// Input y (the desired displacement, inside `range`), output u (voltage, in `output_range`).
/// The same machine as hysteresis.memory_exponential with the axes exchanged: every curve is
/// v(x) = k' (1 + a' e^{−τ'(x − x1)})(x − x1) + v1, Eq. (2.27)–(2.28), with the inverse model's
/// own shaping parameters a', τ' (identified on the inverse response, Fig. 2.21; the paper's
/// −0.46, −0.20 ascending and −0.68, 0.18 descending). Turning points of the desired trajectory
/// are recorded, wiped and allocated exactly as in the direct model.
class MemoryExponentialInverse final : public Block {
 public:
  using Machine = hysteresis::MemoryMachine<hysteresis::ExponentialMappingFamily>;

  static BlockDescription description();
  explicit MemoryExponentialInverse(const BlockArgs& args);

  void initialize(double* x0) override;
  void output(const Context& ctx) override;
  void commit(const Context& ctx) override;
  /// Metric `peak_turning_points`: the most turning points stored at once (the memory_units
  /// an unlimited model needed on this run; with a limit, at most memory_units).
  void report(MetricSink& sink) const override;

  const Machine& machine() const { return machine_; }

 private:
  double checked_input(const Context& ctx) const;

  double x_min_, x_max_;
  Machine machine_;
};

}  // namespace piezosim::blocks
