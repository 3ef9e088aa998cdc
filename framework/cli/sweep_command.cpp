// Placeholder until the sweep command lands (being written now); replaced wholesale.
#include <iostream>

#include "framework/cli/commands.hpp"

namespace piezosim::cli {

int command_sweep(const std::vector<std::string>&) {
  std::cerr << "piezosim: error: 'sweep' is not available in this build\n";
  return 2;
}

}  // namespace piezosim::cli
