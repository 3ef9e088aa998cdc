// The optimiser layer on NLopt's C API; see optimizer.hpp.
#include "framework/tune/optimizer.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "framework/error.hpp"
#include "framework/random.hpp"

namespace piezosim {

namespace {

using Clock = std::chrono::steady_clock;

const char* const kConstrainedMethods =
    "LN_COBYLA, GN_ISRES, GN_ORIG_DIRECT, GN_ORIG_DIRECT_L, AUGLAG (or 'local' = LN_COBYLA and "
    "'global' = GN_ISRES, which pick them)";

/// The algorithms that only compare objective values, so +inf is "worse than anything" to them.
bool compares_only(nlopt_algorithm a) {
  switch (a) {
    case NLOPT_LN_SBPLX:
    case NLOPT_LN_NELDERMEAD:
    case NLOPT_GN_CRS2_LM:
    case NLOPT_GN_ISRES:
    case NLOPT_GN_ESCH:
    case NLOPT_GN_DIRECT:
    case NLOPT_GN_DIRECT_L:
    case NLOPT_GN_DIRECT_L_RAND:
    case NLOPT_GN_DIRECT_NOSCAL:
    case NLOPT_GN_DIRECT_L_NOSCAL:
    case NLOPT_GN_DIRECT_L_RAND_NOSCAL:
    case NLOPT_GN_ORIG_DIRECT:
    case NLOPT_GN_ORIG_DIRECT_L:
    case NLOPT_GN_MLSL:
    case NLOPT_GN_MLSL_LDS:
    case NLOPT_G_MLSL:
    case NLOPT_G_MLSL_LDS:
      return true;
    default:
      return false;
  }
}

bool needs_local(nlopt_algorithm a) {
  return a == NLOPT_AUGLAG || a == NLOPT_AUGLAG_EQ || a == NLOPT_G_MLSL || a == NLOPT_G_MLSL_LDS ||
         a == NLOPT_GN_MLSL || a == NLOPT_GN_MLSL_LDS;
}

bool uses_gradient(nlopt_algorithm a) {
  const std::string name = nlopt_algorithm_to_string(a);
  // LD_*, GD_*; and the MLSL/AUGLAG wrappers are derivative-free only with a derivative-free
  // local method (needs_local gives them LN_ ones).
  return name.rfind("LD_", 0) == 0 || name.rfind("GD_", 0) == 0;
}

/// The NLopt algorithm of `name` (without NLopt's "NLOPT_" prefix), or −1.
int algorithm_of(const std::string& name) {
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    if (name == nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a))) return a;
  }
  return -1;
}

/// The plan of one instance: one or two NLopt runs.
struct Phase {
  nlopt_algorithm algorithm;
  double budget_share;  ///< of max_evals; the last phase gets what is left
};

std::vector<Phase> phases_of(const std::string& method, bool constrained) {
  const nlopt_algorithm local = constrained ? NLOPT_LN_COBYLA : NLOPT_LN_SBPLX;
  if (method == "local") return {{local, 1.0}};
  if (method == "global") {
    // Two thirds of the budget to explore, one third to polish the best point found.
    return {{constrained ? NLOPT_GN_ISRES : NLOPT_GN_CRS2_LM, 2.0 / 3.0}, {local, 1.0}};
  }
  return {{static_cast<nlopt_algorithm>(algorithm_of(method)), 1.0}};
}

/// Everything the instances share, under its mutex.
struct Shared {
  Shared(const OptimizerProblem& p, const OptimizerOptions& o)
      : problem(p), options(o), began(Clock::now()) {}
  const OptimizerProblem& problem;
  const OptimizerOptions& options;
  Clock::time_point began;
  std::mutex mutex;
  OptimizerResult result;
  /// Each finished instance's best, merged in start order at the end (so that the winner does
  /// not depend on which thread finished first).
  std::vector<OptimizerRecord> bests;
};

/// One instance (multi-start index) running on one worker thread.
struct Instance {
  Instance(Shared& s, int k, int w) : shared(s), start(k), worker(w) {}
  Shared& shared;
  int start;
  int worker;
  nlopt_opt opt = nullptr;
  bool penalize = false;  ///< the running algorithm wants finite values (see optimizer.hpp)
  double largest_finite = 0.0;
  std::vector<double> last_x;  ///< the point of the last evaluation, for the constraints' call
  OptimizerRecord last;
  bool have_last = false;
  bool have_best = false;
  OptimizerRecord best;  ///< this instance's best, where the local phase of 'global' starts
  int evaluations = 0;

  const OptimizerRecord& evaluate(const double* x, unsigned n);
  double penalty() const { return 10.0 * (1.0 + largest_finite); }
};

const OptimizerRecord& Instance::evaluate(const double* x, unsigned n) {
  const OptimizerProblem& p = shared.problem;
  const OptimizerOptions& o = shared.options;
  if (have_last && std::equal(last_x.begin(), last_x.end(), x, x + n)) return last;
  last_x.assign(x, x + n);
  have_last = true;
  OptimizerRecord rec;
  rec.start = start;
  rec.x = last_x;
  const auto t0 = Clock::now();
  Evaluation e;
  try {
    e = p.evaluate(rec.x, worker);
  } catch (const std::exception& ex) {
    e.ok = false;
    e.status = std::string("failed: ") + ex.what();
  } catch (...) {
    e.ok = false;
    e.status = "failed";
  }
  const auto t1 = Clock::now();
  rec.wall_time = std::chrono::duration<double>(t1 - t0).count();
  rec.elapsed = std::chrono::duration<double>(t1 - shared.began).count();
  rec.status = e.status;
  const std::size_t m = p.constraint_names.size();
  const bool sizes_ok = e.constraints.size() == m;
  bool ok = e.ok && sizes_ok && std::isfinite(e.objective);
  for (std::size_t i = 0; ok && i < m; ++i) ok = std::isfinite(e.constraints[i]);
  if (e.ok && !ok) {
    rec.status = sizes_ok ? "failed: non-finite objective or constraint"
                          : "failed: the evaluation gave " + std::to_string(e.constraints.size()) +
                                " constraint values for " + std::to_string(m) + " constraints";
  }
  rec.objective = ok ? e.objective : std::numeric_limits<double>::infinity();
  rec.constraints =
      sizes_ok ? e.constraints : std::vector<double>(m, std::numeric_limits<double>::infinity());
  rec.feasible = ok;
  for (std::size_t i = 0; ok && i < m; ++i) {
    const double scale = p.constraint_scales.empty() ? 1.0 : p.constraint_scales[i];
    largest_finite = std::max(largest_finite, std::abs(rec.constraints[i] / scale));
    rec.feasible = rec.feasible && rec.constraints[i] <= o.constraint_tolerance;
  }
  if (ok) largest_finite = std::max(largest_finite, std::abs(rec.objective / p.objective_scale));
  ++evaluations;
  if (!have_best || better_record(rec, best, p.maximize)) {
    best = rec;
    have_best = true;
  }
  {
    const std::lock_guard<std::mutex> lock(shared.mutex);
    ++shared.result.evaluations;
    shared.result.history.push_back(rec);
    if (o.on_evaluation) o.on_evaluation(rec);
  }
  last = std::move(rec);
  return last;
}

bool interrupted(const OptimizerOptions& o) {
  return o.interrupt != nullptr && o.interrupt->load();
}

double objective_callback(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto& in = *static_cast<Instance*>(data);
  if (interrupted(in.shared.options)) {
    nlopt_force_stop(in.opt);
    return std::numeric_limits<double>::infinity();
  }
  const OptimizerRecord& r = in.evaluate(x, n);
  if (!std::isfinite(r.objective)) {
    return in.penalize ? in.penalty() : std::numeric_limits<double>::infinity();
  }
  const OptimizerProblem& p = in.shared.problem;
  const double f = r.objective / p.objective_scale;
  return p.maximize ? -f : f;
}

void constraints_callback(unsigned m, double* result, unsigned n, const double* x, double* /*grad*/,
                          void* data) {
  auto& in = *static_cast<Instance*>(data);
  if (interrupted(in.shared.options)) {
    nlopt_force_stop(in.opt);
    std::fill(result, result + m, std::numeric_limits<double>::infinity());
    return;
  }
  const OptimizerRecord& r = in.evaluate(x, n);
  for (unsigned i = 0; i < m; ++i) {
    const auto& scales = in.shared.problem.constraint_scales;
    const double c = r.constraints[i] / (scales.empty() ? 1.0 : scales[i]);
    result[i] = std::isfinite(c) ? c : (in.penalize ? in.penalty() : c);
  }
}

/// One NLopt run of `in` from `x` (updated to NLopt's final point) with at most `budget`
/// evaluations; returns NLopt's result.
nlopt_result run_phase(Instance& in, nlopt_algorithm algorithm, int budget,
                       std::vector<double>& x) {
  const OptimizerProblem& p = in.shared.problem;
  const OptimizerOptions& o = in.shared.options;
  const auto n = static_cast<unsigned>(p.names.size());
  const std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> opt(nlopt_create(algorithm, n),
                                                                   &nlopt_destroy);
  if (opt == nullptr) return NLOPT_OUT_OF_MEMORY;
  in.opt = opt.get();
  in.penalize = !compares_only(algorithm);
  nlopt_set_lower_bounds(opt.get(), p.lower.data());
  nlopt_set_upper_bounds(opt.get(), p.upper.data());
  nlopt_set_min_objective(opt.get(), objective_callback, &in);
  const auto m = static_cast<unsigned>(p.constraint_names.size());
  if (m > 0) {
    const std::vector<double> tol(m, o.constraint_tolerance);
    nlopt_add_inequality_mconstraint(opt.get(), m, constraints_callback, &in, tol.data());
  }
  nlopt_set_maxeval(opt.get(), budget);
  if (o.xtol_rel > 0.0) nlopt_set_xtol_rel(opt.get(), o.xtol_rel);
  // A first step of a tenth of each range: the box is the user's statement of scale.
  std::vector<double> step(n);
  for (unsigned i = 0; i < n; ++i) step[i] = 0.1 * (p.upper[i] - p.lower[i]);
  nlopt_set_initial_step(opt.get(), step.data());
  std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> local(nullptr, &nlopt_destroy);
  if (needs_local(algorithm)) {
    const bool auglag = algorithm == NLOPT_AUGLAG || algorithm == NLOPT_AUGLAG_EQ;
    local.reset(nlopt_create(auglag && m > 0 ? NLOPT_LN_COBYLA : NLOPT_LN_SBPLX, n));
    if (local == nullptr) return NLOPT_OUT_OF_MEMORY;
    if (o.xtol_rel > 0.0) nlopt_set_xtol_rel(local.get(), o.xtol_rel);
    nlopt_set_initial_step(local.get(), step.data());
    nlopt_set_local_optimizer(opt.get(), local.get());
    in.penalize = true;  // the local method sees the same values
  }
  double f = 0.0;
  const nlopt_result r = nlopt_optimize(opt.get(), x.data(), &f);
  in.opt = nullptr;
  return r;
}

void run_instance(Shared& shared, int start, int worker) {
  const OptimizerProblem& p = shared.problem;
  const OptimizerOptions& o = shared.options;
  Instance in(shared, start, worker);
  // NLopt's generator is thread-local: seed it per instance, so that instance k draws the same
  // numbers on whichever thread or rank it runs.
  nlopt_srand(random::splitmix64_mix(o.seed + static_cast<std::uint64_t>(start)));
  std::vector<double> x = start_point(p, start, o.seed);
  StartOutcome out;
  out.start = start;
  nlopt_result r = NLOPT_SUCCESS;
  const auto phases = phases_of(o.method, !p.constraint_names.empty());
  for (std::size_t k = 0; k < phases.size(); ++k) {
    const bool last = k + 1 == phases.size();
    const int budget =
        last ? o.max_evals - in.evaluations
             : std::max(1, static_cast<int>(std::lround(phases[k].budget_share * o.max_evals)));
    if (k > 0) out.algorithm += " + ";
    out.algorithm += nlopt_algorithm_to_string(phases[k].algorithm);
    if (budget <= 0 || interrupted(o)) break;
    if (k > 0 && in.have_best) x = in.best.x;  // polish the best point of the global phase
    r = run_phase(in, phases[k].algorithm, budget, x);
    if (r == NLOPT_FORCED_STOP) break;
  }
  out.return_code = interrupted(o) ? "FORCED_STOP" : nlopt_result_to_string(r);
  out.evaluations = in.evaluations;
  const std::lock_guard<std::mutex> lock(shared.mutex);
  shared.result.starts.push_back(out);
  if (in.have_best) shared.bests.push_back(std::move(in.best));
}

}  // namespace

bool better_record(const OptimizerRecord& a, const OptimizerRecord& b, bool maximize) {
  if (a.feasible != b.feasible) return a.feasible;
  const bool a_ok = std::isfinite(a.objective);
  const bool b_ok = std::isfinite(b.objective);
  if (a_ok != b_ok) return a_ok;
  if (!a.feasible && a_ok) {
    double va = 0.0;
    double vb = 0.0;
    for (const double c : a.constraints) va += std::max(0.0, c);
    for (const double c : b.constraints) vb += std::max(0.0, c);
    if (va != vb) return va < vb;
  }
  return maximize ? a.objective > b.objective : a.objective < b.objective;
}

std::vector<double> start_point(const OptimizerProblem& p, int k, std::uint64_t seed) {
  const std::size_t n = p.lower.size();
  std::vector<double> x(n);
  if (k == 0) {
    for (std::size_t i = 0; i < n; ++i) {
      const double s = i < p.start.size() ? p.start[i] : 0.5 * (p.lower[i] + p.upper[i]);
      x[i] = std::clamp(s, p.lower[i], p.upper[i]);
    }
    return x;
  }
  random::Xoshiro256StarStar g(random::splitmix64_mix(seed) ^ static_cast<std::uint64_t>(k));
  for (std::size_t i = 0; i < n; ++i) x[i] = p.lower[i] + g.uniform() * (p.upper[i] - p.lower[i]);
  return x;
}

void check_problem(const OptimizerProblem& p, const OptimizerOptions& o) {
  const SourceLocation none;
  const std::size_t n = p.names.size();
  if (n == 0) throw UserError(none, "nothing to optimise", "name at least one variable");
  if (p.lower.size() != n || p.upper.size() != n || (!p.start.empty() && p.start.size() != n)) {
    throw UserError(none, "the optimiser's problem has " + std::to_string(n) + " names but " +
                              std::to_string(p.lower.size()) + " lower and " +
                              std::to_string(p.upper.size()) + " upper bounds");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(p.lower[i]) || !std::isfinite(p.upper[i]) || !(p.lower[i] < p.upper[i])) {
      throw UserError(none, "the bounds of '" + p.names[i] + "' are not a finite range LO < HI",
                      "write --vary " + p.names[i] + "=LO:HI with finite LO < HI");
    }
  }
  if (!p.evaluate) throw UserError(none, "the optimiser's problem has no evaluation function");
  bool scales_ok =
      p.objective_scale > 0.0 && std::isfinite(p.objective_scale) &&
      (p.constraint_scales.empty() || p.constraint_scales.size() == p.constraint_names.size());
  for (const double s : p.constraint_scales) scales_ok = scales_ok && s > 0.0 && std::isfinite(s);
  if (!scales_ok) {
    throw UserError(none, "the optimiser's scales must be finite and > 0, one per constraint");
  }
  if (o.max_evals <= 0) {
    throw UserError(
        none, "the evaluation budget must be positive (it is " + std::to_string(o.max_evals) + ")");
  }
  if (!(o.xtol_rel >= 0.0) || !std::isfinite(o.xtol_rel)) {
    throw UserError(none, "the relative x tolerance must be a finite number >= 0");
  }
  if (o.threads < 1 || o.starts < 0 || o.first_start < 0) {
    throw UserError(none, "the optimiser needs at least one thread and a start count >= 0");
  }
  if (o.method == "local" || o.method == "global") return;
  const int a = algorithm_of(o.method);
  if (a < 0) {
    throw UserError(none, "unknown optimisation method '" + o.method + "'",
                    "use local, global or an NLopt algorithm name such as LN_BOBYQA, LN_SBPLX, "
                    "LN_COBYLA, GN_DIRECT_L, GN_CRS2_LM, GN_ISRES");
  }
  const auto alg = static_cast<nlopt_algorithm>(a);
  if (uses_gradient(alg)) {
    throw UserError(none, "the method " + o.method + " needs gradients, which a simulation has not",
                    "use a derivative-free one (LN_* or GN_*), local or global");
  }
  if (alg == NLOPT_AUGLAG_EQ || alg == NLOPT_LD_AUGLAG_EQ || alg == NLOPT_LN_AUGLAG_EQ ||
      alg == NLOPT_GN_AGS) {
    throw UserError(none, "the method " + o.method + " is not supported by piezosim's optimiser",
                    "use local, global or another NLopt algorithm");
  }
  if (!p.constraint_names.empty()) {
    // Ask NLopt itself: it refuses a constraint its algorithm cannot take.
    const std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> probe(
        nlopt_create(alg, static_cast<unsigned>(n)), &nlopt_destroy);
    const double tol = 0.0;
    const auto c = [](unsigned, const double*, double*, void*) { return 0.0; };
    if (probe == nullptr ||
        nlopt_add_inequality_constraint(probe.get(), c, nullptr, tol) != NLOPT_SUCCESS) {
      throw UserError(none, "the method " + o.method + " does not take constraints",
                      std::string("use one that does: ") + kConstrainedMethods);
    }
  }
}

OptimizerResult optimize(const OptimizerProblem& problem, const OptimizerOptions& options) {
  check_problem(problem, options);
  Shared shared(problem, options);
  const int starts = options.starts > 0 ? options.starts : options.threads;
  const int threads = std::min(options.threads, starts);
  std::atomic<int> next{0};
  const auto work = [&](int worker) {
    for (int k = next++; k < starts; k = next++) {
      if (interrupted(options)) break;
      run_instance(shared, options.first_start + k, worker);
    }
  };
  if (threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads));
    for (int w = 0; w < threads; ++w) pool.emplace_back(work, w);
    for (auto& t : pool) t.join();
  }
  OptimizerResult& r = shared.result;
  std::sort(r.starts.begin(), r.starts.end(),
            [](const StartOutcome& a, const StartOutcome& b) { return a.start < b.start; });
  std::sort(shared.bests.begin(), shared.bests.end(),
            [](const OptimizerRecord& a, const OptimizerRecord& b) { return a.start < b.start; });
  r.interrupted = interrupted(options);
  const OptimizerRecord* best = nullptr;
  for (const auto& b : shared.bests) {
    if (best == nullptr || better_record(b, *best, problem.maximize)) best = &b;
  }
  if (best != nullptr) {
    r.best_x = best->x;
    r.best_objective = best->objective;
    r.best_constraints = best->constraints;
    r.found = std::isfinite(best->objective);
    r.feasible = best->feasible;
    for (const auto& s : r.starts) {
      if (s.start == best->start) r.return_code = s.return_code;
    }
  }
  return std::move(r);
}

}  // namespace piezosim
