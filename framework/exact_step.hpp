// Exact discretisation of a linear block across hold intervals (issue #5).
//
// Where every input u of a block with dx/dt = A x + B u is held between two instants, its state
// after an interval T is exactly
//     x(t + T) = Φ(T) x(t) + Γ(T) u,   Φ = e^{AT},  Γ = ∫₀ᵀ e^{Aτ} dτ B,
// both read off one matrix exponential, exp([A B; 0 0]·T) = [Φ Γ; 0 I] (Van Loan).
//
// An input driven by a linear generator (Block::linear_generator: u = H z, dz/dt = S z — a sine
// source) is not held but is just as exact: z joins the state,
//     d/dt [x; z; u_h] = [A  B_g H  B_h; 0  S  0; 0  0  0] [x; z; u_h],
// and the top block row of its exponential, [Φ Γ_z Γ_h], maps [x(t); z(t); u_h] to x(t + T).
// z itself moves on by its diagonal block e^{ST} (for a sine, a rotation): an interval that
// starts where the last one ended takes z from there, and every kResyncIntervals-th interval
// (or one that starts elsewhere) reads it from the generator's closed form, which bounds the
// rounding a long chain of rotations collects (a few ulps).
//
// A run has few distinct interval lengths (the sample period, the gaps between rates), so the
// rows are cached per interval length in ticks; advancing is then one small matrix-vector
// product, written out as plain loops: at the sizes of plants (2–10 states) Eigen's dynamic-size
// kernels cost more in dispatch than in arithmetic.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "framework/block.hpp"
#include "framework/time_base.hpp"

namespace piezosim {

class ExactLinearStep {
 public:
  /// What drives one input port of the block.
  struct InputSource {
    const Block* generator = nullptr;  ///< null: the port is held between instants
    int first_row = 0;                 ///< generator: the port's first row of its H
  };

  /// `block` must return true from linear_dynamics(); its inputs' widths must be final.
  /// `sources` (one per input port, or empty = all held) names the ports fed by generators.
  explicit ExactLinearStep(Block& block, const std::vector<InputSource>& sources = {});

  Block& block() const { return block_; }
  int state_size() const { return n_; }
  /// Advances the block's slice of `x` by `ticks` of `time_base` from the instant at
  /// `from_tick` (`t_start` s), with the inputs it holds now.
  void advance(double* x, std::int64_t from_tick, std::int64_t ticks, const TimeBase& time_base,
               double t_start) {
    const Transition& tr = last_ < cache_.size() && cache_[last_].ticks == ticks
                               ? cache_[last_]
                               : transition(ticks, time_base.seconds(ticks));
    apply(tr, x + block_.state_offset(), from_tick, t_start);
  }
  /// The index of the cached transition for `ticks` (computed now when new), or −1 when the
  /// cache is full: for a schedule that repeats the same few interval lengths.
  int cached_transition(std::int64_t ticks, const TimeBase& time_base);
  /// advance() by the cached transition `index` from cached_transition().
  void advance_cached(int index, double* x, std::int64_t from_tick, double t_start) {
    apply(cache_[static_cast<std::size_t>(index)], x + block_.state_offset(), from_tick, t_start);
  }
  /// Forgets the generators' propagated state: the next interval reads the closed form. At the
  /// start of every run (a run may start at tick 0 again, where the last one's state is not).
  void reset() { z_tick_ = -1; }
  static constexpr int kResyncIntervals = 64;
  /// Distinct interval lengths kept (each one matrix exponential), at most kMaxCached.
  std::size_t cached_intervals() const { return cache_.size(); }
  static constexpr std::size_t kMaxCached = 256;

 private:
  struct Transition {
    std::int64_t ticks = -1;
    std::vector<double> rows;            ///< n × cols_, column-major: [Φ Γ_z Γ_h]
    std::vector<double> generator_rows;  ///< each generator's e^{ST} (k × k, column-major)
  };
  struct Generator {
    const Block* block;
    int offset;  ///< of its z in the augmented vector
    int size;    ///< k
  };
  /// The cached rows for `ticks`, computed on first use.
  const Transition& transition(std::int64_t ticks, double seconds);
  void apply(const Transition& tr, double* state, std::int64_t from_tick, double t_start) {
    if (held_kernel_ != nullptr) {
      held_kernel_(tr.rows.data(), u_sources_.data(), state);
    } else {
      apply_general(tr, state, from_tick, t_start);
    }
  }
  /// Any shape, with generators.
  void apply_general(const Transition& tr, double* state, std::int64_t from_tick, double t_start);
  /// x ← [Φ Γ] [x; u] for a plant of a common shape whose inputs are all held, unrolled at
  /// compile time (null for other shapes): the step of every exactly advanced lumped stage.
  using HeldKernel = void (*)(const double* columns, const double* const* u_sources, double* state);
  static HeldKernel held_kernel_for(int n, int held);
  HeldKernel held_kernel_ = nullptr;

  Block& block_;
  Eigen::MatrixXd augmented_;  ///< the generator of the exponential, per second
  int n_ = 0;                  ///< states
  int cols_ = 0;               ///< n + Σ k + held inputs
  std::vector<Generator> generators_;
  std::vector<Transition> cache_;
  Transition uncached_;                   ///< the rows of a length past the cache's bound
  std::size_t last_ = 0;                  ///< index of the transition used last
  std::vector<double> xu_;                ///< [x; z; u_h] of the step being taken
  std::vector<const double*> u_sources_;  ///< where each held input entry is read
  std::vector<double> z_;                 ///< the generators' states at z_tick_, in order
  std::int64_t z_tick_ = -1;              ///< −1: none kept
  int z_intervals_ = 0;                   ///< intervals since z_ was read from the closed form
};

}  // namespace piezosim
