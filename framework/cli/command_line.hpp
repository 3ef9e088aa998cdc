// The one way a piezosim command declares and parses its command line: a CLI::App (CLI11) per
// command, declared in the command's own file, parsed here so that --help, usage errors and
// their exit statuses behave the same in every command.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace piezosim::cli {

/// A command's CLI::App (CLI11's App can be neither copied nor moved, hence the pointer) named
/// "piezosim <command>", with `description` as its help's first line and the exit statuses as its
/// footer.
std::unique_ptr<CLI::App> make_command(const std::string& command, const std::string& description);

/// Parses `args` (the words after the command's name) into `app`'s options. Returns nothing
/// when the command should go on; otherwise the status to exit with: 0 after printing the help
/// (-h, --help) on stdout, kExitUser after a usage error on stderr that names the command and
/// hints at its --help.
std::optional<int> parse_command_line(CLI::App& app, const std::vector<std::string>& args);

/// Adds the repeatable `--set block.param=value` option that every scenario command takes;
/// each occurrence takes exactly one value, so a FILE after it stays a positional.
CLI::Option* add_set_option(CLI::App& app, std::vector<std::string>& overrides);

/// Adds the repeatable `--plugin LIB.so` option of the commands that load block plugins before
/// they read a scenario or the registry (framework/plugin.hpp); one library per occurrence.
/// Also `--no-plugins`, which refuses every plugin (set_plugins_allowed(false)).
CLI::Option* add_plugin_option(CLI::App& app, std::vector<std::string>& plugins);

/// A CLI11 check that a number (each number of a list) is finite and above zero: a frequency, a
/// mass, an uncertainty. CLI::PositiveNumber lets `inf` through.
CLI::Validator positive_finite();

/// Prints "piezosim <command>: error: <what>" and the --help hint on stderr; returns kExitUser.
/// For errors found after parsing (a combination of options CLI11 cannot check).
int usage_error(const CLI::App& app, const std::string& what);

}  // namespace piezosim::cli
