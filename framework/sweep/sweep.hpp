// Parameter sweeps: the [sweep] table of a scenario (spec.hpp), its plan (plan.hpp), and running
// every combination on every core (and, through SweepComm, on several MPI ranks), writing through
// a SweepSink (sink.hpp). docs/sweeps.md is the user's view. This is the header the sweep's
// callers include; run_worker.hpp, record_bytes.hpp and draws.hpp are internal.
//
// Output (one sweep, OUT = `-o`, or the file `run` would write), by the sink:
//   OUT                    /scenario, /sweep (attributes), /summary/<column>, and
//                          /runs/<index> = an HDF5 external link to OUT-stem.runs/<index>.h5:/
//   OUT-stem.runs/<i>.h5   the run file, exactly as `piezosim run` writes it, plus attributes on
//                          its root group: sweep_index and every swept parameter's value
// and by the runner:
//   OUT-stem.csv           the summary table
//
// Threads: every worker thread parses, builds and simulates on its own, keeping its built
// diagram for its next runs when they differ only in block parameters (RunWorker); there is no
// shared mutable state (plugins are loaded by plan_sweep on the calling thread, so workers only
// read the registry and the plan). What the sink shares between threads (output's SweepFile:
// the HDF5 library) is the sink's to guard.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "framework/sweep/plan.hpp"
#include "framework/sweep/records.hpp"
#include "framework/sweep/sink.hpp"
#include "framework/sweep/spec.hpp"
#include "framework/sweep/summary.hpp"
#include "framework/sweep/sweep_comm.hpp"

namespace piezosim {

/// Where a sweep stands, for the caller's progress display (SweepOptions::progress).
struct SweepProgress {
  std::size_t completed = 0;  ///< this process's runs that completed
  std::size_t failed = 0;     ///< … that did not (failed, invalid, interrupted, not run)
  std::size_t total = 0;      ///< this process's runs
  int ranks = 1;
  bool finished = false;  ///< the last call: every run of this process is done
};

struct SweepOptions {
  std::string output;      ///< the sweep file; "" = what `run` would write
  int threads = 0;         ///< per process; 0 = std::thread::hardware_concurrency()
  bool write_runs = true;  ///< false (--metrics-only): no run files, only the summary
  /// Called on the calling thread about every 200 ms while the runs go, and once with
  /// `finished` set; empty = no progress reports.
  std::function<void(const SweepProgress&)> progress;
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
/// has `sink` write the run files and, on rank 0, the sweep file, and writes the CSV summary.
/// @throws UserError when the output cannot be created; run failures are records, not
/// exceptions.
SweepOutcome run_sweep(const SweepPlan& plan, const SweepOptions& opt, SweepSink& sink);

/// OUT without its .h5/.hdf5 extension: the stem of the runs folder and of the CSV.
std::string output_stem(const std::string& out);

}  // namespace piezosim
