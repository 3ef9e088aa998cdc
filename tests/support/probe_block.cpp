#include "support/probe_block.hpp"

#include "framework/registry.hpp"

namespace piezosim::testing {

BlockDescription Probe::description() {
  return BlockDescription{"testing.probe", "test block: records its input at every commit"}.input(
      "u", kInferredWidth, "-", "the signal to record", false);
}

Probe::Probe(const BlockArgs& args) : Block(args) { set_needs_commit(); }

void Probe::initialize(double*) {
  times.clear();
  values.clear();
}

void Probe::commit(const Context& ctx) {
  times.push_back(ctx.t);
  values.emplace_back(in(0), in(0) + in_width(0));
}

}  // namespace piezosim::testing

PZ_REGISTER_BLOCK(piezosim::testing::Probe);
