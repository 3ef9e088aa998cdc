// `piezosim sweep FILE [-o OUT] [--threads N] [--set block.param=value]... [--metrics-only]
//                 [--quiet]`
//
// Runs the [sweep] of a scenario (framework/sweep/sweep.hpp) on the machine's cores; under mpirun,
// on every rank. MPI lives in libpiezosim-mpi.so (framework/cli/mpi/), built when CMake found MPI
// (PZ_HAVE_MPI) and loaded (framework/cli/mpi_launch.hpp) only when the process was started by a
// launcher (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK in the environment), so a plain `piezosim`
// neither loads nor initialises MPI.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "framework/cli/command_line.hpp"
#include "framework/cli/commands.hpp"
#include "framework/cli/exit_codes.hpp"
#include "framework/cli/mpi_launch.hpp"
#include "framework/cli/progress_bar.hpp"
#include "framework/cli/stop_signals.hpp"
#include "framework/sweep/sweep.hpp"
#include "output/sweep_file.hpp"

namespace piezosim::cli {

namespace {

/// The help's last lines (of a threaded sweep; under MPI, see the description).
const char* kSweepExitStatus =
    "exit status: 0 every run completed, 2 user error, 3 some runs failed (see the summary),\n"
    "130 interrupted (Ctrl-C), 143 terminated (SIGTERM)";

struct SweepArgs {
  std::string file;
  std::string output;
  std::vector<std::string> sets;
  int threads = 0;  // every core
  bool quiet = false;
  bool metrics_only = false;
};

/// The options of `piezosim sweep`, declared into `a`.
std::unique_ptr<CLI::App> sweep_command_line(SweepArgs& a) {
  auto app = make_command(
      "sweep",
      "Runs every combination of the scenario's [sweep] table (docs/sweeps.md), in parallel.\n"
      "\n"
      "Under MPI: mpirun -n 4 piezosim sweep FILE — ranks share the runs (run i on rank i mod 4);\n"
      "rank 0 writes the summary. The files are the same as those of a threaded sweep.");
  app->add_option("FILE", a.file, "the scenario (.toml) with a [sweep] table")->required();
  app->add_option("-o,--output", a.output,
                  "the sweep file (default: the [log] file, or <scenario>.h5); the runs go to\n"
                  "OUT-stem.runs/<index>.h5, the summary table also to OUT-stem.csv")
      ->type_name("OUT.h5");
  app->add_option("-j,--threads", a.threads,
                  "worker threads (default: every core; under MPI: the cores of the node\n"
                  "divided among its ranks)")
      ->check(CLI::Range(1, 4096))
      ->type_name("N");
  add_set_option(*app, a.sets)->description("override a parameter in every run (not a swept one)");
  app->add_flag("--metrics-only", a.metrics_only, "write no run files, only the summary");
  app->add_flag("-q,--quiet", a.quiet, "no progress bar and no summary on stdout");
  return app;
}

std::string parameter_list(const SweepSpec& spec) {
  std::string s;
  const char* sep = spec.mode == SweepSpec::Mode::kGrid ? " × " : ", ";
  for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
    s += (j ? sep : "") + spec.parameters[j].name;
  }
  return s;
}

/// The first rows of the summary as a text table (parameters and metrics).
void print_table(const SweepPlan& plan, const SweepOutcome& out) {
  const SummaryTable t = summary_table(plan, out.runs);
  std::vector<const SummaryTable::Column*> cols;
  int metrics = 0;
  for (const auto& c : t.columns) {
    if (c.kind == "index" || c.kind == "status" || c.kind == "parameter") cols.push_back(&c);
    if (c.kind == "metric" && metrics < 4) {
      cols.push_back(&c);
      ++metrics;
    }
  }
  const std::size_t shown = std::min<std::size_t>(t.rows, 20);
  std::vector<std::size_t> width;
  for (const auto* c : cols) {
    std::size_t w = c->name.size();
    for (std::size_t i = 0; i < shown; ++i) {
      std::string cell = c->texts[i];
      if (c->kind == "metric" && cell != "nan") {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", c->numbers[i]);
        cell = buf;
      }
      w = std::max(w, cell.size());
    }
    width.push_back(std::min<std::size_t>(w, 24));
  }
  const auto cell_of = [](const SummaryTable::Column& c, std::size_t i) {
    if (c.kind == "metric" && c.texts[i] != "nan") {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", c.numbers[i]);
      return std::string(buf);
    }
    return c.texts[i].size() > 24 ? c.texts[i].substr(0, 23) + "…" : c.texts[i];
  };
  std::printf("   ");
  for (std::size_t k = 0; k < cols.size(); ++k) {
    std::printf(" %-*s", static_cast<int>(width[k]), cols[k]->name.c_str());
  }
  std::printf("\n");
  for (std::size_t i = 0; i < shown; ++i) {
    std::printf("   ");
    for (std::size_t k = 0; k < cols.size(); ++k) {
      std::printf(" %-*s", static_cast<int>(width[k]), cell_of(*cols[k], i).c_str());
    }
    std::printf("\n");
  }
  if (t.rows > shown) std::printf("    … %zu more rows in %s\n", t.rows - shown, out.csv.c_str());
}

void print_summary(const SweepPlan& plan, const SweepOutcome& out) {
  const std::size_t n = out.runs.size();
  std::printf("piezosim %s: sweep of %s\n", PIEZOSIM_VERSION, plan.path.c_str());
  std::printf("  runs        %zu (%s: %s)", n, mode_name(plan.spec.mode),
              parameter_list(plan.spec).c_str());
  if (plan.spec.mode == SweepSpec::Mode::kMonteCarlo) {
    std::printf(", seed %llu", static_cast<unsigned long long>(plan.spec.seed));
  }
  std::printf("\n  status      %zu completed, %zu failed, %zu invalid",
              out.count(RunStatus::kCompleted), out.count(RunStatus::kFailed),
              out.count(RunStatus::kInvalid));
  const std::size_t stopped = out.count(RunStatus::kInterrupted) + out.count(RunStatus::kNotRun);
  if (stopped > 0) std::printf(", %zu interrupted or not run", stopped);
  std::printf("\n  workers     %d thread%s", out.threads, out.threads == 1 ? "" : "s");
  if (out.ranks > 1) std::printf(" on rank 0, %d MPI ranks", out.ranks);
  std::printf("; %.3f s wall time\n", out.wall_time);
  print_table(plan, out);
  if (out.runs_dir.empty()) {
    std::printf("  output      %s (/summary), %s\n", out.output.c_str(), out.csv.c_str());
  } else {
    std::printf("  output      %s (/summary, /runs/<i> → %s/<i>.h5), %s\n", out.output.c_str(),
                out.runs_dir.c_str(), out.csv.c_str());
  }
}

void report_failures(const SweepPlan& plan, const SweepOutcome& out) {
  int listed = 0;
  std::size_t failures = 0;
  for (const auto& r : out.runs) {
    if (r.status != RunStatus::kFailed && r.status != RunStatus::kInvalid) continue;
    ++failures;
    if (listed++ >= 10) continue;
    std::string values;
    for (const auto& o : plan.spec.overrides(r.index)) values += (values.empty() ? "" : " ") + o;
    std::cerr << "piezosim: run " << r.index << " (" << values << ") " << status_name(r.status)
              << ": " << r.message << "\n";
  }
  if (failures > 10) std::cerr << "piezosim: … and " << failures - 10 << " more\n";
  if (failures > 0) {
    std::cerr << "  the other runs are complete; " << out.csv << " and /summary in " << out.output
              << " give every run's status\n";
  }
}

}  // namespace

int command_sweep(const std::vector<std::string>& args) {
  SweepArgs a;
  const auto app = sweep_command_line(a);
  // The help says whether this build can share the runs between MPI ranks; the module is
  // looked at only when the help is printed.
  app->footer(std::string(kSweepExitStatus));
  app->footer([] {
    return "MPI: " + mpi_support() +
           "\nHDF5 thread-safe: " + (hdf5_is_threadsafe() ? "yes" : "no") + "\n";
  });
  if (const auto status = parse_command_line(*app, args)) return *status;
  auto launched = open_launcher_comm(
      "sweep", "Without mpirun, `piezosim sweep` already uses every core of this machine.");
  if (!launched) return kExitUser;
  const std::unique_ptr<SweepComm> mpi = std::move(*launched);
  const int rank = mpi ? mpi->rank() : 0;
  const int ranks = mpi ? mpi->size() : 1;
  // Every rank parses the scenario (the same way, so a user error stops them all); rank 0 speaks.
  const bool speaker = rank == 0;
  try {
    const SweepPlan plan =
        load_sweep(a.file, a.sets, speaker ? WarningCallback(print_warning) : WarningCallback());
    SweepOptions opt;
    opt.output = a.output;
    opt.threads = a.threads;
    if (opt.threads == 0 && ranks > 1) opt.threads = threads_per_rank();
    opt.write_runs = !a.metrics_only;
    ProgressBar bar(ranks > 1 ? "rank 0 of " + std::to_string(ranks) + " " : std::string());
    if (speaker && !a.quiet && isatty(STDERR_FILENO)) {
      opt.progress = [&bar](const SweepProgress& p) {
        bar.draw_counts(p.completed, p.failed, p.total, p.finished);
        if (p.finished) bar.clear();
      };
    }
    // SIGTERM is handled as Ctrl-C is: the runs stop, the summary lists which ones completed.
    opt.interrupt = catch_stop_signals();
    opt.comm = mpi.get();
    SweepFile files;  // the sweep's files are HDF5 (output/sweep_file.hpp)
    const SweepOutcome out = run_sweep(plan, opt, files);
    const bool stopped = out.exit_status == kExitInterrupted;
    if (speaker) {
      if (!a.quiet) print_summary(plan, out);
      report_failures(plan, out);
      if (stopped) {
        std::cerr << "piezosim: sweep "
                  << (stopped_by_sigterm() ? "terminated by SIGTERM" : "interrupted") << "; "
                  << out.output << " lists the runs that completed\n";
      }
    }
    return stopped ? stopped_exit_status() : out.exit_status;
  } catch (const UserError& e) {
    if (speaker) std::cerr << e.what() << "\n";
    return kExitUser;
  } catch (const std::exception& e) {
    if (speaker || ranks > 1) std::cerr << "piezosim: error: " << e.what() << "\n";
    return kExitRun;
  }
}

}  // namespace piezosim::cli
