// Test plugin: a block library built without piezosim's entry point (no
// cmake/piezosim_plugin_entry.cpp): the loader refuses it and keeps none of its types.
#include "framework/registry.hpp"

class NoEntryBlock : public piezosim::Block {
 public:
  static piezosim::BlockDescription description() {
    return piezosim::BlockDescription{"faulty.no_entry", "from a library without entry point"}
        .output("y", 1, "-", "zero");
  }
  explicit NoEntryBlock(const piezosim::BlockArgs& a) : Block(a) {}
  void output(const piezosim::Context&) const override { out(0)[0] = 0.0; }
};
PZ_REGISTER_BLOCK(NoEntryBlock);
