// testing.probe: records (t, u) at every commit — every major time at which its input may have
// changed (hits of a discrete driver; accepted steps and instants of a continuous one).
#pragma once

#include <vector>

#include "framework/block.hpp"

namespace piezosim::testing {

class Probe : public Block {
 public:
  static BlockDescription description();
  explicit Probe(const BlockArgs& args);
  void initialize(double*) override;
  void output(const Context&) const override {}
  void commit(const Context& ctx) override;

  std::vector<double> times;
  std::vector<std::vector<double>> values;
};

}  // namespace piezosim::testing
