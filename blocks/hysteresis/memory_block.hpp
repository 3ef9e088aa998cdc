// What the three memory-model blocks (hysteresis.memory_exponential, .memory_polynomial and
// .memory_exponential_inverse) share: a MemoryMachine (memory_model.hpp) driven by one scalar
// input that must stay inside its range, evaluated in output(), advanced in commit() (once per
// accepted instant or step), reset at the start of each run, its peak memory reported.
#pragma once

#include <utility>

#include "blocks/hysteresis/memory_model.hpp"
#include "framework/block.hpp"
#include "framework/error.hpp"

namespace piezosim::blocks {

template <class Family>
class MemoryModelBlock : public Block {
 public:
  using Machine = hysteresis::MemoryMachine<Family>;

  void initialize(double* x0) override {
    (void)x0;
    machine_.reset();
  }
  void output(const Context& ctx) const override {
    out(0)[0] = machine_.evaluate(checked_input(ctx));
  }
  void commit(const Context& ctx) override { machine_.commit(checked_input(ctx)); }
  /// Metric `peak_turning_points`: the most turning points stored at once (the memory_units
  /// an unlimited model needed on this run; with a limit, at most memory_units).
  void report(MetricSink& sink) const override {
    sink.metric(name(), "peak_turning_points", machine_.peak_turning_points(), "1");
  }

  const Machine& machine() const { return machine_; }

 protected:
  /// `input` and `input_unit` name the input port and its unit in the out-of-range message.
  MemoryModelBlock(const BlockArgs& args, const char* input, const char* input_unit)
      : Block(args), input_(input), input_unit_(input_unit) {}

  /// The machine, and the range [lo, hi] its input must stay in (else a RunError).
  void set_machine(Machine machine, double lo, double hi) {
    machine_ = std::move(machine);
    lo_ = lo;
    hi_ = hi;
    set_needs_commit();
  }

 private:
  double checked_input(const Context& ctx) const {
    const double v = in(0)[0];
    if (!(v >= lo_ && v <= hi_)) {
      throw RunError(ctx.t,
                     hysteresis::outside_range_message(name(), input_, v, input_unit_, lo_, hi_));
    }
    return v;
  }

  const char* input_;
  const char* input_unit_;
  double lo_ = 0.0;
  double hi_ = 0.0;
  Machine machine_;
};

}  // namespace piezosim::blocks
