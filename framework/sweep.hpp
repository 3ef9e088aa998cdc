// Parameter sweeps: the [sweep] table of a scenario, its expansion into runs, and running them on
// every core (and, through SweepComm, on several MPI ranks). docs/sweeps.md is the user's view.
//
//   [sweep]
//   mode = "grid"                              # "grid" (default) | "zip" | "monte_carlo"
//   "pid.kp" = { linspace = [1e5, 3e5, 8] }    # or logspace = [a, b, n] (a, b are values)
//   "pid.ki" = [1e8, 5e8]                      # or any list of values
//   # monte_carlo: runs = 100, seed = 7, "stage.wn" = { normal = [2700, 50] } | { uniform = [lo,
//   hi] }
//
// Each run is the scenario with "block.param=value" overrides (parse_scenario's --set mechanism),
// so a run of the sweep is bit-identical to `piezosim run FILE --set block.param=value` with the
// value printed here (the shortest text that reads back to the same double).
//
// Output (one sweep, OUT = `-o`, or the file `run` would write):
//   OUT                    /scenario, /sweep (attributes), /summary/<column>, and
//                          /runs/<index> = an HDF5 external link to OUT-stem.runs/<index>.h5:/
//   OUT-stem.runs/<i>.h5   the run file, exactly as `piezosim run` writes it, plus attributes on
//                          its root group: sweep_index and every swept parameter's value
//   OUT-stem.csv           the summary table
//
// Threads: every worker thread parses, builds and simulates on its own, keeping its built
// diagram for its next runs when they differ only in block parameters (RunWorker); there is no
// shared mutable state (plugins are loaded by plan_sweep on the calling thread, so workers only
// read the registry and the plan). HDF5 is
// the one shared library: every HDF5 call made here holds hdf5_mutex(); the runs' own Hdf5Log
// calls (made inside Simulator::run) rely on the library's thread safety when it has it (Debian's
// serial libhdf5 is built with --enable-threadsafe) and otherwise hold hdf5_mutex() for the whole
// logged run (correct, but the logged runs are then serialised).
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "framework/error.hpp"
#include "framework/scenario.hpp"
#include "framework/sweep_comm.hpp"
#include "output/hdf5_log.hpp"

namespace piezosim {

class Simulator;
struct RunResult;

// ---------------------------------------------------------------------------------------------
// The [sweep] table

/// One swept value as it goes into an override and into the summary.
struct SweepValue {
  enum class Kind { kNumber, kInteger, kBool, kString, kOther };
  Kind kind = Kind::kNumber;
  double number = 0.0;       ///< kNumber; kInteger and kBool as a double too
  std::int64_t integer = 0;  ///< kInteger, kBool (0/1)
  std::string text;          ///< kString: the string; kOther: its TOML text (an array, a table)

  static SweepValue of(double v);
  static SweepValue of_integer(std::int64_t v);
  /// The value in TOML, for a "block.param=<toml>" override. A number is written in the shortest
  /// form that parses back to the same double (std::to_chars), so nothing is lost.
  std::string toml() const;
  /// For tables, CSV and messages: toml() without the quotes of a string.
  std::string display() const;
  bool operator==(const SweepValue& o) const;
};

/// Shortest text that reads back to exactly `v`, always a TOML float: "0.1", "2e+05", "300.0",
/// "-0.0" (std::to_chars, plus ".0" where it would look like an integer).
std::string exact_number_text(double v);

struct SweepParameter {
  std::string name;      ///< "block.param" (or "solver.rtol", "simulation.t_end")
  std::string unit;      ///< from the block type's parameter, "" when not known
  std::string how;       ///< as written, for messages: "linspace [1e5, 3e5, 8]", "list of 2"
  SourceLocation where;  ///< its key in [sweep]
  /// A file-path parameter (ParamSpec::file_path): the scenario's folder, from which a relative
  /// value written in [sweep] is read, as it would be written in the block; "" otherwise.
  std::string file_folder;
};

struct SweepSpec {
  enum class Mode { kGrid, kZip, kMonteCarlo };
  Mode mode = Mode::kGrid;
  std::uint64_t seed = 0;                  ///< monte_carlo (default 0)
  std::vector<SweepParameter> parameters;  ///< in the order written
  /// values[i][j]: parameter j in run i. Grid order: the last parameter varies fastest.
  std::vector<std::vector<SweepValue>> values;
  SourceLocation where;  ///< the [sweep] header

  std::size_t size() const { return values.size(); }
  /// "block.param=value" of run `i`, in parameter order; a relative value of a file-path
  /// parameter resolved against its file_folder.
  std::vector<std::string> overrides(std::size_t i) const;
};

const char* mode_name(SweepSpec::Mode mode);

/// The most runs one sweep may expand to.
constexpr std::size_t kMaxSweepRuns = 1000000;

/// Reads and expands the [sweep] table of `text`. `base` (the scenario parsed without sweep
/// values), when given, is used to check that every key names a block and one of its parameters
/// and to find the parameters' units. @throws ScenarioError (file:line:col, hint), also when the
/// text has no [sweep].
SweepSpec parse_sweep(const std::string& text, const std::string& path,
                      const Scenario* base = nullptr);

// ---------------------------------------------------------------------------------------------
// Random draws (monte_carlo): counter-based, so a run's values depend only on (seed, parameter
// name, run index) — not on the order of the keys, the number of runs or the thread that asks.

namespace sweep_random {
/// SplitMix64's output function of `x` (a bijective 64-bit mix).
std::uint64_t mix(std::uint64_t x);
/// The stream of one (seed, parameter name, run): SplitMix64 seeded with a hash of the three.
std::uint64_t stream_seed(std::uint64_t seed, const std::string& name, std::uint64_t run);
/// Uniform in [lo, hi): lo + (hi − lo)·u, u the top 53 bits of the stream's first output.
double uniform(std::uint64_t seed, const std::string& name, std::uint64_t run, double lo,
               double hi);
/// Normal(mean, sd) by Box–Muller in Marsaglia's polar form (no sin/cos), with a logarithm
/// written in plain IEEE arithmetic: the same bits on every platform and C library.
double normal(std::uint64_t seed, const std::string& name, std::uint64_t run, double mean,
              double sd);
/// ln x for finite x > 0 in plain arithmetic (within 1 ulp or so of std::log).
double portable_log(double x);
}  // namespace sweep_random

// ---------------------------------------------------------------------------------------------
// Running

/// A sweep ready to run: the scenario text, the user's --set overrides (applied before every
/// run's own values), the scenario parsed with them, and the expanded [sweep].
struct SweepPlan {
  std::string text;
  std::string path;
  std::vector<std::string> sets;
  Scenario base;
  SweepSpec spec;

  std::size_t size() const { return spec.size(); }
  /// `sets` followed by run i's "block.param=value" strings.
  std::vector<std::string> run_overrides(std::size_t i) const;
};

/// Parses the scenario (with `sets`) and its [sweep]; checks that a --set does not also name a
/// swept parameter, and that run 0 parses and builds. @throws ScenarioError / UserError.
SweepPlan plan_sweep(const std::string& text, const std::string& path,
                     const std::vector<std::string>& sets = {});
/// Reads `path` and plans it. @throws ScenarioError (also when the file cannot be read).
SweepPlan load_sweep(const std::string& path, const std::vector<std::string>& sets = {});

enum class RunStatus : std::uint8_t {
  kCompleted,    ///< ran to t_end
  kFailed,       ///< solver failure or non-finite value (the run file keeps what was logged)
  kInvalid,      ///< this combination is not a valid scenario (a parameter out of range, …)
  kInterrupted,  ///< Ctrl-C while it ran (the run file is valid up to there)
  kNotRun,       ///< Ctrl-C before it started
};
const char* status_name(RunStatus s);

/// What the summary keeps of one run.
struct RunRecord {
  std::size_t index = 0;
  RunStatus status = RunStatus::kNotRun;
  std::string message;  ///< the failure (kFailed, kInvalid, kInterrupted)
  std::vector<MetricValue> metrics;
  double t_reached = 0.0;  ///< s
  double wall_time = 0.0;  ///< s
  std::int64_t steps = 0;  ///< solver steps
  bool has_file = false;   ///< a run file was written
};

/// The /meta attributes `piezosim run` writes for a run (the same keys and values).
std::map<std::string, MetaValue> run_meta(const Scenario& sc, const Simulator& sim,
                                          const RunResult& r);

/// Every HDF5 call the sweep makes itself holds this mutex (see the header comment).
std::mutex& hdf5_mutex();
/// Whether the HDF5 library in use was built thread-safe (H5is_library_threadsafe); false when
/// the environment has PIEZOSIM_HDF5_ASSUME_UNSAFE=1 (to test the serialised path).
bool hdf5_is_threadsafe();

/// Runs combinations of `plan`, one at a time (one worker per thread): the combination as a
/// scenario, built, Simulator::run, and — when `file` is not empty — `file` written like
/// `piezosim run` writes it, plus the sweep attributes. Never throws: every failure becomes the
/// record's status and message.
///
/// Diagram reuse. Parsing the scenario and building the diagram cost as much as a short run, so
/// a worker keeps the scenario and diagram of its last run. A run whose own overrides all name
/// parameters of blocks re-creates only those blocks (and any an earlier run changed), through
/// apply_parameter_override and Diagram::replace_block — the loader's readers and make_block,
/// so values are checked as parse_scenario and Diagram::build check them — and makes a new
/// Simulator (cheap: no parsing, no graph). It parses and builds from scratch when
///   - an override names anything else (simulation.t_end, a solver or log key): structure;
///   - a re-created block does not declare the same ports, widths, sample time, state size, …
///     (Diagram::replace_block says no); that build is then kept for the next runs;
///   - re-creating fails: the full path then reports the run (kInvalid, parse_scenario's or
///     build's own message, file:line:col), and the next run starts from a fresh build.
/// Every block is initialised at the start of every run and the signal buffer zeroed
/// (Simulator::run), so a run starts as it would on a fresh build: the results are the same, bit
/// for bit, as with `reuse` false (tests/framework/sweep/sweep_reuse_test.cpp).
class RunWorker {
 public:
  /// `reuse` false: parse and build every run from scratch.
  explicit RunWorker(const SweepPlan& plan, bool reuse = true);
  ~RunWorker();
  RunWorker(const RunWorker&) = delete;
  RunWorker& operator=(const RunWorker&) = delete;

  RunRecord run_one(std::size_t index, const std::string& file,
                    const std::atomic<bool>* interrupt = nullptr);

  /// Runs that used the kept diagram, and runs that parsed and built (tests, benchmarks).
  std::size_t reused_runs() const { return reused_; }
  std::size_t built_runs() const { return built_; }

 private:
  struct Kept;
  /// Prepares a run on the kept diagram: `own` its overrides, `overrides` the plan's --set and
  /// then `own`, `blocks` the block each of `own` sets. False when it needs a full build.
  bool reuse_kept(const std::vector<std::string>& own, const std::vector<std::string>& overrides,
                  const std::vector<int>& blocks);

  const SweepPlan& plan_;
  bool reuse_;
  std::unique_ptr<Kept> kept_;          ///< the last run's scenario and diagram
  std::unique_ptr<ScenarioText> text_;  ///< for text_as_run, made when first needed
  std::size_t reused_ = 0;
  std::size_t built_ = 0;
};

/// The records of some runs as bytes (doubles bit for bit), for SweepComm::gather.
std::string serialize_records(const std::vector<RunRecord>& records);
/// @throws Error on a malformed blob.
std::vector<RunRecord> deserialize_records(const std::string& blob);

struct SweepOptions {
  std::string output;      ///< the sweep file; "" = what `run` would write
  int threads = 0;         ///< per process; 0 = std::thread::hardware_concurrency()
  bool write_runs = true;  ///< false (--metrics-only): no run files, only the summary
  bool progress = false;   ///< draw a progress bar on stderr
  const std::atomic<bool>* interrupt = nullptr;
  SweepComm* comm = nullptr;  ///< nullptr = one process
  /// Keep each worker's built diagram between runs (RunWorker); false parses and builds every
  /// run from scratch — the same results, slower (for tests and measurements).
  bool reuse_diagrams = true;
};

struct SweepOutcome {
  /// Rank 0: every run in index order. Other ranks: their own runs.
  std::vector<RunRecord> runs;
  std::string output;    ///< the sweep file (written by rank 0)
  std::string csv;       ///< the summary table
  std::string runs_dir;  ///< the folder of the run files ("" with write_runs false)
  int threads = 1;       ///< worker threads of this process
  int ranks = 1;
  double wall_time = 0.0;  ///< s
  /// This process's runs that reused a kept diagram / that parsed and built (RunWorker).
  std::size_t reused_runs = 0;
  std::size_t built_runs = 0;
  std::size_t count(RunStatus s) const;
  /// 0 all completed, 3 some failed or invalid, 130 interrupted (the same on every rank).
  int exit_status = 0;
};

/// Static round-robin share of `rank` among `ranks`: run i belongs to rank i mod ranks.
std::vector<std::size_t> runs_of_rank(std::size_t runs, int rank, int ranks);

/// Runs every combination of `plan` on `opt.threads` workers (and the ranks of `opt.comm`),
/// writes the run files, and on rank 0 the summary (HDF5 and CSV). @throws UserError when the
/// output cannot be created; run failures are records, not exceptions.
SweepOutcome run_sweep(const SweepPlan& plan, const SweepOptions& opt);

/// The sweep file `run` would write for this scenario: [log] file, else <scenario stem>.h5.
std::string default_sweep_output(const Scenario& sc);
/// OUT without its .h5/.hdf5 extension: the stem of the runs folder and of the CSV.
std::string output_stem(const std::string& out);

/// Writes the summary of `runs` (every run, index order) to `out` (HDF5; with an external link
/// /runs/<i> per run that has a file in `runs_dir`) and to `csv`. @throws Error.
void write_summary(const SweepPlan& plan, const std::vector<RunRecord>& runs,
                   const std::string& out, const std::string& csv, const std::string& runs_dir,
                   const std::map<std::string, MetaValue>& sweep_attributes);

/// The summary's columns, as written to CSV and /summary (index, status, parameters, metrics,
/// t_reached, steps, wall_time, message); exposed for tests and the CLI's table.
struct SummaryTable {
  struct Column {
    std::string name;
    std::string kind;  ///< "index", "status", "parameter", "metric", "statistic", "message"
    std::string unit;
    bool numeric = true;          ///< float64 / int64 column (else strings)
    bool integer = false;         ///< int64
    std::vector<double> numbers;  ///< numeric columns
    std::vector<std::int64_t> integers;
    std::vector<std::string> texts;  ///< string columns, and the display text of every cell
  };
  std::vector<Column> columns;
  std::size_t rows = 0;
};
SummaryTable summary_table(const SweepPlan& plan, const std::vector<RunRecord>& runs);

}  // namespace piezosim
