// Pretends to come from another release: the registry must refuse it.
#undef PIEZOSIM_VERSION
#define PIEZOSIM_VERSION "0.0.1"
#include "framework/registry.hpp"

class OtherVersionBlock : public piezosim::Block {
 public:
  static piezosim::BlockDescription description() {
    return piezosim::BlockDescription{"custom.other_version", "a block from another release"}
        .output("y", 1, "-", "zero");
  }
  explicit OtherVersionBlock(const piezosim::BlockArgs& a) : Block(a) {}
  void output(const piezosim::Context&) const override { out(0)[0] = 0.0; }
};
PZ_REGISTER_BLOCK(OtherVersionBlock);
