// `piezosim run FILE [-o OUT.h5] [--set block.param=value]... [--quiet] [--plugin LIB.so]...`
// and `piezosim validate FILE [--set …] [--rates] [--flat] [--plugin LIB.so]...`: a scenario run
// to its HDF5 log, or only loaded and built.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "framework/cli/command_line.hpp"
#include "framework/cli/commands.hpp"
#include "framework/cli/exit_codes.hpp"
#include "framework/cli/progress_bar.hpp"
#include "framework/cli/stop_signals.hpp"
#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/plugin.hpp"
#include "framework/scenario.hpp"
#include "framework/tune/tune_spec.hpp"
#include "output/hdf5_log.hpp"
#include "output/run_meta.hpp"

namespace piezosim::cli {

namespace {

/// The plugins loaded (framework/plugin.hpp): native code a scenario brought in says so.
void print_plugins() {
  for (const auto& p : loaded_plugins()) std::printf("  plugin      %s\n", p.c_str());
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
  print_plugins();
  std::printf("  output      %s (%ld rows)\n", out.c_str(), s.logged_rows);
}

/// `run` on a file with a [sweep] table runs the sweep, with the same options.
int run_as_sweep(const std::string& file, const std::string& output,
                 const std::vector<std::string>& overrides, bool quiet) {
  std::vector<std::string> args{file};
  if (!output.empty()) args.insert(args.end(), {"-o", output});
  for (const auto& o : overrides) args.insert(args.end(), {"--set", o});
  if (quiet) args.emplace_back("--quiet");
  return command_sweep(args);
}

int run_scenario(const Scenario& sc, const std::string& output, bool quiet) {
  auto diagram = Diagram::build(sc);
  Simulator sim(*diagram, sc, print_warning);
  const std::string out = output.empty() ? default_output(sc) : output;
  const std::vector<IncludedFile> included = included_files(sc);
  std::unique_ptr<Hdf5Log> log;
  try {
    // Named at its first row: a run that fails before one leaves an existing `out` as it was.
    log = std::make_unique<Hdf5Log>(out, sc.text_as_run, Hdf5Log::Naming::kAtFirstRow);
    log->configure(sc.log);
  } catch (const Error& e) {
    std::cerr << "piezosim: error: cannot create the output file '" << out << "': " << e.what()
              << "\n  hint: check that the folder exists and is writable, or pass -o\n";
    return kExitUser;
  }
  // SIGTERM is handled as Ctrl-C is: the run stops at its next check, the file is closed normally.
  const std::atomic<bool>* const stop = catch_stop_signals();
  const bool show_progress = !quiet && isatty(STDERR_FILENO) != 0;
  ProgressBar bar({}, std::chrono::seconds(1));  // a run shorter than 1 s shows no bar
  const double t_end = sc.t_end.to_double();
  if (show_progress) {
    sim.set_progress_callback([&bar, t_end](double f) { bar.draw_run(f, t_end); });
  }
  RunResult r;
  try {
    r = sim.run(log.get(), stop);
  } catch (const UserError&) {
    throw;
  } catch (const std::exception& e) {
    // The log could not be written (a full disk): the rows before are in the file.
    if (show_progress) bar.clear();
    std::cerr << "piezosim: run failed: " << e.what() << "\n  the output file " << out
              << " holds the rows written before\n";
    return kExitRun;
  }
  if (show_progress) bar.clear();
  if (r.status != RunResult::Status::kCompleted && r.stats.logged_rows == 0) {
    log->discard();
    if (!quiet) print_summary(sc, sim, r, out);
    std::cerr << "piezosim: " << (r.status == RunResult::Status::kFailed ? "run failed: " : "")
              << r.message << "\n  no row was logged: " << out << " is untouched\n";
    if (r.status == RunResult::Status::kFailed) return kExitRun;
    return stopped_exit_status();
  }
  log->close(run_meta(sc, sim, r), r.metrics);
  write_included_files(out, included);
  if (!quiet) print_summary(sc, sim, r, out);
  if (r.status == RunResult::Status::kFailed) {
    std::cerr << "piezosim: run failed: " << r.message << "\n  the output file " << out
              << " holds everything logged up to t = " << r.stats.t_reached << " s\n";
    return kExitRun;
  }
  if (r.status == RunResult::Status::kInterrupted) {
    std::cerr << "piezosim: " << (stopped_by_sigterm() ? "terminated by SIGTERM, " : "")
              << r.message << "; " << out << " is valid up to there\n";
    return stopped_exit_status();
  }
  return kExitOk;
}

/// The statuses of the errors a command that loads a scenario can meet.
template <class Body>
int with_scenario_errors(Body&& body) {
  try {
    return body();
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

}  // namespace

int command_run(const std::vector<std::string>& args) {
  const auto app = make_command(
      "run",
      "Runs the scenario FILE and writes its HDF5 log (default: [log] file, or FILE's name with\n"
      ".h5). --set overrides a parameter (a TOML value; subsystem blocks by their dotted name,\n"
      "x_axis.pid.kp), also simulation.t_end, solver.* and log.*. A FILE with a [sweep] table\n"
      "runs the sweep (piezosim sweep --help).");
  std::string file;
  std::string output;
  std::vector<std::string> overrides;
  std::vector<std::string> plugins;
  bool quiet = false;
  app->add_option("FILE", file, "the scenario (.toml)")->required();
  app->add_option("-o,--output", output, "the HDF5 log to write")->type_name("OUT.h5");
  add_set_option(*app, overrides);
  app->add_flag("-q,--quiet", quiet, "print nothing on success");
  add_plugin_option(*app, plugins);
  if (const auto status = parse_command_line(*app, args)) return *status;
  if (const auto status = load_plugins(plugins)) return *status;
  return with_scenario_errors([&] {
    const Scenario sc = load_scenario(file, overrides);
    if (sc.has_sweep) return run_as_sweep(file, output, overrides, quiet);
    return run_scenario(sc, output, quiet);
  });
}

int command_validate(const std::vector<std::string>& args) {
  const auto app = make_command(
      "validate",
      "Checks the scenario (file, blocks, parameters, connections, rates) without running it.\n"
      "Exit status 0 when valid, 2 with the error's file:line:column.");
  std::string file;
  std::vector<std::string> overrides;
  std::vector<std::string> plugins;
  bool rates = false;
  bool flat = false;
  app->add_option("FILE", file, "the scenario (.toml)")->required();
  add_set_option(*app, overrides);
  app->add_flag("--rates", rates, "print each block's rate");
  app->add_flag("--flat", flat, "print the blocks and connections with the subsystems flattened");
  add_plugin_option(*app, plugins);
  if (const auto status = parse_command_line(*app, args)) return *status;
  if (const auto status = load_plugins(plugins)) return *status;
  return with_scenario_errors([&] {
    const Scenario sc = load_scenario(file, overrides);
    auto diagram = Diagram::build(sc);
    const Simulator sim(*diagram, sc, print_warning);
    check_tune_table(sc);  // `run` ignores [tune]; `validate` checks it
    std::printf("%s: ok — %d blocks, %zu connections, %d continuous states, base tick 1/%lld s\n",
                file.c_str(), diagram->size(), sc.connections.size(), diagram->state_size(),
                static_cast<long long>(sim.time_base().ticks_per_second()));
    if (rates) {
      for (const int v : diagram->order()) {
        const auto& node = diagram->nodes()[static_cast<std::size_t>(v)];
        std::printf("  %-20s %-32s %s\n", node.block->name().c_str(), node.block->type().c_str(),
                    node.rate.str().c_str());
      }
    }
    if (flat) std::cout << flat_listing(sc);
    print_plugins();
    return kExitOk;
  });
}

}  // namespace piezosim::cli
