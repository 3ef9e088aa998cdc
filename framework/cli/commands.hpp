// Sub-commands of the CLI that live in their own files. Each takes the arguments after its
// name, declares and parses its options through command_line.hpp, and returns the exit status
// (0 ok, 2 user error, 3 run failure). main.cpp's kCommands lists them.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace piezosim {
struct Scenario;
}

namespace piezosim::cli {

/// `validate FILE --flat`: the flattened blocks (with the subsystem each comes from) and the
/// connections, one per line (framework/cli/flat_listing.cpp).
std::string flat_listing(const Scenario& sc);

/// `piezosim run FILE …` (framework/cli/run_command.cpp).
int command_run(const std::vector<std::string>& args);

/// `piezosim validate FILE …` (framework/cli/run_command.cpp).
int command_validate(const std::vector<std::string>& args);

/// `piezosim graph FILE [-o OUT.dot|OUT.svg|OUT.png] [--set …]`: the diagram as Graphviz DOT,
/// on stdout without -o (framework/cli/graph_command.cpp).
int command_graph(const std::vector<std::string>& args);

/// `piezosim frequency-response FILE --block NAME …`
/// (framework/cli/frequency_response_command.cpp).
int command_frequency_response(const std::vector<std::string>& args);

/// `piezosim identify pi|memory_polynomial RUN.h5 …` (framework/cli/identify_command.cpp).
int command_identify(const std::vector<std::string>& args);

/// Loads the libraries of a command's --plugin options (main.cpp); kExitUser after printing the
/// error of one that cannot be loaded, nothing when all were.
std::optional<int> load_plugins(const std::vector<std::string>& plugins);

/// Prints a warning of the library (a Simulator's WarningCallback) on stderr (main.cpp).
void print_warning(const std::string& text);

/// `piezosim sweep FILE …` (framework/cli/sweep_command.cpp).
int command_sweep(const std::vector<std::string>& args);

/// `piezosim modal FILE …` (framework/cli/modal_command.cpp).
int command_modal(const std::vector<std::string>& args);

/// `piezosim tune FILE --minimize METRIC --vary block.param=LO:HI …`
/// (framework/cli/tune_command.cpp).
int command_tune(const std::vector<std::string>& args);

/// `piezosim mass-from-shift FILE --block NAME …` (framework/cli/mass_from_shift_command.cpp).
int command_mass_from_shift(const std::vector<std::string>& args);

}  // namespace piezosim::cli
