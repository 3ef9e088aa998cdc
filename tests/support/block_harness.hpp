// Drives one block by hand for unit tests: set inputs, call output/update/derivatives, fire the
// block's scheduled time events in order as the engine does.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/block_factory.hpp"

namespace piezosim::testing {

class BlockHarness {
 public:
  /// `input_widths[i]` is the width of input i's driver (for inferred widths); missing = 1 or
  /// the declared width.
  BlockHarness(const std::string& type, std::map<std::string, ParamValue> values,
               std::vector<int> input_widths = {}) {
    for (auto& [k, v] : values) params_.set(k, v);
    block_ = make_block(type, "dut", params_);
    auto& ins = block_->mutable_inputs();
    for (std::size_t i = 0; i < ins.size(); ++i) {
      if (i < input_widths.size()) {
        ins[i].width = input_widths[i];
      } else if (ins[i].width == kInferredWidth) {
        ins[i].width = 1;
      }
    }
    block_->finalize_widths();
    inputs_.resize(ins.size());
    for (std::size_t i = 0; i < ins.size(); ++i) {
      // An optional input starts at what it reads unconnected in a diagram.
      inputs_[i].assign(static_cast<std::size_t>(ins[i].width),
                        ins[i].optional ? ins[i].default_value : 0.0);
      ins[i].data = inputs_[i].data();
    }
    auto& outs = block_->mutable_outputs();
    outputs_.resize(outs.size());
    for (std::size_t i = 0; i < outs.size(); ++i) {
      outputs_[i].assign(static_cast<std::size_t>(outs[i].width), 0.0);
      outs[i].data = outputs_[i].data();
    }
    x_.assign(static_cast<std::size_t>(block_->continuous_state_size()), 0.0);
    initialize();
  }

  Block& block() { return *block_; }
  /// Resets the block (initial state into state()) and the time-event bookkeeping.
  void initialize() {
    block_->initialize(x_.data());
    next_event_.assign(block_->time_events().size(), 0);
    events_fired_ = 0;
  }

  void set_input(const std::string& port, std::vector<double> v) {
    const int i = block_->find_input(port);
    if (i < 0) throw std::runtime_error("no input " + port);
    if (v.size() != inputs_[i].size()) throw std::runtime_error("width mismatch on " + port);
    std::copy(v.begin(), v.end(), inputs_[i].begin());
  }
  void set_input(const std::string& port, double v) { set_input(port, std::vector<double>{v}); }

  const std::vector<double>& output(const std::string& port) const {
    const int i = block_->find_output(port);
    if (i < 0) throw std::runtime_error("no output " + port);
    return outputs_[i];
  }
  double out(const std::string& port) const { return output(port).at(0); }

  Context context(double t, bool major = true) const { return Context{t, x_.data(), major}; }
  /// output() at t.
  void eval(double t, bool major = true) { block_->output(context(t, major)); }
  /// output() at an instant of the schedule, tick `tick` of `time_base` (as the engine calls it).
  void eval_at_tick(std::int64_t tick, const TimeBase& time_base) {
    block_->output(Context{time_base.seconds(tick), x_.data(), true, tick, &time_base});
  }
  /// output() then update() and commit(), as the engine does at a sample hit.
  void hit(double t) {
    eval(t);
    block_->update(context(t));
    block_->commit(context(t));
  }
  std::vector<double> derivatives(double t) {
    std::vector<double> d(x_.size(), 0.0);
    block_->derivatives(context(t), d.data());
    return d;
  }
  std::vector<double>& state() { return x_; }

  /// Calls on_time_event, in time order, for every occurrence of the block's time events that
  /// is due at or before t and has not fired yet (as the engine does before evaluating
  /// outputs at t). Occurrence k of {first, period} is at first + k·period (k < count when
  /// the event has one).
  void fire_time_events(double t) {
    const auto& specs = block_->time_events();
    while (true) {
      std::size_t best = specs.size();
      double best_time = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < specs.size(); ++i) {
        if (specs[i].period.is_zero() && next_event_[i] > 0) continue;         // a one-shot, done
        if (specs[i].count > 0 && next_event_[i] >= specs[i].count) continue;  // its count, done
        const double ti = event_time(specs[i], next_event_[i]);
        if (ti < best_time) {
          best_time = ti;
          best = i;
        }
      }
      if (best == specs.size() || best_time > t + 1e-12 * std::max(1.0, std::abs(t))) return;
      ++next_event_[best];
      ++events_fired_;
      block_->on_time_event(context(best_time));
    }
  }
  /// fire_time_events(t), then output() at t: the outputs the engine computes at a major time.
  void advance(double t) {
    fire_time_events(t);
    eval(t);
  }
  /// How many on_time_event calls fire_time_events made since initialize().
  int time_events_fired() const { return events_fired_; }
  /// Occurrence k of a time event, in seconds.
  static double event_time(const TimeEventSpec& spec, std::int64_t k) {
    const long double first = static_cast<long double>(spec.first.num) / spec.first.den;
    const long double period = static_cast<long double>(spec.period.num) / spec.period.den;
    return static_cast<double>(first + static_cast<long double>(k) * period);
  }

 private:
  Parameters params_;
  std::unique_ptr<Block> block_;
  std::vector<std::vector<double>> inputs_;
  std::vector<std::vector<double>> outputs_;
  std::vector<double> x_;
  std::vector<std::int64_t> next_event_;  // per time event: index of the next occurrence
  int events_fired_ = 0;
};

/// The ParameterError raised by constructing `type` with `values` (and finalising its widths
/// with `input_widths`), or a ParameterError naming "<none>" when construction succeeds.
inline ParameterError parameter_error(const std::string& type,
                                      std::map<std::string, ParamValue> values,
                                      std::vector<int> input_widths = {}) {
  try {
    BlockHarness h(type, std::move(values), std::move(input_widths));
  } catch (const ParameterError& e) {
    return e;
  }
  return ParameterError("<none>", "no ParameterError was raised");
}

}  // namespace piezosim::testing
