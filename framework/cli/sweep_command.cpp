// `piezosim sweep FILE [-o OUT] [--threads N] [--set block.param=value]... [--metrics-only]
//                 [--quiet]`
//
// Runs the [sweep] of a scenario (framework/sweep/sweep.hpp) on the machine's cores; under mpirun,
// on every rank. MPI lives in libpiezosim-mpi.so (framework/cli/mpi/), built when CMake found MPI
// (PZ_HAVE_MPI) and loaded from here only when the process was started by a launcher
// (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK in the environment), so a plain `piezosim`
// neither loads nor initialises MPI.
#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "framework/cli/command_line.hpp"
#include "framework/cli/commands.hpp"
#include "framework/cli/exit_codes.hpp"
#include "framework/cli/mpi/mpi_module.hpp"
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

/// World size announced by an MPI launcher, or 0 when not launched by one.
int launcher_world_size() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* v = std::getenv(var)) {
      const int n = std::atoi(v);
      if (n > 0) return n;
    }
  }
  if (std::getenv("PMIX_RANK") != nullptr) return 1;
  return 0;
}

int launcher_world_rank() {
  for (const char* var : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"}) {
    if (const char* v = std::getenv(var)) return std::atoi(v);
  }
  return 0;
}

/// Ranks on this node (to share its cores), 1 when unknown.
int launcher_local_size() {
  for (const char* var : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", "PMI_LOCAL_SIZE"}) {
    if (const char* v = std::getenv(var)) {
      const int n = std::atoi(v);
      if (n > 0) return n;
    }
  }
  return 1;
}

#ifdef PZ_HAVE_MPI
/// libpiezosim-mpi.so, looked for beside the executable (the build tree) and in the installed
/// library folder. It stays loaded to the end of the process: MPI registers exit handlers.
class MpiModule {
 public:
  MpiModule() {
    const std::string exe_dir = executable_dir();
    std::string tried;
    const std::string installed = exe_dir + "/../" PZ_INSTALL_LIBDIR "/piezosim/libpiezosim-mpi.so";
    for (const std::string& path : {exe_dir + "/libpiezosim-mpi.so", installed}) {
      handle_ = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle_ != nullptr) break;
      const char* err = ::dlerror();
      tried += "\n    " + (err != nullptr ? std::string(err) : path);
    }
    if (handle_ == nullptr) {
      why_ = "cannot load libpiezosim-mpi.so:" + tried;
      return;
    }
    const auto version =
        reinterpret_cast<PzMpiModuleVersionFn>(::dlsym(handle_, "piezosim_mpi_module_version"));
    library_ = reinterpret_cast<PzMpiLibraryFn>(::dlsym(handle_, "piezosim_mpi_library"));
    open_ = reinterpret_cast<PzMpiOpenFn>(::dlsym(handle_, "piezosim_mpi_open"));
    if (version == nullptr || library_ == nullptr || open_ == nullptr) {
      why_ = "libpiezosim-mpi.so lacks the piezosim_mpi_* functions";
    } else if (version() != PZ_MPI_MODULE_VERSION) {
      why_ = "libpiezosim-mpi.so is from another piezosim build (module version " +
             std::to_string(version()) + ", expected " + std::to_string(PZ_MPI_MODULE_VERSION) +
             ")";
    }
    if (!why_.empty()) open_ = nullptr;
  }

  bool usable() const { return open_ != nullptr; }
  /// Why the module cannot be used (empty when it can).
  const std::string& why() const { return why_; }
  std::string library() const {
    std::array<char, 512> text{};
    library_(text.data(), static_cast<int>(text.size()));
    return text.data();
  }
  std::unique_ptr<SweepComm> open() const { return std::unique_ptr<SweepComm>(open_()); }

 private:
  static std::string executable_dir() {
    std::array<char, 4096> path{};
    const ssize_t n = ::readlink("/proc/self/exe", path.data(), path.size() - 1);
    if (n <= 0) return ".";
    std::string p(path.data(), static_cast<std::size_t>(n));
    const auto slash = p.rfind('/');
    return slash == std::string::npos ? "." : p.substr(0, slash);
  }

  void* handle_ = nullptr;
  PzMpiLibraryFn library_ = nullptr;
  PzMpiOpenFn open_ = nullptr;
  std::string why_;
};
#endif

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
#ifdef PZ_HAVE_MPI
    const MpiModule module;
    const std::string mpi =
        module.usable() ? "yes (" + module.library() + ")" : "no (" + module.why() + ")";
#else
    const std::string mpi = "no (rebuild with OpenMPI to share runs between ranks)";
#endif
    return "MPI: " + mpi + "\nHDF5 thread-safe: " + (hdf5_is_threadsafe() ? "yes" : "no") + "\n";
  });
  if (const auto status = parse_command_line(*app, args)) return *status;
  const int world = launcher_world_size();
  const auto mpi_unavailable = [&](const std::string& why) {
    if (launcher_world_rank() == 0) {
      std::cerr << "piezosim: error: under mpirun, every one of the " << world
                << " processes would run the whole sweep: " << why
                << "\n"
                   "  hint: install OpenMPI (apt-get install libopenmpi-dev openmpi-bin), then "
                   "reconfigure and rebuild (cmake --preset release && cmake --build --preset "
                   "release); `piezosim sweep --help` then says \"MPI: yes\". Without mpirun, "
                   "`piezosim sweep` already uses every core of this machine.\n";
    }
    return kExitUser;
  };
  std::unique_ptr<SweepComm> mpi;
#ifdef PZ_HAVE_MPI
  if (world > 0) {
    const MpiModule module;
    if (module.usable()) {
      mpi = module.open();
    } else if (world > 1) {
      return mpi_unavailable(module.why());
    }
  }
#else
  if (world > 1) return mpi_unavailable("this piezosim was built without MPI");
#endif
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
    if (opt.threads == 0 && ranks > 1) {
      const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
      opt.threads = std::max(1, static_cast<int>(hw) / launcher_local_size());
    }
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
