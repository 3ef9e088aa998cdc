// Test plugin: an entry point of another plugin ABI (framework/plugin_abi.hpp) than this build's.
#include "framework/plugin_abi.hpp"
#include "framework/registry.hpp"

extern "C" __attribute__((visibility("default"))) const int piezosim_plugin_abi_version =
    PIEZOSIM_PLUGIN_ABI_VERSION + 41;

class OtherAbiBlock : public piezosim::Block {
 public:
  static piezosim::BlockDescription description() {
    return piezosim::BlockDescription{"faulty.other_abi", "from a plugin of another ABI"}.output(
        "y", 1, "-", "zero");
  }
  explicit OtherAbiBlock(const piezosim::BlockArgs& a) : Block(a) {}
  void output(const piezosim::Context&) const override { out(0)[0] = 0.0; }
};
PZ_REGISTER_BLOCK(OtherAbiBlock);
