// Drives one block by hand for unit tests: set inputs, call output/update/derivatives.
#pragma once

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
      inputs_[i].assign(static_cast<std::size_t>(ins[i].width), 0.0);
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
  void initialize() { block_->initialize(x_.data()); }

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

 private:
  Parameters params_;
  std::unique_ptr<Block> block_;
  std::vector<std::vector<double>> inputs_;
  std::vector<std::vector<double>> outputs_;
  std::vector<double> x_;
};

}  // namespace piezosim::testing
