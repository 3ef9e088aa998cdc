// piezosim — the command line.
//
//   piezosim run FILE [-o OUT] [--set block.param=value]... [--quiet]
//   piezosim validate FILE [--set …] [--rates] [--flat]
//   piezosim graph FILE [-o OUT.dot|OUT.svg|OUT.png] [--set …]
//   piezosim blocks | describe TYPE | docs | --help | --version
//
// Exit status: 0 success, 2 user error (scenario, command line), 3 run failure (solver,
// non-finite value), 130 interrupted by Ctrl-C (the output file is still valid).
#include <malloc.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "framework/block_docs.hpp"
#include "framework/cli/commands.hpp"
#include "framework/cli/exit_codes.hpp"
#include "framework/cli/progress_bar.hpp"
#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/plugin.hpp"
#include "framework/registry.hpp"
#include "framework/scenario.hpp"
#include "framework/tune/tune_spec.hpp"
#include "output/hdf5_log.hpp"
#include "output/run_meta.hpp"

namespace {

using namespace piezosim;
using piezosim::cli::ProgressBar;

using cli::kExitInterrupted;
using cli::kExitOk;
using cli::kExitRun;
using cli::kExitUser;

std::atomic<bool> g_interrupted{false};

extern "C" void on_sigint(int) { g_interrupted.store(true); }

const char* kUsage =
    "usage: piezosim <command> [options]\n"
    "\n"
    "commands:\n"
    "  run FILE [-o OUT.h5] [--set block.param=value]... [--quiet]\n"
    "                       run a scenario and write its HDF5 log\n"
    "  validate FILE [--set …] [--rates] [--flat]\n"
    "                       check a scenario without running it; --rates prints each block's "
    "rate,\n"
    "                       --flat the blocks and connections with subsystems flattened\n"
    "  graph FILE [-o OUT.dot|OUT.svg|OUT.png] [--set …]\n"
    "                       the block diagram as Graphviz DOT (stdout without -o); .svg and .png\n"
    "                       are rendered by Graphviz's dot\n"
    "  blocks [--plugin LIB.so]...\n"
    "                       list every block type (with those of the plugins)\n"
    "  describe TYPE [--plugin LIB.so]...\n"
    "                       ports and parameters of a block type (or: describe solver)\n"
    "  docs                 print docs/blocks.md (the block reference)\n"
    "  identify pi|memory_polynomial RUN.h5 …\n"
    "                       fit hysteresis parameters to logged data (identify --help)\n"
    "  frequency-response FILE --block NAME [--from F0 --to F1 | --at F,…] [-o OUT.h5]\n"
    "                       G(jω) of a linear block (frequency-response --help)\n"
    "  sweep FILE [-o OUT] [--threads N]\n"
    "                       run the [sweep] of a scenario on every core (sweep --help)\n"
    "  tune FILE --minimize METRIC --vary block.param=LO:HI [-o OUT.h5]\n"
    "                       tune parameters against a metric with NLopt (tune --help)\n"
    "  modal FILE [-o OUT.h5]\n"
    "                       natural frequencies and mode shapes of rods and beams (modal --help)\n"
    "  mass-from-shift FILE --block NAME --before F,... --after F,...\n"
    "                       tip mass from resonance shifts (mass-from-shift --help)\n"
    "  --help, --version\n"
    "\n"
    "exit status: 0 ok, 2 user error, 3 run failure, 130 interrupted\n";

/// `piezosim COMMAND --help` of the commands parsed here (the others print their own).
const char* command_usage(const std::string& command) {
  if (command == "run") {
    return "usage: piezosim run FILE [-o OUT.h5] [--set block.param=value]... [--quiet]\n"
           "                    [--plugin LIB.so]...\n"
           "\n"
           "Runs the scenario FILE and writes its HDF5 log (default: [log] file, or FILE's name\n"
           "with .h5). --set overrides a parameter (a TOML value; subsystem blocks by their "
           "dotted\n"
           "name, x_axis.pid.kp), also simulation.t_end, solver.* and log.*; --quiet prints\n"
           "nothing on success. Exit status: 0 ok, 2 user error, 3 run failure, 130 interrupted.\n";
  }
  if (command == "validate") {
    return "usage: piezosim validate FILE [--set block.param=value]... [--rates] [--flat]\n"
           "                         [--plugin LIB.so]...\n"
           "\n"
           "Checks the scenario (file, blocks, parameters, connections, rates) without running\n"
           "it. --rates prints each block's rate; --flat the blocks and connections with the\n"
           "subsystems flattened. Exit status 0 when valid, 2 with the error's file:line:column.\n";
  }
  if (command == "graph") {
    return "usage: piezosim graph FILE [-o OUT.dot|OUT.svg|OUT.png] [--set block.param=value]...\n"
           "\n"
           "The block diagram as Graphviz DOT (on stdout without -o); .svg and .png are rendered\n"
           "by Graphviz's `dot`. Subsystems are clusters, algebraic loops red, discrete blocks\n"
           "marked with their rate.\n";
  }
  if (command == "blocks") {
    return "usage: piezosim blocks [--plugin LIB.so]...\n\nLists every block type with its "
           "one-line description (with those of the plugins).\n";
  }
  if (command == "describe") {
    return "usage: piezosim describe TYPE [--plugin LIB.so]...\n"
           "       piezosim describe solver\n"
           "\n"
           "The ports (units, optional inputs and their defaults) and parameters (units, "
           "defaults,\n"
           "ranges) of a block type; `describe solver` lists the [solver] keys.\n";
  }
  if (command == "docs") {
    return "usage: piezosim docs [--plugin LIB.so]...\n\nPrints docs/blocks.md, the block "
           "reference, generated from the registry.\n";
  }
  return nullptr;
}

struct Args {
  std::string command;
  std::string file;
  std::string output;
  std::vector<std::string> overrides;
  bool quiet = false;
  bool rates = false;
  bool flat = false;
  std::string type;
  std::vector<std::string> plugins;
};

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "piezosim: error: " << what << "\n  hint: run `piezosim --help`\n";
  std::exit(kExitUser);
}

Args parse_args(int argc, char** argv) {
  Args a;
  if (argc < 2) {
    std::cerr << kUsage;
    std::exit(kExitUser);
  }
  a.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--help" || arg == "-h") && command_usage(a.command) != nullptr) {
      std::cout << command_usage(a.command);
      std::exit(kExitOk);
    }
    const auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) usage_error(std::string(flag) + " needs a value");
      return argv[++i];
    };
    if (arg == "-o" || arg == "--output") {
      a.output = value("-o");
    } else if (arg == "--set") {
      a.overrides.push_back(value("--set"));
    } else if (arg.rfind("--set=", 0) == 0) {
      a.overrides.push_back(arg.substr(6));
    } else if (arg == "--quiet" || arg == "-q") {
      a.quiet = true;
    } else if (arg == "--plugin") {
      a.plugins.push_back(value("--plugin"));
    } else if (arg == "--rates") {
      a.rates = true;
    } else if (arg == "--flat") {
      a.flat = true;
    } else if (!arg.empty() && arg[0] == '-') {
      usage_error("unknown option '" + arg + "'");
    } else if (a.command == "describe" && a.type.empty()) {
      a.type = arg;
    } else if (a.file.empty()) {
      a.file = arg;
    } else {
      usage_error("unexpected argument '" + arg + "'");
    }
  }
  return a;
}

void print_summary(const Scenario& sc, const Simulator& sim, const RunResult& r,
                   const std::string& out) {
  const auto& s = r.stats;
  std::printf("piezosim %s: %s\n", PIEZOSIM_VERSION, sc.path.c_str());
  std::printf("  simulated   %.6g s of %.6g s in %.3f s wall time\n", s.t_reached,
              sc.t_end.to_double(), s.wall_time);
  std::printf("  solver      %s\n", sim.solver_description().c_str());
  std::printf("  steps %ld, rhs evaluations %ld, failed steps %ld, resets %ld\n", s.solver.steps,
              s.solver.rhs_evals, s.solver.failed_steps, s.solver.resets);
  std::printf("  events      %ld instants, %ld sample hits, %ld time events, %ld zero crossings\n",
              s.instants, s.sample_hits, s.time_events, s.zero_crossings);
  if (!r.metrics.empty()) {
    std::printf("  metrics\n");
    for (const auto& m : r.metrics) {
      std::printf("    %-16s %-20s %.6g %s\n", m.block.c_str(), m.name.c_str(), m.value,
                  m.unit.c_str());
    }
  }
  std::printf("  output      %s (%ld rows)\n", out.c_str(), s.logged_rows);
}

int command_run(const Args& a, bool validate_only) {
  if (a.file.empty()) usage_error(a.command + " needs a scenario FILE");
  try {
    const Scenario sc = load_scenario(a.file, a.overrides);
    if (sc.has_sweep && !validate_only) {
      // `run` on a file with [sweep] runs the sweep.
      std::vector<std::string> args{a.file};
      if (!a.output.empty()) args.insert(args.end(), {"-o", a.output});
      for (const auto& o : a.overrides) args.insert(args.end(), {"--set", o});
      if (a.quiet) args.emplace_back("--quiet");
      return cli::command_sweep(args);
    }
    auto diagram = Diagram::build(sc);
    Simulator sim(*diagram, sc, cli::print_warning);
    if (validate_only) check_tune_table(sc);  // `run` ignores [tune]; `validate` checks it
    if (validate_only) {
      std::printf("%s: ok — %d blocks, %zu connections, %d continuous states, base tick 1/%lld s\n",
                  a.file.c_str(), diagram->size(), sc.connections.size(), diagram->state_size(),
                  static_cast<long long>(sim.time_base().ticks_per_second()));
      if (a.rates) {
        for (int v : diagram->order()) {
          const auto& node = diagram->nodes()[static_cast<std::size_t>(v)];
          std::printf("  %-20s %-32s %s\n", node.block->name().c_str(), node.block->type().c_str(),
                      node.rate.str().c_str());
        }
      }
      if (a.flat) std::cout << cli::flat_listing(sc);
      return kExitOk;
    }
    const std::string out = a.output.empty() ? default_output(sc) : a.output;
    std::unique_ptr<Hdf5Log> log;
    try {
      log = std::make_unique<Hdf5Log>(out, sc.text_as_run);
      log->configure(sc.log);
    } catch (const Error& e) {
      std::cerr << "piezosim: error: cannot create the output file '" << out << "': " << e.what()
                << "\n  hint: check that the folder exists and is writable, or pass -o\n";
      return kExitUser;
    }
    std::signal(SIGINT, on_sigint);
    const bool show_progress = !a.quiet && isatty(STDERR_FILENO);
    ProgressBar bar({}, std::chrono::seconds(1));  // a run shorter than 1 s shows no bar
    const double t_end = sc.t_end.to_double();
    if (show_progress) {
      sim.set_progress_callback([&bar, t_end](double f) { bar.draw_run(f, t_end); });
    }
    const RunResult r = sim.run(log.get(), &g_interrupted);
    if (show_progress) bar.clear();
    log->close(run_meta(sc, sim, r), r.metrics);
    if (!a.quiet) print_summary(sc, sim, r, out);
    if (r.status == RunResult::Status::kFailed) {
      std::cerr << "piezosim: run failed: " << r.message << "\n  the output file " << out
                << " holds everything logged up to t = " << r.stats.t_reached << " s\n";
      return kExitRun;
    }
    if (r.status == RunResult::Status::kInterrupted) {
      std::cerr << "piezosim: " << r.message << "; " << out << " is valid up to there\n";
      return kExitInterrupted;
    }
    return kExitOk;
  } catch (const UserError& e) {
    std::cerr << e.what() << "\n";
    return kExitUser;
  } catch (const RunError& e) {
    std::cerr << "piezosim: run failed: " << e.what() << "\n";
    return kExitRun;
  } catch (const std::exception& e) {
    std::cerr << "piezosim: error: " << e.what() << "\n";
    return kExitRun;
  }
}

int command_describe(const Args& a) {
  if (a.type.empty()) usage_error("describe needs a block TYPE; `piezosim blocks` lists them");
  if (a.type == "solver") {
    std::cout << solver_keys_text();
    return kExitOk;
  }
  const auto* e = BlockRegistry::instance().find(a.type);
  if (e == nullptr) {
    const std::string near = BlockRegistry::instance().nearest(a.type);
    std::cerr << "piezosim: error: unknown block type '" << a.type
              << "'\n  hint: " << (near.empty() ? std::string() : "did you mean '" + near + "'? ")
              << "`piezosim blocks` lists every type\n";
    return kExitUser;
  }
  std::cout << describe_text(e->description);
  return kExitOk;
}

}  // namespace

void piezosim::cli::print_warning(const std::string& text) {
  std::fprintf(stderr, "piezosim: warning: %s\n", text.c_str());
}

int main(int argc, char** argv) {
  // Memory freed is kept for reuse instead of being returned to the kernel at once. A run frees
  // and re-allocates the same large blocks (HDF5 allocates ~0.5 MB of metadata cache per file
  // open, and the log reopens its file to write /meta), and each fresh page costs a fault:
  // 1.5-2 ms of a 20 ms W1 process (docs/performance.md). What is kept is bounded by the most
  // the process (or a sweep's thread) once used.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  if (argc >= 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0 ||
                    std::strcmp(argv[1], "help") == 0)) {
    std::cout << kUsage;
    return kExitOk;
  }
  if (argc >= 2 && std::strcmp(argv[1], "--version") == 0) {
    std::cout << "piezosim " << PIEZOSIM_VERSION << "\n";
    return kExitOk;
  }
  if (argc >= 2 && std::strcmp(argv[1], "frequency-response") == 0) {
    return cli::command_frequency_response(std::vector<std::string>(argv + 2, argv + argc));
  }
  if (argc >= 2 && (std::strcmp(argv[1], "identify") == 0 || std::strcmp(argv[1], "sweep") == 0)) {
    const std::vector<std::string> rest(argv + 2, argv + argc);
    return std::strcmp(argv[1], "identify") == 0 ? cli::command_identify(rest)
                                                 : cli::command_sweep(rest);
  }
  if (argc >= 2 && std::strcmp(argv[1], "tune") == 0) {
    return cli::command_tune(std::vector<std::string>(argv + 2, argv + argc));
  }
  if (argc >= 2 && std::strcmp(argv[1], "modal") == 0) {
    return cli::command_modal(std::vector<std::string>(argv + 2, argv + argc));
  }
  if (argc >= 2 && std::strcmp(argv[1], "mass-from-shift") == 0) {
    return cli::command_mass_from_shift(std::vector<std::string>(argv + 2, argv + argc));
  }
  const Args a = parse_args(argc, argv);
  try {
    for (const auto& p : a.plugins) load_plugin(p, SourceLocation{"--plugin " + p, 0, 0});
  } catch (const UserError& e) {
    std::cerr << e.what() << "\n";
    return kExitUser;
  }
  if (a.command == "run") return command_run(a, false);
  if (a.command == "validate") return command_run(a, true);
  if (a.command == "graph") return cli::command_graph(a.file, a.output, a.overrides);
  if (a.command == "blocks") {
    std::cout << block_list_text();
    return kExitOk;
  }
  if (a.command == "describe") return command_describe(a);
  if (a.command == "docs") {
    std::cout << blocks_markdown();
    return kExitOk;
  }
  usage_error("unknown command '" + a.command + "'");
}
