// Tuning a scenario: the optimiser (optimizer.hpp) over a TuneSpec's parameters, every
// evaluation a run through the sweep's reuse path (RunWorker::run_overrides: the scenario is
// parsed once, each worker keeps its built diagram and re-creates only the tuned blocks).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/sweep/plan.hpp"
#include "framework/sweep/records.hpp"
#include "framework/sweep/run_worker.hpp"
#include "framework/sweep/sweep_comm.hpp"
#include "framework/tune/optimizer.hpp"
#include "framework/tune/tune_spec.hpp"

namespace piezosim {

struct TuneRunOptions {
  int threads = 1;      ///< worker threads, each with its own RunWorker
  int starts = 0;       ///< multi-start instances; 0 = threads
  int first_start = 0;  ///< the first instance's index (MPI ranks run different shares)
  std::uint64_t seed = 1;
  const std::atomic<bool>* interrupt = nullptr;
  /// Every evaluation of this process, serialised (OptimizerOptions::on_evaluation).
  std::function<void(const OptimizerRecord&)> on_evaluation;
  /// Set with more than one rank: every rank runs this with the same arguments; rank 0's
  /// threads count for all (broadcast), rank r runs the starts first_start + r·S … + S − 1
  /// (S = starts, or threads when 0), and rank 0's outcome holds every rank's evaluations and
  /// the best of them (tune_ranks.hpp). The other ranks' outcomes hold their own share.
  SweepComm* comm = nullptr;
};

struct TuneOutcome {
  std::vector<double> start_x;   ///< the scenario's values after --set, clipped into the bounds
  RunRecord start_run;           ///< the run of start_x (the metrics are checked on it)
  double start_objective = 0.0;  ///< the objective there (+inf when that run failed)
  std::vector<double> start_constraints;
  OptimizerResult result;
  std::size_t reused_runs =
      0;                       ///< evaluations on a kept diagram (RunWorker; rank 0: of every rank)
  std::size_t built_runs = 0;  ///< … that parsed and built (rank 0: of every rank)
  int ranks = 1;               ///< MPI ranks that ran a share of the starts
  int threads = 1;             ///< worker threads per rank
};

/// The metric "block.name" of `metrics`, or nullptr.
const MetricValue* find_metric(const std::vector<MetricValue>& metrics, const std::string& name);

/// The optimiser's problem for `spec` on `plan`; `workers` must hold opt.threads RunWorkers of
/// `plan` and outlive the problem. A run that does not complete, or lacks a metric, is a failed
/// point.
OptimizerProblem tune_problem(const SweepPlan& plan, const TuneSpec& spec,
                              std::vector<std::unique_ptr<RunWorker>>& workers,
                              const std::atomic<bool>* interrupt);

/// Runs the start point (checking that the objective's and the constraints' metrics exist:
/// UserError listing the run's metrics when not), then the optimiser. A failed run is an
/// infinite objective, never an exception. @throws UserError for a bad spec or method.
TuneOutcome run_tune(const SweepPlan& plan, const TuneSpec& spec, const TuneRunOptions& opt);

}  // namespace piezosim
