// Test plugin: a block registration that throws where the exception cannot leave the plugin's
// initialiser (a noexcept function runs it), so that it ends in std::terminate while the
// plugin loads: what the C++ standard lets any exception out of a static initialiser do. The
// command line's terminate handler must still report it as the user error it is.
#include <stdexcept>

#include "framework/registry.hpp"

namespace {

class TerminatingBlock : public piezosim::Block {
 public:
  // Not inlined: the compiler would turn a throw it sees inside the noexcept function into a
  // plain call of std::terminate, with no exception to report.
  [[gnu::noinline]] static piezosim::BlockDescription description() {
    throw std::invalid_argument("the description of faulty.terminates is broken");
  }
  explicit TerminatingBlock(const piezosim::BlockArgs& a) : Block(a) {}
  void output(const piezosim::Context&) const override {}
};

void register_blocks() noexcept { const piezosim::internal::Registrar<TerminatingBlock> r; }

[[maybe_unused]] const bool kRegistered = (register_blocks(), true);

}  // namespace
