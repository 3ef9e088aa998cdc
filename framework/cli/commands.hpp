// Sub-commands of the CLI that live in their own files. Each takes the arguments after its
// name and returns the exit status (0 ok, 2 user error, 3 run failure).
#pragma once

#include <string>
#include <vector>

namespace piezosim::cli {

/// `piezosim frequency-response FILE --block NAME …`
/// (framework/cli/frequency_response_command.cpp).
int command_frequency_response(const std::vector<std::string>& args);

/// `piezosim identify pi|memory_polynomial RUN.h5 …` (framework/cli/identify_command.cpp).
int command_identify(const std::vector<std::string>& args);

/// Prints a warning of the library (a Simulator's WarningCallback) on stderr (main.cpp).
void print_warning(const std::string& text);

/// `piezosim sweep FILE …` (framework/cli/sweep_command.cpp).
int command_sweep(const std::vector<std::string>& args);

}  // namespace piezosim::cli
