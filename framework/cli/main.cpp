// piezosim — the command line: `piezosim <command> [options]`, one entry per command in
// kCommands (its name, the function that declares and parses its own options, its line of the
// top-level usage). Each command answers -h/--help with its own usage.
//
// Exit status: 0 success, 2 user error (scenario, command line), 3 run failure (solver,
// non-finite value), 130 interrupted by Ctrl-C, 143 stopped by SIGTERM (the output file is still
// valid).
#include <malloc.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "framework/block_docs.hpp"
#include "framework/cli/command_line.hpp"
#include "framework/cli/commands.hpp"
#include "framework/cli/exit_codes.hpp"
#include "framework/error.hpp"
#include "framework/plugin.hpp"
#include "framework/registry.hpp"

namespace piezosim::cli {

namespace {

/// `piezosim blocks|docs [--plugin LIB.so]...`: a text of the registry.
int print_registry_text(const std::vector<std::string>& args, const std::string& command,
                        const std::string& description, std::string (*text)()) {
  const auto app = make_command(command, description);
  std::vector<std::string> plugins;
  add_plugin_option(*app, plugins);
  if (const auto status = parse_command_line(*app, args)) return *status;
  if (const auto status = load_plugins(plugins)) return *status;
  std::cout << text();
  return kExitOk;
}

int command_blocks(const std::vector<std::string>& args) {
  return print_registry_text(
      args, "blocks", "Lists every block type with its one-line description (with the plugins').",
      block_list_text);
}

int command_docs(const std::vector<std::string>& args) {
  return print_registry_text(
      args, "docs", "Prints docs/blocks.md, the block reference, generated from the registry.",
      blocks_markdown);
}

int command_describe(const std::vector<std::string>& args) {
  const auto app = make_command(
      "describe",
      "The ports (units, optional inputs and their defaults) and parameters (units, defaults,\n"
      "ranges) of a block type; `piezosim describe solver` lists the [solver] keys.");
  std::string type;
  std::vector<std::string> plugins;
  app->add_option("TYPE", type, "a block type (`piezosim blocks` lists them), or solver")
      ->required();
  add_plugin_option(*app, plugins);
  if (const auto status = parse_command_line(*app, args)) return *status;
  if (const auto status = load_plugins(plugins)) return *status;
  if (type == "solver") {
    std::cout << solver_keys_text();
    return kExitOk;
  }
  const auto* e = BlockRegistry::instance().find(type);
  if (e == nullptr) {
    const std::string near = BlockRegistry::instance().nearest(type);
    std::cerr << "piezosim: error: unknown block type '" << type
              << "'\n  hint: " << (near.empty() ? std::string() : "did you mean '" + near + "'? ")
              << "`piezosim blocks` lists every type\n";
    return kExitUser;
  }
  std::cout << describe_text(e->description);
  return kExitOk;
}

struct Command {
  std::string_view name;
  int (*run)(const std::vector<std::string>& args);
  std::string_view synopsis;  ///< the command's options in the top-level usage
  std::string_view summary;   ///< what it does, in the top-level usage (lines end with '\n')
};

/// Every command, in the order the top-level usage lists them. A new command is one line here
/// (and its declaration in commands.hpp).
constexpr std::array kCommands{
    Command{"run", command_run, "run FILE [-o OUT.h5] [--set block.param=value]... [--quiet]",
            "run a scenario and write its HDF5 log\n"},
    Command{"validate", command_validate, "validate FILE [--set …] [--rates] [--flat]",
            "check a scenario without running it; --rates prints each block's rate,\n"
            "--flat the blocks and connections with subsystems flattened\n"},
    Command{"graph", command_graph, "graph FILE [-o OUT.dot|OUT.svg|OUT.png] [--set …]",
            "the block diagram as Graphviz DOT (stdout without -o); .svg and .png\n"
            "are rendered by Graphviz's dot\n"},
    Command{"blocks", command_blocks, "blocks [--plugin LIB.so]...",
            "list every block type (with those of the plugins)\n"},
    Command{"describe", command_describe, "describe TYPE [--plugin LIB.so]...",
            "ports and parameters of a block type (or: describe solver)\n"},
    Command{"docs", command_docs, "docs", "print docs/blocks.md (the block reference)\n"},
    Command{"identify", command_identify,
            "identify pi|memory_polynomial|second_order|transfer_function|beam …",
            "fit a model to logged data or measured frequencies (identify --help)\n"},
    Command{"frequency-response", command_frequency_response,
            "frequency-response FILE --block NAME [--from F0 --to F1 | --at F,…] [-o OUT.h5]",
            "G(jω) of a linear block (frequency-response --help)\n"},
    Command{"sweep", command_sweep, "sweep FILE [-o OUT] [--threads N]",
            "run the [sweep] of a scenario on every core (sweep --help)\n"},
    Command{"tune", command_tune,
            "tune FILE --minimize METRIC --vary block.param=LO:HI [-o OUT.h5]",
            "tune parameters against a metric with NLopt (tune --help)\n"},
    Command{"modal", command_modal, "modal FILE [-o OUT.h5]",
            "natural frequencies and mode shapes of rods and beams (modal --help)\n"},
    Command{"mass-from-shift", command_mass_from_shift,
            "mass-from-shift FILE --block NAME --before F,... --after F,...",
            "tip mass from resonance shifts (mass-from-shift --help)\n"},
};

/// The top-level usage: each command's synopsis, and its summary indented below it (beside it
/// when the synopsis is short).
std::string usage_text() {
  constexpr std::size_t kIndent = 23;
  std::string text = "usage: piezosim <command> [options]\n\ncommands:\n";
  for (const Command& c : kCommands) {
    text += "  ";
    text += c.synopsis;
    std::string_view summary = c.summary;
    if (c.synopsis.size() + 2 < kIndent) {
      text.append(kIndent - 2 - c.synopsis.size(), ' ');
    } else {
      text += '\n';
      text.append(kIndent, ' ');
    }
    for (std::size_t eol = summary.find('\n'); eol != std::string_view::npos;
         eol = summary.find('\n')) {
      text += summary.substr(0, eol + 1);
      summary.remove_prefix(eol + 1);
      if (!summary.empty()) text.append(kIndent, ' ');
    }
  }
  text +=
      "  --help, --version\n\n"
      "exit status: 0 ok, 2 user error, 3 run failure, 130 interrupted, 143 terminated\n";
  return text;
}

std::terminate_handler g_default_terminate = nullptr;

/// std::terminate while a plugin's static initialisers run (a block registration that throws,
/// where the exception cannot unwind out of dlopen(): the C++ standard lets an implementation
/// terminate there) is the user error load_plugin() would have thrown: its message and status
/// 2, instead of an abort and a core dump. Any other terminate goes on to the default handler.
[[noreturn]] void on_terminate() {
  if (const auto error = plugin_registration_error()) {
    std::fprintf(stderr, "%s\n", error->what());
    std::fflush(stderr);
    std::_Exit(kExitUser);
  }
  if (g_default_terminate != nullptr) g_default_terminate();
  std::abort();
}

int dispatch(const std::vector<std::string>& args) {
  CLI::App top("the piezosim command line", "piezosim");
  top.formatter_fn(
      [](const CLI::App*, const std::string&, CLI::AppFormatMode) { return usage_text(); });
  bool version = false;
  top.add_flag("--version", version, "print the version");
  // The first word that is not a top-level option is the command; it and every word after it
  // are left to the command.
  top.prefix_command();
  if (args.empty()) {
    std::cerr << usage_text();
    return kExitUser;
  }
  if (const auto status = parse_command_line(top, args)) return *status;
  if (version) {
    std::cout << "piezosim " << PIEZOSIM_VERSION << "\n";
    return kExitOk;
  }
  std::vector<std::string> rest = top.remaining();
  if (rest.empty()) return usage_error(top, "no command given");
  const std::string command = rest.front();
  rest.erase(rest.begin());
  if (command == "help") {
    std::cout << usage_text();
    return kExitOk;
  }
  for (const Command& c : kCommands) {
    if (c.name == command) return c.run(rest);
  }
  if (command.starts_with('-')) return usage_error(top, "unknown option '" + command + "'");
  return usage_error(top, "unknown command '" + command + "'");
}

}  // namespace

std::optional<int> load_plugins(const std::vector<std::string>& plugins) {
  try {
    for (const auto& p : plugins) load_plugin(p, SourceLocation{"--plugin " + p, 0, 0});
  } catch (const UserError& e) {
    std::cerr << e.what() << "\n";
    return kExitUser;
  }
  return std::nullopt;
}

void print_warning(const std::string& text) {
  // One fprintf per warning: the runs of a sweep warn from several threads.
  std::fprintf(stderr, "piezosim: warning: %s\n", text.c_str());
}

}  // namespace piezosim::cli

int main(int argc, char** argv) {
  // Memory freed is kept for reuse instead of being returned to the kernel at once. A run frees
  // and re-allocates the same large blocks (HDF5 allocates ~0.5 MB of metadata cache per file
  // open, and the log reopens its file to write /meta), and each fresh page costs a fault:
  // 1.5-2 ms of a 20 ms W1 process (docs/performance.md). What is kept is bounded by the most
  // the process (or a sweep's thread) once used.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  piezosim::cli::g_default_terminate = std::set_terminate(piezosim::cli::on_terminate);
  try {
    return piezosim::cli::dispatch(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const std::exception& e) {
    // Each command reports its own errors; this is what slipped through (out of memory, …).
    std::fprintf(stderr, "piezosim: error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "piezosim: error: an unexpected failure\n");
  }
  return piezosim::cli::kExitRun;
}
