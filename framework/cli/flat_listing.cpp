// `piezosim validate FILE --flat`: the diagram as the engine gets it, subsystems flattened.
#include <algorithm>
#include <sstream>

#include "framework/cli/commands.hpp"
#include "framework/scenario.hpp"

namespace piezosim::cli {

std::string flat_listing(const Scenario& sc) {
  std::size_t width = 0;
  for (const auto& b : sc.blocks) width = std::max(width, b.name.size());
  std::ostringstream os;
  os << "blocks (" << sc.blocks.size() << ", subsystems flattened):\n";
  for (const auto& b : sc.blocks) {
    os << "  " << b.name << std::string(width + 2 - b.name.size(), ' ') << b.type;
    // The innermost subsystem a block belongs to: the longest name that prefixes it.
    const SubsystemEntry* from = nullptr;
    for (const auto& s : sc.subsystems) {
      const bool inside = b.name.size() > s.name.size() && b.name.compare(0, s.name.size(), s.name) == 0 &&
                          b.name[s.name.size()] == '.';
      if (inside && (from == nullptr || s.name.size() > from->name.size())) from = &s;
    }
    if (from != nullptr) os << "  (subsystem " << from->name << ", " << from->file << ")";
    os << "\n";
  }
  os << "connections (" << sc.connections.size() << "):\n";
  for (const auto& c : sc.connections) {
    os << "  " << c.input.str() << " = \"" << c.output.str() << "\"\n";
  }
  return os.str();
}

}  // namespace piezosim::cli
