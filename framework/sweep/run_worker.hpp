// Internal to framework/sweep/ and framework/tune/ (and their tests and benchmarks): one worker
// thread's runs, with diagram reuse.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "framework/scenario.hpp"
#include "framework/sweep/plan.hpp"
#include "framework/sweep/records.hpp"
#include "framework/sweep/sink.hpp"

namespace piezosim {

/// Where one of a run's own values goes on a kept diagram, resolved once per plan (or per
/// tuned variable), not per run.
struct SettingTarget {
  int block = -1;   ///< the plan's block whose declared parameter it sets; −1: anything else
  std::string key;  ///< that parameter's name
};
/// The target of `path` ("block.param", "x_axis.pid.kp", "solver.rtol") in `base`.
SettingTarget resolve_setting_target(const Scenario& base, const std::string& path);

/// Runs combinations of `plan`, one at a time (one worker per thread): the combination as a
/// scenario, built, Simulator::run, and — when `file` is not empty — logged by the sink to
/// `file` (SweepSink::log_run). Never throws: every failure becomes the record's status and
/// message.
///
/// Diagram reuse. Parsing the scenario and building the diagram cost as much as a short run, so
/// a worker keeps the scenario and diagram of its last run. A run whose own overrides all name
/// parameters of blocks re-creates only those blocks (and any an earlier run changed), through
/// apply_parameter_value and Diagram::replace_block — the loader's readers and make_block,
/// so values are checked as parse_scenario and Diagram::build check them — and makes a new
/// Simulator (cheap: no parsing, no graph). It parses and builds from scratch when
///   - a value names anything else (simulation.t_end, a solver or log key): structure, a fresh
///     parse with the values put into the scenario's table (parse_scenario's settings);
///   - a re-created block does not declare the same ports, widths, sample time, state size, …
///     (Diagram::replace_block says no); that build is then kept for the next runs;
///   - re-creating fails: the full path then reports the run (kInvalid, parse_scenario's or
///     build's own message, file:line:col), and the next run starts from a fresh build.
/// Every block is initialised at the start of every run and the signal buffer zeroed
/// (Simulator::run), so a run starts as it would on a fresh build: the results are the same, bit
/// for bit, as with `reuse` false (tests/framework/sweep/sweep_reuse_test.cpp).
class RunWorker {
 public:
  /// `reuse` false: parse and build every run from scratch. `sink` writes the run files (a run
  /// with a file and no sink fails).
  explicit RunWorker(const SweepPlan& plan, bool reuse = true, SweepSink* sink = nullptr);
  ~RunWorker();
  RunWorker(const RunWorker&) = delete;
  RunWorker& operator=(const RunWorker&) = delete;

  RunRecord run_one(std::size_t index, const std::string& file,
                    const std::atomic<bool>* interrupt = nullptr);

  /// Runs the plan's scenario with `own` ("block.param=value", applied after the plan's --set)
  /// in place of a combination of its [sweep]: a point the caller chooses (the optimiser's,
  /// framework/tune/). Metrics only, no run file; the same reuse and the same never-throws
  /// contract as run_one (record index `index`).
  RunRecord run_overrides(std::size_t index, const std::vector<std::string>& own,
                          const std::atomic<bool>* interrupt = nullptr);
  /// run_overrides with values, not text: `own` set after the plan's --set, `targets[j]` the
  /// resolved target of own[j] (resolve_setting_target, once for all the caller's runs).
  RunRecord run_settings(std::size_t index, const std::vector<ParameterSetting>& own,
                         const std::vector<SettingTarget>& targets,
                         const std::atomic<bool>* interrupt = nullptr);

  /// Runs that used the kept diagram, and runs that parsed and built (tests, benchmarks).
  std::size_t reused_runs() const { return reused_; }
  std::size_t built_runs() const { return built_; }

 private:
  struct Kept;
  /// Prepares a run on the kept diagram: `own` its values, `overrides` the plan's --set and
  /// then the text of `own`, `targets` where each of `own` goes. False when it needs a full
  /// build.
  bool reuse_kept(const std::vector<ParameterSetting>& own,
                  const std::vector<std::string>& overrides,
                  const std::vector<SettingTarget>& targets);
  RunRecord run(std::size_t index, const std::vector<ParameterSetting>& own,
                const std::vector<SettingTarget>& targets, const std::string& file,
                const std::atomic<bool>* interrupt);

  const SweepPlan& plan_;
  std::vector<SettingTarget> sweep_targets_;  ///< of plan_.spec.parameters, resolved once
  /// plan_.sets, their values parsed once: what a fresh build sets before a run's own values.
  std::vector<ParameterSetting> sets_;
  bool reuse_;
  SweepSink* sink_;
  std::unique_ptr<Kept> kept_;          ///< the last run's scenario and diagram
  std::unique_ptr<ScenarioText> text_;  ///< for text_as_run, made when first needed
  std::size_t reused_ = 0;
  std::size_t built_ = 0;
};

}  // namespace piezosim
