// Tuning a scenario through the sweep's reuse path; see tuning.hpp.
#include "framework/tune/tuning.hpp"

#include <cmath>
#include <limits>

#include "framework/sweep/byte_codec.hpp"
#include "framework/sweep/spec.hpp"  // exact_number_text
#include "framework/toml_reading.hpp"
#include "framework/tune/tune_ranks.hpp"

namespace piezosim {

namespace {

/// Each varied parameter set to its value of `x`, as a value; its text (for messages and the
/// run's records) the "block.param=value" of the shortest exact text, so an evaluation is
/// bit-identical to `piezosim run --set` with the printed value.
std::vector<ParameterSetting> settings_of(const TuneSpec& spec, const std::vector<double>& x) {
  std::vector<ParameterSetting> own;
  own.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    own.push_back(
        {spec.vary[i].name, ParamValue(x[i]), spec.vary[i].name + "=" + exact_number_text(x[i])});
  }
  return own;
}

/// Where each varied parameter goes on a kept diagram, resolved once for the whole tune.
std::vector<SettingTarget> targets_of(const TuneSpec& spec, const Scenario& base) {
  std::vector<SettingTarget> out;
  out.reserve(spec.vary.size());
  for (const TuneVariable& v : spec.vary) out.push_back(resolve_setting_target(base, v.name));
  return out;
}

/// The run's objective and constraints as the optimiser wants them.
Evaluation evaluation_of(const TuneSpec& spec, const RunRecord& rec) {
  Evaluation e;
  if (rec.status != RunStatus::kCompleted) {
    e.ok = false;
    e.status =
        std::string(status_name(rec.status)) + (rec.message.empty() ? "" : ": ") + rec.message;
    return e;
  }
  const MetricValue* f = find_metric(rec.metrics, spec.metric);
  if (f == nullptr) {
    e.ok = false;
    e.status = "failed: the run has no metric " + spec.metric;
    return e;
  }
  e.objective = f->value;
  for (const TuneConstraint& c : spec.constraints) {
    const MetricValue* m = find_metric(rec.metrics, c.metric);
    if (m == nullptr) {
      e.ok = false;
      e.status = "failed: the run has no metric " + c.metric;
      e.constraints.assign(spec.constraints.size(), std::numeric_limits<double>::infinity());
      return e;
    }
    e.constraints.push_back(c.value(m->value));
  }
  if (!std::isfinite(e.objective)) {
    e.ok = false;
    e.status = "failed: " + spec.metric + " is not finite";
  }
  return e;
}

std::string metric_names(const std::vector<MetricValue>& metrics) {
  std::vector<std::string> names;
  names.reserve(metrics.size());
  for (const auto& m : metrics) names.push_back(m.block + "." + m.name);
  return names.empty() ? std::string("(none: add a metrics block)") : internal::join(names);
}

}  // namespace

const MetricValue* find_metric(const std::vector<MetricValue>& metrics, const std::string& name) {
  for (const auto& m : metrics) {
    if (name.size() == m.block.size() + 1 + m.name.size() &&
        name.compare(0, m.block.size(), m.block) == 0 && name[m.block.size()] == '.' &&
        name.compare(m.block.size() + 1, std::string::npos, m.name) == 0) {
      return &m;
    }
  }
  return nullptr;
}

OptimizerProblem tune_problem(const SweepPlan& plan, const TuneSpec& spec,
                              std::vector<std::unique_ptr<RunWorker>>& workers,
                              const std::atomic<bool>* interrupt) {
  OptimizerProblem p;
  p.names.reserve(spec.vary.size());
  p.lower.reserve(spec.vary.size());
  p.upper.reserve(spec.vary.size());
  for (const TuneVariable& v : spec.vary) {
    p.names.push_back(v.name);
    p.lower.push_back(v.lower);
    p.upper.push_back(v.upper);
  }
  p.start = tune_start(spec, plan.base);
  p.maximize = spec.maximize;
  for (const TuneConstraint& c : spec.constraints) {
    p.constraint_names.push_back(c.text());
    p.constraint_scales.push_back(c.bound != 0.0 ? std::abs(c.bound) : 1.0);
  }
  p.evaluate = [&spec, &workers, interrupt, targets = targets_of(spec, plan.base)](
                   const std::vector<double>& x, int worker) {
    RunWorker& w = *workers.at(static_cast<std::size_t>(worker));
    return evaluation_of(spec, w.run_settings(0, settings_of(spec, x), targets, interrupt));
  };
  return p;
}

namespace {

/// Rank 0's outcome gets every rank's evaluations and run counts (tune_ranks.hpp).
void gather_ranks(SweepComm& comm, TuneOutcome& out, bool maximize) {
  ByteWriter w;
  w.raw(static_cast<std::uint64_t>(out.reused_runs));
  w.raw(static_cast<std::uint64_t>(out.built_runs));
  w.str(serialize_result(out.result));
  const std::vector<std::string> blobs = comm.gather(w.out);
  if (comm.rank() != 0) return;
  std::vector<OptimizerResult> parts;
  parts.reserve(blobs.size());
  out.reused_runs = 0;
  out.built_runs = 0;
  for (const std::string& blob : blobs) {
    ByteReader r{blob, "tune: a rank's result"};
    out.reused_runs += static_cast<std::size_t>(r.raw<std::uint64_t>());
    out.built_runs += static_cast<std::size_t>(r.raw<std::uint64_t>());
    parts.push_back(deserialize_result(r.str()));
    if (!r.done()) throw Error("tune: trailing bytes after a rank's result");
  }
  out.result = merge_results(parts, maximize);
}

}  // namespace

TuneOutcome run_tune(const SweepPlan& plan, const TuneSpec& spec, const TuneRunOptions& opt) {
  const bool ranked = opt.comm != nullptr && opt.comm->size() > 1;
  // Every rank runs as many threads as rank 0, so that the starts and their seeds, and with
  // them the result, depend only on (ranks, threads).
  const int threads = std::max(1, ranked ? opt.comm->broadcast(opt.threads) : opt.threads);
  std::vector<std::unique_ptr<RunWorker>> workers;
  workers.reserve(static_cast<std::size_t>(threads));
  for (int w = 0; w < threads; ++w) workers.push_back(std::make_unique<RunWorker>(plan));
  OptimizerProblem problem = tune_problem(plan, spec, workers, opt.interrupt);

  OptimizerOptions o;
  o.method = spec.method;
  o.max_evals = spec.max_evals;
  o.xtol_rel = spec.xtol;
  o.threads = threads;
  o.starts = opt.starts > 0 ? opt.starts : threads;
  o.first_start = opt.first_start + (ranked ? opt.comm->rank() * o.starts : 0);
  o.seed = opt.seed;
  o.interrupt = opt.interrupt;
  o.on_evaluation = opt.on_evaluation;
  check_problem(problem, o);

  TuneOutcome out;
  out.start_x = start_point(problem, 0, o.seed);
  out.start_run = workers[0]->run_settings(0, settings_of(spec, out.start_x),
                                           targets_of(spec, plan.base), opt.interrupt);
  if (out.start_run.status == RunStatus::kCompleted) {
    // A misspelt metric would make every evaluation fail: say so now, with the names there are.
    std::vector<std::string> wanted{spec.metric};
    for (const auto& c : spec.constraints) wanted.push_back(c.metric);
    for (const auto& name : wanted) {
      if (find_metric(out.start_run.metrics, name) == nullptr) {
        const SourceLocation where =
            spec.where.file.empty() ? SourceLocation{plan.path} : spec.where;
        throw UserError(where, "the scenario has no metric '" + name + "'",
                        "metrics of this scenario: " + metric_names(out.start_run.metrics));
      }
    }
  }
  const Evaluation e0 = evaluation_of(spec, out.start_run);
  out.start_objective = e0.ok ? e0.objective : std::numeric_limits<double>::infinity();
  out.start_constraints = e0.constraints;
  // Scale the objective by its start value, so that the tolerances and COBYLA's merit function
  // see numbers of order 1 whatever the metric's unit.
  if (e0.ok && std::isfinite(e0.objective) && e0.objective != 0.0) {
    problem.objective_scale = std::abs(e0.objective);
  }
  out.result = optimize(problem, o);
  for (const auto& w : workers) {
    out.reused_runs += w->reused_runs();
    out.built_runs += w->built_runs();
  }
  out.threads = threads;
  if (ranked) {
    out.ranks = opt.comm->size();
    gather_ranks(*opt.comm, out, spec.maximize);
  }
  return out;
}

}  // namespace piezosim
