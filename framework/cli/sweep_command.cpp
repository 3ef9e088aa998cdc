// `piezosim sweep FILE [-o OUT] [--threads N] [--set block.param=value]... [--metrics-only]
//                 [--quiet]`
//
// Runs the [sweep] of a scenario (framework/sweep.hpp) on the machine's cores; under mpirun, on
// every rank. MPI lives here and only here: the `piezosim` executable links MPI when CMake found
// it (PZ_HAVE_MPI), the core library and the tests never do. MPI is initialised only when the
// process was started by a launcher (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK in the
// environment), so a plain `piezosim sweep` never touches it.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "framework/cli/commands.hpp"
#include "framework/sweep.hpp"

#ifdef PZ_HAVE_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only: no deprecated C++ bindings to link
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace piezosim::cli {

namespace {

constexpr int kExitOk = 0;
constexpr int kExitUser = 2;
constexpr int kExitRun = 3;

std::atomic<bool> g_sweep_interrupted{false};
extern "C" void on_sweep_sigint(int) { g_sweep_interrupted.store(true); }

const char* kSweepUsage =
    "usage: piezosim sweep FILE [-o OUT.h5] [--threads N] [--set block.param=value]...\n"
    "                      [--metrics-only] [--quiet]\n"
    "\n"
    "Runs every combination of the scenario's [sweep] table (docs/sweeps.md), in parallel.\n"
    "\n"
    "  -o, --output OUT    the sweep file (default: the [log] file, or <scenario>.h5); the runs\n"
    "                      go to OUT-stem.runs/<index>.h5, the summary table also to OUT-stem.csv\n"
    "  -j, --threads N     worker threads (default: every core; under MPI: the cores of the node\n"
    "                      divided among its ranks)\n"
    "  --set k=v           override a parameter in every run (not a swept one)\n"
    "  --metrics-only      write no run files, only the summary\n"
    "  -q, --quiet         no progress bar and no summary on stdout\n"
    "\n"
    "Under MPI: mpirun -n 4 piezosim sweep FILE — ranks share the runs (run i on rank i mod 4);\n"
    "rank 0 writes the summary. The files are the same as those of a threaded sweep.\n"
    "\n"
    "exit status: 0 every run completed, 2 user error, 3 some runs failed (see the summary),\n"
    "130 interrupted\n";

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

[[maybe_unused]] int launcher_world_rank() {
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
/// SweepComm over MPI_COMM_WORLD. Only the main thread calls MPI (MPI_THREAD_FUNNELED).
class MpiComm final : public SweepComm {
 public:
  MpiComm() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiComm() override { MPI_Finalize(); }
  MpiComm(const MpiComm&) = delete;
  MpiComm& operator=(const MpiComm&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void barrier() override { MPI_Barrier(MPI_COMM_WORLD); }
  std::vector<std::string> gather(const std::string& blob) override {
    if (blob.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      std::fprintf(stderr, "piezosim: error: rank %d has more than 2 GiB of run records\n", rank_);
      MPI_Abort(MPI_COMM_WORLD, kExitRun);
    }
    const int mine = static_cast<int>(blob.size());
    std::vector<int> sizes(static_cast<std::size_t>(size_));
    MPI_Gather(&mine, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<int> offsets(static_cast<std::size_t>(size_), 0);
    std::string all;
    if (rank_ == 0) {
      long long total = 0;
      for (int r = 0; r < size_; ++r) {
        offsets[static_cast<std::size_t>(r)] = static_cast<int>(total);
        total += sizes[static_cast<std::size_t>(r)];
      }
      if (total > std::numeric_limits<int>::max()) {
        std::fprintf(stderr, "piezosim: error: more than 2 GiB of run records\n");
        MPI_Abort(MPI_COMM_WORLD, kExitRun);
      }
      all.resize(static_cast<std::size_t>(total));
    }
    MPI_Gatherv(blob.data(), mine, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR,
                0, MPI_COMM_WORLD);
    std::vector<std::string> out;
    if (rank_ == 0) {
      for (int r = 0; r < size_; ++r) {
        out.push_back(all.substr(static_cast<std::size_t>(offsets[static_cast<std::size_t>(r)]),
                                 static_cast<std::size_t>(sizes[static_cast<std::size_t>(r)])));
      }
    }
    return out;
  }
  int broadcast(int value) override {
    MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return value;
  }

 private:
  int rank_ = 0;
  int size_ = 1;
};

std::string mpi_library() {
  char version[MPI_MAX_LIBRARY_VERSION_STRING] = {0};
  int len = 0;
  MPI_Get_library_version(version, &len);  // allowed before MPI_Init
  std::string v(version, static_cast<std::size_t>(std::max(0, len)));
  const auto nl = v.find_first_of(",\n");
  if (nl != std::string::npos) v = v.substr(0, nl);
  return v;
}
#endif

struct SweepArgs {
  std::string file;
  std::string output;
  std::vector<std::string> sets;
  int threads = 0;
  bool quiet = false;
  bool metrics_only = false;
  bool help = false;
};

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "piezosim: error: " << what << "\n  hint: run `piezosim sweep --help`\n";
  std::exit(kExitUser);
}

int parse_threads(const std::string& text) {
  char* end = nullptr;
  const long n = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || n < 1 || n > 4096) {
    usage_error("--threads needs a whole number from 1 to 4096, got '" + text + "'");
  }
  return static_cast<int>(n);
}

SweepArgs parse(const std::vector<std::string>& args) {
  SweepArgs a;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= args.size()) usage_error(std::string(flag) + " needs a value");
      return args[++i];
    };
    if (arg == "-h" || arg == "--help") {
      a.help = true;
    } else if (arg == "-o" || arg == "--output") {
      a.output = value("-o");
    } else if (arg.rfind("--output=", 0) == 0) {
      a.output = arg.substr(9);
    } else if (arg == "--set") {
      a.sets.push_back(value("--set"));
    } else if (arg.rfind("--set=", 0) == 0) {
      a.sets.push_back(arg.substr(6));
    } else if (arg == "--threads" || arg == "-j") {
      a.threads = parse_threads(value("--threads"));
    } else if (arg.rfind("--threads=", 0) == 0) {
      a.threads = parse_threads(arg.substr(10));
    } else if (arg == "--quiet" || arg == "-q") {
      a.quiet = true;
    } else if (arg == "--metrics-only") {
      a.metrics_only = true;
    } else if (!arg.empty() && arg[0] == '-') {
      usage_error("unknown option '" + arg + "'");
    } else if (a.file.empty()) {
      a.file = arg;
    } else {
      usage_error("unexpected argument '" + arg + "'");
    }
  }
  return a;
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
  std::printf("\n  status      %zu completed, %zu failed, %zu invalid", out.count(RunStatus::kCompleted),
              out.count(RunStatus::kFailed), out.count(RunStatus::kInvalid));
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
    std::cerr << "  the other runs are complete; " << out.csv << " and /summary in "
              << out.output << " give every run's status\n";
  }
}

}  // namespace

int command_sweep(const std::vector<std::string>& args) {
  const SweepArgs a = parse(args);
  const int world = launcher_world_size();
#ifdef PZ_HAVE_MPI
  if (a.help) {
    std::cout << kSweepUsage << "\nMPI: yes (" << mpi_library() << ")\n"
              << "HDF5 thread-safe: " << (hdf5_is_threadsafe() ? "yes" : "no") << "\n";
    return kExitOk;
  }
  std::unique_ptr<MpiComm> mpi;
  if (world > 0) mpi = std::make_unique<MpiComm>();
  const int rank = mpi ? mpi->rank() : 0;
  const int ranks = mpi ? mpi->size() : 1;
#else
  if (a.help) {
    std::cout << kSweepUsage << "\nMPI: no (rebuild with OpenMPI to share runs between ranks)\n"
              << "HDF5 thread-safe: " << (hdf5_is_threadsafe() ? "yes" : "no") << "\n";
    return kExitOk;
  }
  if (world > 1) {
    if (launcher_world_rank() == 0) {
      std::cerr << "piezosim: error: this piezosim was built without MPI, so under mpirun every "
                   "one of the "
                << world
                << " processes would run the whole sweep\n"
                   "  hint: install OpenMPI (apt-get install libopenmpi-dev openmpi-bin), then "
                   "reconfigure and rebuild (cmake --preset release && cmake --build --preset "
                   "release); `piezosim sweep --help` then says \"MPI: yes\". Without mpirun, "
                   "`piezosim sweep` already uses every core of this machine.\n";
    }
    return kExitUser;
  }
  const int rank = 0;
  const int ranks = 1;
#endif
  // Every rank parses the scenario (the same way, so a user error stops them all); rank 0 speaks.
  const bool speaker = rank == 0;
  if (a.file.empty()) {
    if (speaker) std::cerr << "piezosim: error: sweep needs a scenario FILE\n  hint: run `piezosim sweep --help`\n";
    return kExitUser;
  }
  try {
    const SweepPlan plan = load_sweep(a.file, a.sets);
    SweepOptions opt;
    opt.output = a.output;
    opt.threads = a.threads;
    if (opt.threads == 0 && ranks > 1) {
      const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
      opt.threads = std::max(1, static_cast<int>(hw) / launcher_local_size());
    }
    opt.write_runs = !a.metrics_only;
    opt.progress = speaker && !a.quiet && isatty(STDERR_FILENO);
    opt.interrupt = &g_sweep_interrupted;
#ifdef PZ_HAVE_MPI
    opt.comm = mpi.get();
#endif
    std::signal(SIGINT, on_sweep_sigint);
    const SweepOutcome out = run_sweep(plan, opt);
    if (speaker) {
      if (!a.quiet) print_summary(plan, out);
      report_failures(plan, out);
      if (out.exit_status == 130) {
        std::cerr << "piezosim: sweep interrupted; " << out.output
                  << " lists the runs that completed\n";
      }
    }
    return out.exit_status;
  } catch (const UserError& e) {
    if (speaker) std::cerr << e.what() << "\n";
    return kExitUser;
  } catch (const std::exception& e) {
    if (speaker || ranks > 1) std::cerr << "piezosim: error: " << e.what() << "\n";
    return kExitRun;
  }
}

}  // namespace piezosim::cli
