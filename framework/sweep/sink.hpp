// SweepSink: where a sweep writes its files. The runner (run_sweep) decides what is written and
// when; the sink decides how. The command line composes the runner with output/'s SweepFile
// (HDF5: output/sweep_file.hpp); a test composes it with a recording sink, which is how the
// runner is shown to need no HDF5 (tests/framework/sweep/sweep_sink_test.cpp).
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "framework/engine.hpp"  // Simulator, RunResult, MetaValue
#include "framework/sweep/plan.hpp"
#include "framework/sweep/records.hpp"
#include "framework/sweep/summary.hpp"

namespace piezosim {

/// One run's file, as the runner asks the sink for it.
struct SweepRunFile {
  std::string path;                 ///< OUT-stem.runs/<index>.h5
  std::size_t index = 0;            ///< the run's index in the sweep
  const SweepSpec* spec = nullptr;  ///< its swept values are spec->values[index]
  bool created = false;             ///< set by the sink once the file exists
};

/// What the sweep file's summary holds.
struct SweepSummary {
  const SweepPlan& plan;
  const SummaryTable& table;
  const std::vector<RunRecord>& runs;  ///< every run, in index order
  const std::string& output;           ///< the sweep file
  const std::string& runs_dir;         ///< the run files' folder ("" when there are none)
  const std::map<std::string, MetaValue>& attributes;  ///< the sweep's own attributes
};

class SweepSink {
 public:
  virtual ~SweepSink() = default;

  /// Rank 0, before any run: creates the sweep file `output` as a placeholder that says the
  /// sweep is running, so that an output that cannot be written fails before hours of
  /// computing. @throws Error.
  virtual void create(const std::string& output) = 0;
  /// On the calling thread, before the worker threads start: initialise what they will share.
  virtual void before_threads() {}
  /// Runs `sim` (built from `sc`) logged to `file.path`, written like `piezosim run` writes its
  /// file, plus what marks it as run `file.index` of the sweep. `ran` gets the result as soon as
  /// the simulation returns, before the file is closed. Worker threads call this at the same
  /// time. @throws Error when the file cannot be written (file.created says whether it exists).
  virtual void log_run(SweepRunFile& file, const Scenario& sc, Simulator& sim,
                       const std::atomic<bool>* interrupt,
                       const std::function<void(const RunResult&)>& ran) = 0;
  /// Rank 0, after every run: the sweep file with its summary (replacing the placeholder).
  /// @throws Error.
  virtual void write_summary(const SweepSummary& summary) = 0;
};

}  // namespace piezosim
