// scenarios/tune_pid.toml (`piezosim tune`, framework/tune/): the quickstart loop's PID gains
// tuned under the 5 % maximum-error constraint with sensor noise beat the quickstart's gains, and
// a dense grid over the same box (the sweep's RunWorker) finds no feasible point more than 1 %
// better than the tuned one. The command itself: its output lines, its file, its errors.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "framework/sweep/plan.hpp"
#include "framework/sweep/run_worker.hpp"
#include "framework/tune/tuning.hpp"
#include "support/cli.hpp"
#include "support/h5_read.hpp"

namespace {

using namespace piezosim;
using namespace piezosim::testing;

double metric_of(const RunRecord& r, const std::string& name) {
  const MetricValue* m = find_metric(r.metrics, name);
  return m != nullptr ? m->value : std::numeric_limits<double>::quiet_NaN();
}

TEST_CASE("tune_pid: the tuned gains beat the quickstart's and a dense grid of the box") {
  const std::string path = source_path("scenarios/tune_pid.toml");
  const std::string text = read_text(path);
  const SweepPlan plan = plan_points(text, path);
  TuneSpec spec = parse_tune(text, path);
  check_tune(spec, plan.base);
  REQUIRE(spec.vary.size() == 3);
  const TuneOutcome out = run_tune(plan, spec, TuneRunOptions{});
  const OptimizerResult& r = out.result;
  REQUIRE(r.feasible);
  // The start is the quickstart's gains (kp 2e5, ki 5e8, kd 20): 25.7 % maximum error.
  CHECK(out.start_x == std::vector<double>{2.0e5, 5.0e8, 20.0});
  CHECK(out.start_constraints[0] > 0.0);
  CHECK(r.best_constraints[0] <= 0.0);
  const double factor = out.start_objective / r.best_objective;
  MESSAGE("tune_pid: quickstart RMS " << out.start_objective << " m, tuned " << r.best_objective
                                      << " m (factor " << factor << ") in " << r.evaluations
                                      << " evaluations");
  CHECK(factor > 1.0);

  // The dense grid: 12 values per gain over the same box, the same scenario (noise and all).
  std::string grid = text.substr(0, text.find("\n[tune]\n") + 1);
  grid +=
      "[sweep]\n"
      "\"pid.kp\" = { linspace = [2e4, 5e6, 12] }\n"
      "\"pid.ki\" = { linspace = [1e7, 5e10, 12] }\n"
      "\"pid.kd\" = { linspace = [0.0, 1000.0, 12] }\n";
  const SweepPlan sweep = plan_sweep(grid, path);
  RunWorker worker(sweep);
  double best_grid = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const RunRecord rec = worker.run_one(i, "");
    if (rec.status != RunStatus::kCompleted) continue;
    if (!(metric_of(rec, "err.max_error_percent") <= 5.0)) continue;
    best_grid = std::min(best_grid, metric_of(rec, "err.rms_error"));
  }
  MESSAGE("tune_pid: best feasible point of the 12^3 grid " << best_grid << " m");
  CHECK(best_grid >= 0.99 * r.best_objective);
}

TEST_CASE("tune_pid: piezosim tune prints the best point and writes the history") {
  const TempDir dir;
  const std::string out = dir.file("t.h5");
  const CliResult r = run_cli("tune " + source_path("scenarios/tune_pid.toml") +
                              " --max-evals 40 --method local --quiet -o " + out);
  // 40 evaluations of COBYLA from the quickstart point: a result, feasible or not (exit 0 or 3).
  CHECK((r.status == 0 || r.status == 3));
  CHECK(r.output.find("best err.rms_error = ") == 0);
  CHECK(r.output.find("\npid.kp = ") != std::string::npos);
  CHECK(r.output.find("\npid.kd = ") != std::string::npos);
  CHECK(r.output.find("# [[block]] name = \"pid\"\nkp = ") != std::string::npos);
  const Dataset2 objective = read_dataset(out, "/tune/history/objective");
  CHECK(objective.rows == 40);
  const Dataset2 kp = read_dataset(out, "/tune/history/pid.kp");
  CHECK(kp.rows == 40);
  CHECK(kp.data[0] == 2.0e5);  // the scenario's value is the start
  const Dataset2 c = read_dataset(out, "/tune/history/constraint_0");
  CHECK(c.rows == 40);
  CHECK(read_string_attribute(out, "/tune", "objective") == "err.rms_error");
  CHECK(read_string_attribute(out, "/tune/history/objective", "units") == "m");
  const Dataset2 best = read_dataset(out, "/tune/best/objective");
  double smallest = objective.data[0];
  for (double v : objective.data) smallest = std::min(smallest, v);
  CHECK(best.data[0] >= smallest);
}

TEST_CASE("tune: failed runs are infinite, bad requests are user errors") {
  const TempDir dir;
  const std::string file = source_path("scenarios/tune_pid.toml");
  // Gains far beyond stability: the runs diverge or saturate; never a crash.
  CliResult r = run_cli("tune " + file +
                        " --vary pid.kp=1e9:1e10 --vary pid.kd=1e5:1e6 "
                        "--max-evals 10 --method LN_COBYLA -q -o " +
                        dir.file("f.h5"));
  CHECK((r.status == 0 || r.status == 3));
  r = run_cli("tune " + file + " --method LN_SBPLX -o " + dir.file("x.h5"));
  CHECK(r.status == 2);
  CHECK(r.output.find("does not take constraints") != std::string::npos);
  CHECK(r.output.find("LN_COBYLA") != std::string::npos);
  r = run_cli("tune " + file + " --vary pid.nope=1:2 -o " + dir.file("x.h5"));
  CHECK(r.status == 2);
  CHECK(r.output.find("has no parameter 'nope'") != std::string::npos);
  r = run_cli("tune " + file + " --minimize err.no_such_metric --max-evals 5 -o " +
              dir.file("x.h5"));
  CHECK(r.status == 2);
  CHECK(r.output.find("err.rms_error") != std::string::npos);  // lists the metrics there are
  r = run_cli("tune " + file + " --vary pid.kp=3:1 -o " + dir.file("x.h5"));
  CHECK(r.status == 2);
  r = run_cli("tune --help");
  CHECK(r.status == 0);
  CHECK(r.output.find("--constraint") != std::string::npos);
  // `run` ignores [tune]; `validate` checks it.
  r = run_cli("run " + file + " --set simulation.t_end=0.01 -o " + dir.file("run.h5"));
  CHECK(r.status == 0);
  std::string text = read_text(file);
  text.replace(text.find("max_evals = "), 9, "max_evalz");
  const std::string bad = dir.write("bad.toml", text);
  r = run_cli("validate " + bad);
  CHECK(r.status == 2);
  CHECK(r.output.find("unknown key 'max_evalz' in [tune]") != std::string::npos);
  CHECK(run_cli("validate " + file).status == 0);
}

}  // namespace
