// Test plugin: a block whose description() throws while the plugin registers its blocks.
#include <stdexcept>

#include "framework/registry.hpp"

class BadDescriptionBlock : public piezosim::Block {
 public:
  static piezosim::BlockDescription description() {
    throw std::invalid_argument("the description of faulty.bad_description is broken");
  }
  explicit BadDescriptionBlock(const piezosim::BlockArgs& a) : Block(a) {}
  void output(const piezosim::Context&) const override {}
};
PZ_REGISTER_BLOCK(BadDescriptionBlock);
