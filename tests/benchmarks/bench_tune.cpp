// piezosim-bench's TUNE line; see bench_tune.hpp.
#include "benchmarks/bench_tune.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "benchmarks/w1_workload.hpp"
#include "framework/sweep/sweep.hpp"
#include "framework/tune/tuning.hpp"
#include "output/sweep_file.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace piezosim;
using namespace piezosim::bench;

constexpr int kEvals = 60;  ///< per start, and the sweep's runs per thread

/// W1 with a tracking-error metric, and `rest` after [log].
std::string scenario(const std::string& rest) {
  return w1_scenario("method = \"erk\"",
                     "[[block]]\nname = \"err\"\ntype = \"metrics.tracking_error\"\n"
                     "period = 50e-6\n",
                     "err.r = \"ref.y\"\nerr.y = \"stage.y\"\n", rest);
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Runs per second of a metrics-only sweep of `runs` kp values on `threads` threads.
double sweep_rate(int runs, int threads) {
  const std::string text =
      scenario("[sweep]\n\"pid.kp\" = { linspace = [1e5, 3e5, " + std::to_string(runs) + "] }\n");
  const SweepPlan plan = plan_sweep(text, "w1_tune.toml");
  SweepOptions opt;
  opt.threads = threads;
  opt.write_runs = false;
  opt.output = (std::filesystem::temp_directory_path() / "piezosim_bench_tune.h5").string();
  SweepFile sink;
  const auto t0 = Clock::now();
  const SweepOutcome out = run_sweep(plan, opt, sink);
  const double s = seconds_since(t0);
  std::filesystem::remove(opt.output);
  std::filesystem::remove(output_stem(opt.output) + ".csv");
  return static_cast<double>(out.runs.size()) / s;
}

/// Evaluations per second of `tune` over kp, ki (local method, no early stop) on `threads`
/// threads, one start each.
double tune_rate(int threads) {
  const SweepPlan plan = plan_points(scenario(""), "w1_tune.toml");
  TuneSpec spec;
  spec.metric = "err.rms_error";
  spec.vary = {{"pid.kp", 1e5, 3e5, "", {}}, {"pid.ki", 1e8, 1e9, "", {}}};
  spec.max_evals = kEvals;
  spec.xtol = 0.0;  // every start uses its whole budget
  check_tune(spec, plan.base);
  TuneRunOptions opt;
  opt.threads = threads;
  const auto t0 = Clock::now();
  const TuneOutcome out = run_tune(plan, spec, opt);
  const double s = seconds_since(t0);
  return static_cast<double>(out.result.evaluations + 1) / s;  // + the start point's run
}

}  // namespace

void run_tune_bench(int reps) {
  std::vector<double> t1, t2, s1, s2;
  for (int r = 0; r < reps; ++r) {
    t1.push_back(tune_rate(1));
    s1.push_back(sweep_rate(kEvals, 1));
    t2.push_back(tune_rate(2));
    s2.push_back(sweep_rate(2 * kEvals, 2));
  }
  const double a = median(t1), b = median(t2), c = median(s1), d = median(s2);
  std::printf(
      "TUNE evals_per_s_1thread=%.1f evals_per_s_2threads=%.1f sweep_runs_per_s_1thread=%.1f "
      "sweep_runs_per_s_2threads=%.1f ratio_1thread=%.3f ratio_2threads=%.3f  (W1 with a "
      "tracking-error metric, metrics only; tune: local method over kp, ki, %d evaluations per "
      "start, one start per thread; sweep: kp linspace)\n",
      a, b, c, d, a / c, b / d, kEvals);
}
