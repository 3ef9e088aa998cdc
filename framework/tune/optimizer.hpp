// The one optimiser layer of piezosim: a bounded, derivative-free minimisation (or
// maximisation) of a black-box function with inequality constraints, on NLopt (Debian's
// libnlopt, 2.7). `piezosim tune`, `identify …` fits and `identify pi`'s η search and joint η
// refinement all go through optimize(); nothing in piezosim writes its own optimiser.
// docs/tuning.md is the user's view of the methods.
//
// Methods (OptimizerOptions::method):
//   "local"   LN_SBPLX without constraints, LN_COBYLA with them;
//   "global"  GN_CRS2_LM without constraints, GN_ISRES with them, on 2/3 of the budget, then
//             "local" from its best point on the rest;
//   NAME      any derivative-free NLopt algorithm by its NLopt name ("LN_BOBYQA", "GN_ISRES",
//             "GN_DIRECT_L", "LN_NELDERMEAD", …); AUGLAG and MLSL get LN_SBPLX (LN_COBYLA with
//             constraints for AUGLAG) as their local method. Gradient methods (LD_*, GD_*) are
//             refused: the objective is a simulation, it has no gradient.
// Constraints go only to a method that takes them (LN_COBYLA, GN_ISRES, GN_ORIG_DIRECT(_L),
// AUGLAG); any other is refused with a UserError naming those.
//
// Failed points. An evaluation that throws, or returns a non-finite objective or constraint, is
// a failed point: the history records it as it was (+inf objective), and NLopt sees
//   - +inf for the methods that only compare values (Sbplx, Nelder–Mead, CRS2, ISRES, ESCH,
//     DIRECT, MLSL, StoGO), which treat it as "worse than anything";
//   - a finite penalty for the model-building methods (BOBYQA, NEWUOA, COBYLA, PRAXIS, AUGLAG),
//     whose interpolation would turn an inf into NaN and stop: 10·(1 + the largest |finite
//     value| seen so far) for the objective, and the same for each failed constraint (violated).
//
// Parallel multi-start. NLopt calls the objective serially, so the parallelism is over
// independent instances: `starts` instances (default: one per thread) each run the method from
// their own start point with their own random seed, on `threads` threads, and the best feasible
// point of all of them wins. Start 0 is problem.start; start k > 0 is a point drawn uniformly in
// the box (xoshiro256** seeded from seed and k, so a start is the same on any thread or rank).
// `first_start` lets several processes (MPI ranks) each run a different share of the starts.
// max_evals is per start: T threads do T·max_evals evaluations in about the wall time of one.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace piezosim {

/// What one evaluation of the problem gives: the objective and every constraint c_i(x) (feasible
/// when c_i(x) <= 0), and the run's status in words ("completed", "failed: …").
struct Evaluation {
  double objective = std::numeric_limits<double>::infinity();
  std::vector<double> constraints;  ///< one per OptimizerProblem::constraint_names
  std::string status = "completed";
  bool ok = true;  ///< false: a failed point (its objective is +inf whatever is written)
};

/// A bounded problem: minimise (or maximise) objective(x) over lower <= x <= upper subject to
/// c_i(x) <= 0.
struct OptimizerProblem {
  std::vector<std::string> names;  ///< one per variable, for messages and the history
  std::vector<double> lower;
  std::vector<double> upper;
  std::vector<double> start;  ///< clipped into [lower, upper] by optimize()
  std::vector<std::string> constraint_names;
  bool maximize = false;
  /// NLopt sees objective / objective_scale and c_i / constraint_scales[i] (empty: 1), so that
  /// a metric of 1e-8 m and a constraint of order 1 weigh alike in COBYLA's merit function; the
  /// history and the result keep the values as evaluate() gave them. Each > 0.
  double objective_scale = 1.0;
  std::vector<double> constraint_scales;
  /// Evaluates x. `worker` (0 … threads−1) says which thread calls: calls with different
  /// workers may run at the same time, calls with the same worker never do, so a caller keeps
  /// one simulation context per worker. May throw (a failed point); must not keep x.
  std::function<Evaluation(const std::vector<double>& x, int worker)> evaluate;
};

/// One evaluation as the history keeps it.
struct OptimizerRecord {
  int start = 0;  ///< the instance (multi-start index) that asked for it
  std::vector<double> x;
  double objective = std::numeric_limits<double>::infinity();  ///< as the problem gives it
  std::vector<double> constraints;
  std::string status;
  bool feasible = false;   ///< ok and every constraint <= constraint_tolerance
  double wall_time = 0.0;  ///< s, of this evaluation
  double elapsed = 0.0;    ///< s since optimize() began, at its end
};

struct OptimizerOptions {
  std::string method = "local";  ///< "local", "global" or an NLopt algorithm name
  int max_evals = 200;           ///< per start (> 0)
  double xtol_rel = 1e-4;        ///< relative step tolerance on x (0 = none)
  double constraint_tolerance = 0.0;
  int threads = 1;  ///< worker threads (>= 1)
  int starts = 0;   ///< instances; 0 = threads
  int first_start = 0;
  std::uint64_t seed = 1;
  const std::atomic<bool>* interrupt = nullptr;  ///< set: every instance stops, best so far kept
  /// Called for every evaluation, serialised (never two at once), on the evaluating thread.
  std::function<void(const OptimizerRecord&)> on_evaluation;
};

/// What one instance ended with.
struct StartOutcome {
  int start = 0;
  std::string algorithm;    ///< NLopt's name(s), "GN_CRS2_LM + LN_SBPLX" for global
  std::string return_code;  ///< NLopt's result as text ("XTOL_REACHED", "MAXEVAL_REACHED", …)
  int evaluations = 0;
};

struct OptimizerResult {
  /// The best point: the lowest (highest for maximize) objective among feasible evaluations; when
  /// none was feasible, the least violated one (feasible false).
  std::vector<double> best_x;
  double best_objective = std::numeric_limits<double>::infinity();
  std::vector<double> best_constraints;
  bool found = false;     ///< at least one evaluation succeeded
  bool feasible = false;  ///< best_x satisfies every constraint
  int evaluations = 0;
  bool interrupted = false;
  std::string return_code;  ///< the best point's instance's NLopt result
  std::vector<StartOutcome> starts;
  std::vector<OptimizerRecord> history;  ///< every evaluation in the order they finished
};

/// Checks the problem and the method (sizes, finite bounds with lower < upper, the method's
/// name, constraints only with a method that takes them). @throws UserError.
void check_problem(const OptimizerProblem& problem, const OptimizerOptions& options);

/// Runs the method (see the top of this file). Never throws for a failed evaluation.
/// @throws UserError from check_problem.
OptimizerResult optimize(const OptimizerProblem& problem, const OptimizerOptions& options);

/// The start point of instance `k`: problem.start clipped into the box for k = 0, else a
/// uniform point of the box from (seed, k).
std::vector<double> start_point(const OptimizerProblem& problem, int k, std::uint64_t seed);

/// True when `a` is a better record than `b` (feasible beats infeasible; then the objective in
/// the problem's sense; among infeasible ones the smaller total violation).
bool better_record(const OptimizerRecord& a, const OptimizerRecord& b, bool maximize);

}  // namespace piezosim
