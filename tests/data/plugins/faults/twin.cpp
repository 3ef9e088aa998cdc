// Test plugin, built twice (libpz_twin_a.so, libpz_twin_b.so): two plugins that register the
// same block type name; the second one loaded is refused, naming the first.
#include "framework/registry.hpp"

class TwinBlock : public piezosim::Block {
 public:
  static piezosim::BlockDescription description() {
    return piezosim::BlockDescription{"faulty.twin", "registered by two plugins"}.output(
        "y", 1, "-", "one");
  }
  explicit TwinBlock(const piezosim::BlockArgs& a) : Block(a) {}
  void output(const piezosim::Context&) const override { out(0)[0] = 1.0; }
};
PZ_REGISTER_BLOCK(TwinBlock);
