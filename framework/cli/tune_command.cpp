// `piezosim tune FILE.toml --minimize METRIC | --maximize METRIC --vary block.param=LO:HI […]
//                [--constraint METRIC<=VALUE …] [--method local|global|NAME] [--max-evals N]
//                [--xtol REL] [--threads N] [--set block.param=value …] [-o OUT.h5] [--quiet]`
//
// Tunes block parameters of a scenario against one of its /metrics (framework/tune/tuning.hpp,
// on NLopt through framework/tune/optimizer.hpp); the [tune] table of the scenario says the
// same as the flags, which override it. Under mpirun every rank runs its own share of the
// starts and rank 0 gathers them (framework/tune/tune_ranks.hpp, framework/cli/mpi_launch.hpp).
// docs/tuning.md is the user's view.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "framework/cli/command_line.hpp"
#include "framework/cli/commands.hpp"
#include "framework/cli/exit_codes.hpp"
#include "framework/cli/mpi_launch.hpp"
#include "framework/cli/stop_signals.hpp"
#include "framework/error.hpp"
#include "framework/scenario.hpp"
#include "framework/sweep/spec.hpp"
#include "framework/tune/tuning.hpp"
#include "output/tune_file.hpp"

namespace piezosim::cli {

namespace {

/// The tune file when -o is not given: the run file's name with "-tune" before ".h5".
std::string default_tune_output(const Scenario& sc) {
  std::filesystem::path p(default_output(sc));
  return (p.parent_path() / (p.stem().string() + "-tune.h5")).string();
}

/// The pasteable TOML of the best point: per block, its tuned parameters.
std::string toml_snippet(const TuneSpec& spec, const std::vector<double>& x) {
  std::vector<std::string> owners;
  std::map<std::string, std::string> lines;
  for (std::size_t i = 0; i < spec.vary.size() && i < x.size(); ++i) {
    const auto target = split_target(spec.vary[i].name);
    if (lines.count(target->owner) == 0) owners.push_back(target->owner);
    lines[target->owner] += target->key + " = " + exact_number_text(x[i]) +
                            (spec.vary[i].unit.empty() ? "" : "  # " + spec.vary[i].unit) + "\n";
  }
  std::string s;
  for (const auto& owner : owners) {
    s += "# [[block]] name = \"" + owner + "\"\n" + lines[owner];
  }
  return s;
}

TuneFileData file_data(const SweepPlan& plan, const TuneSpec& spec, const TuneOutcome& out,
                       const std::string& snippet) {
  const OptimizerResult& r = out.result;
  TuneFileData t;
  t.scenario_text = plan.base.text_as_run;
  t.objective = spec.metric;
  const MetricValue* m = find_metric(out.start_run.metrics, spec.metric);
  t.objective_units = m != nullptr ? m->unit : "";
  t.maximize = spec.maximize;
  t.method = r.starts.empty() ? spec.method : r.starts.front().algorithm;
  t.return_code = r.return_code;
  t.interrupted = r.interrupted;
  t.feasible = r.feasible;
  t.ranks = out.ranks;
  t.threads = out.threads;
  for (const auto& c : spec.constraints) {
    t.constraints.push_back(c.text());
    const MetricValue* cm = find_metric(out.start_run.metrics, c.metric);
    t.constraint_units.push_back(cm != nullptr ? cm->unit : "");
  }
  for (const auto& v : spec.vary)
    t.parameters.push_back({v.name, v.unit.empty() ? "1" : v.unit, {}});
  t.constraint_values.resize(spec.constraints.size());
  for (const OptimizerRecord& h : r.history) {
    t.start.push_back(h.start);
    t.rank.push_back(h.start / out.threads);  // the CLI runs one start per thread and rank
    for (std::size_t i = 0; i < t.parameters.size(); ++i) t.parameters[i].values.push_back(h.x[i]);
    t.objective_values.push_back(h.objective);
    for (std::size_t c = 0; c < t.constraint_values.size(); ++c) {
      t.constraint_values[c].push_back(h.constraints[c]);
    }
    t.feasible_flags.push_back(h.feasible ? 1 : 0);
    t.status.push_back(h.status);
    t.wall_time.push_back(h.wall_time);
    t.elapsed.push_back(h.elapsed);
  }
  t.best_x = r.best_x;
  t.best_objective = r.best_objective;
  t.best_toml = snippet;
  return t;
}

/// Rank 0 after the tune: prints the result, writes the file; returns the exit status.
int report_tune(const std::string& file, const std::string& output, bool quiet,
                const SweepPlan& plan, const TuneSpec& spec, const TuneOutcome& out) {
  const OptimizerResult& r = out.result;

  const std::string out_file = output.empty() ? default_tune_output(plan.base) : output;
  const std::string snippet = toml_snippet(spec, r.best_x);
  if (!r.best_x.empty()) {
    std::printf("best %s = %s\n", spec.metric.c_str(), exact_number_text(r.best_objective).c_str());
    for (std::size_t i = 0; i < spec.vary.size(); ++i) {
      std::printf("%s = %s\n", spec.vary[i].name.c_str(), exact_number_text(r.best_x[i]).c_str());
    }
    std::printf("\n%s", snippet.c_str());
  }
  if (!quiet) {
    std::printf("\npiezosim %s: tune of %s\n", PIEZOSIM_VERSION, file.c_str());
    std::printf("  start       %s = %.6g\n", spec.metric.c_str(), out.start_objective);
    for (std::size_t c = 0; c < spec.constraints.size(); ++c) {
      std::printf("  constraint  %s: at start %.6g, at best %.6g (<= 0 holds)\n",
                  spec.constraints[c].text().c_str(),
                  out.start_constraints.size() > c ? out.start_constraints[c] : 0.0,
                  r.best_constraints.size() > c ? r.best_constraints[c] : 0.0);
    }
    std::printf("  method      %s, %zu start%s on %d thread%s",
                r.starts.empty() ? spec.method.c_str() : r.starts.front().algorithm.c_str(),
                r.starts.size(), r.starts.size() == 1 ? "" : "s", out.threads,
                out.threads == 1 ? "" : "s");
    if (out.ranks > 1) std::printf(" on each of %d MPI ranks", out.ranks);
    std::printf("\n");
    std::printf("  evaluations %d (%zu on a kept diagram), NLopt: %s\n", r.evaluations,
                out.reused_runs, r.return_code.c_str());
  }
  int status = kExitOk;
  try {
    write_tune_file(out_file, file_data(plan, spec, out, snippet));
    if (!quiet) std::printf("  output      %s (/tune/history, /tune/best)\n", out_file.c_str());
  } catch (const Error& e) {
    std::cerr << "piezosim tune: error: cannot write '" << out_file << "': " << e.what()
              << "\n  hint: check that the folder exists and is writable, or pass -o\n";
    status = kExitUser;
  }
  if (r.interrupted) {
    std::cerr << "piezosim tune: "
              << (stopped_by_sigterm() ? "terminated by SIGTERM" : "interrupted")
              << "; the best point so far is above and in " << out_file << "\n";
    return stopped_exit_status();
  }
  if (!r.found) {
    std::cerr << "piezosim tune: no evaluation succeeded (every run failed); " << out_file
              << " /tune/history/status says why\n";
    return kExitRun;
  }
  if (!r.feasible) {
    std::cerr << "piezosim tune: no evaluated point satisfies every constraint; the best shown "
                 "is the least violating\n  hint: widen the bounds, relax a constraint or "
                 "raise --max-evals\n";
    return kExitRun;
  }
  return status;
}

}  // namespace

int command_tune(const std::vector<std::string>& args) {
  const auto app = make_command(
      "tune",
      "Tunes block parameters of a scenario to minimise (or maximise) one of its /metrics, with\n"
      "NLopt, every evaluation a run of the scenario (docs/tuning.md). The scenario's [tune]\n"
      "table says the same as these options; the options override it. Prints `best METRIC =\n"
      "value`, one `block.param = value` line per varied parameter and the TOML to paste; writes\n"
      "/tune/history and /tune/best to OUT.h5.\n"
      "\n"
      "Under MPI: mpirun -n R piezosim tune FILE --threads T — R·T starts, T on each rank;\n"
      "rank 0 gathers every evaluation, prints the best and writes OUT.h5.");
  app->footer([] { return "MPI: " + mpi_support() + "\n"; });
  std::string file;
  std::string minimize;
  std::string maximize;
  std::vector<std::string> vary;
  std::vector<std::string> constraints;
  std::string method;
  int max_evals = 0;
  double xtol = 0.0;
  int threads = 0;
  std::vector<std::string> sets;
  std::string output;
  bool quiet = false;
  app->add_option("FILE", file, "the scenario (.toml)")->required();
  auto* min_opt =
      app->add_option("--minimize", minimize, "the /metrics name to minimise")->type_name("METRIC");
  app->add_option("--maximize", maximize, "the /metrics name to maximise")
      ->type_name("METRIC")
      ->excludes(min_opt);
  app->add_option("--vary", vary, "a parameter and its bounds (repeatable)")
      ->allow_extra_args(false)
      ->type_name("block.param=LO:HI");
  app->add_option("--constraint", constraints,
                  "METRIC<=VALUE or METRIC>=VALUE (repeatable; needs a method that takes "
                  "constraints)")
      ->allow_extra_args(false)
      ->type_name("METRIC<=VALUE");
  auto* method_opt =
      app->add_option("--method", method, "local (default), global or an NLopt algorithm name")
          ->type_name("local|global|NAME");
  auto* evals_opt = app->add_option("--max-evals", max_evals, "evaluations per start (default 200)")
                        ->check(CLI::Range(1, 100000000));
  auto* xtol_opt = app->add_option("--xtol", xtol, "relative step tolerance (default 1e-4)")
                       ->check(CLI::NonNegativeNumber)
                       ->type_name("REL");
  auto* threads_opt =
      app->add_option("-j,--threads", threads,
                      "threads, each an independent start (default 1; 0 = every core); under MPI\n"
                      "per rank (0 = the node's cores divided among its ranks)")
          ->check(CLI::Range(0, 4096));
  add_set_option(*app, sets);
  app->add_option("-o,--output", output, "the tune file (default: <run file>-tune.h5)")
      ->type_name("OUT.h5");
  app->add_flag("-q,--quiet", quiet, "print only the result");
  if (const auto status = parse_command_line(*app, args)) return *status;
  auto launched = open_launcher_comm(
      "tune", "Without mpirun, `piezosim tune --threads N` runs N starts on this machine.");
  if (!launched) return kExitUser;
  const std::unique_ptr<SweepComm> mpi = std::move(*launched);
  const int rank = mpi ? mpi->rank() : 0;
  const int ranks = mpi ? mpi->size() : 1;
  // Every rank parses and tunes the same way (so a user error stops them all); rank 0 gathers
  // the evaluations, prints and writes the file, and its exit status is every rank's.
  const bool speaker = rank == 0;
  const auto every_rank = [&mpi](int status) { return mpi ? mpi->broadcast(status) : status; };
  try {
    const std::string text = read_scenario_file(file);
    const SweepPlan plan =
        plan_points(text, file, sets, speaker ? WarningCallback(print_warning) : WarningCallback());
    TuneSpec spec = parse_tune(text, file);
    const SourceLocation flag_where{"command line"};
    if (!minimize.empty() || !maximize.empty()) {
      spec.metric = minimize.empty() ? maximize : minimize;
      spec.maximize = minimize.empty();
    }
    if (!vary.empty()) {
      spec.vary.clear();
      for (const auto& v : vary) spec.vary.push_back(parse_vary(v, {"--vary " + v}));
    }
    if (!constraints.empty()) {
      spec.constraints.clear();
      for (const auto& c : constraints) {
        spec.constraints.push_back(parse_constraint(c, {"--constraint " + c}));
      }
    }
    if (method_opt->count() > 0) spec.method = method;
    if (evals_opt->count() > 0) spec.max_evals = max_evals;
    if (xtol_opt->count() > 0) spec.xtol = xtol;
    if (threads_opt->count() > 0) spec.threads = threads;
    check_tune(spec, plan.base);

    TuneRunOptions opt;
    opt.threads = spec.threads > 0 ? spec.threads
                  : ranks > 1      ? threads_per_rank()
                              : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    // SIGTERM is handled as Ctrl-C is: the starts stop, the best point so far is written.
    opt.interrupt = catch_stop_signals();
    opt.comm = mpi.get();
    const TuneOutcome out = run_tune(plan, spec, opt);
    if (!speaker) return every_rank(0);
    // From here only rank 0 works while the others wait in every_rank() for its status: every
    // way out of report_tune, an exception included, must reach every_rank, or they wait forever.
    int status = kExitRun;
    try {
      status = report_tune(file, output, quiet, plan, spec, out);
    } catch (const UserError& e) {
      std::cerr << e.what() << "\n";
      status = kExitUser;
    } catch (const std::exception& e) {
      std::cerr << "piezosim tune: error: " << e.what() << "\n";
    }
    return every_rank(status);
  } catch (const UserError& e) {
    if (speaker) std::cerr << e.what() << "\n";
    return kExitUser;
  } catch (const std::exception& e) {
    if (speaker || ranks > 1) std::cerr << "piezosim tune: error: " << e.what() << "\n";
    return kExitRun;
  }
}

}  // namespace piezosim::cli
