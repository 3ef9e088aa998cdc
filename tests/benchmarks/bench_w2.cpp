// W2: W1 × 1000 over kp (bench/peers/RESULTS.md). The engine side is a [sweep] of the W1
// scenario with a metrics.tracking_error block for RMS(e), run by run_sweep with --metrics-only
// (no run files: the hand loop keeps its trace in memory, and 1000 HDF5 files would measure the
// disk); the hand side is W1's exact-ZOH fused loop, once per kp. Copied from piezosim-bench.cpp
// on purpose, so that each program stays readable alone.
#include "benchmarks/bench_w2.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include <unistd.h>

#include "benchmarks/w1_workload.hpp"
#include "framework/sweep/sweep.hpp"
#include "output/sweep_file.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace piezosim;
using namespace piezosim::bench;

constexpr int kRuns = 1000;
// RMS(e) of the first (kp = 1e5) and last (kp = 3e5) copy, RESULTS.md.
constexpr double kRmsFirst = 5.611149e-6, kRmsLast = 5.259737e-6;

/// W1's scenario (ERK, so the plant is advanced exactly) plus the metric and the sweep.
std::string w2_scenario() {
  return w1_scenario("method = \"erk\"",
                     "[[block]]\nname = \"err\"\ntype = \"metrics.tracking_error\"\n"
                     "period = 50e-6\n",
                     "err.r = \"ref.y\"\nerr.y = \"stage.y\"\n",
                     "[sweep]\n\"pid.kp\" = { linspace = [1e5, 3e5, 1000] }\n");
}

double rms_of(const RunRecord& r) {
  for (const auto& m : r.metrics) {
    if (m.block == "err" && m.name == "rms_error") return m.value;
  }
  return std::nan("");
}

struct SweepTiming {
  double total = 0;  ///< plan_sweep + run_sweep, s
  double rms_first = 0, rms_last = 0;
  std::size_t reused = 0;
  bool ok = true;
};

SweepTiming engine_sweep(const std::string& text, const std::string& out, int threads, bool reuse,
                         const std::vector<std::string>& sets = {}) {
  SweepTiming t;
  const auto t0 = Clock::now();
  const SweepPlan plan = plan_sweep(text, "w2.toml", sets);
  SweepOptions opt;
  SweepFile files;  // the HDF5 files (output/sweep_file.hpp)
  opt.output = out;
  opt.threads = threads;
  opt.write_runs = false;
  opt.reuse_diagrams = reuse;
  const SweepOutcome o = run_sweep(plan, opt, files);
  t.total = std::chrono::duration<double>(Clock::now() - t0).count();
  for (const auto& r : o.runs) t.ok = t.ok && r.status == RunStatus::kCompleted;
  t.rms_first = rms_of(o.runs.front());
  t.rms_last = rms_of(o.runs.back());
  t.reused = o.reused_runs;
  return t;
}

bool close_to(double v, double ref) { return std::abs(v - ref) <= 1e-6 * std::abs(ref); }

}  // namespace

void run_w2(int reps, const piezosim::bench::CorePinning& pinning) {
  reps = std::max(reps, 1);
  const std::string text = w2_scenario();
  // The hand loop runs the kp values the sweep runs, bit for bit.
  const SweepPlan plan = plan_sweep(text, "w2.toml");
  std::vector<double> kp;
  for (std::size_t i = 0; i < plan.size(); ++i) kp.push_back(plan.spec.values[i][0].number);
  const Disc d = w1_discretise();
  std::vector<double> log(3 * kN);
  // Per process: two benchmarks running at once must not share (and delete) one folder.
  const auto dir =
      std::filesystem::temp_directory_path() / ("piezosim_bench_w2_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "w2.h5").string();

  // The setup of a run — everything but simulating — measured as the time per run of the same
  // sweep cut to one sample period (two instants), on one thread.
  const std::vector<std::string> one_sample = {"simulation.t_end=5e-05"};
  std::vector<double> hand, one, two, rebuild, setup_kept, setup_built;
  double hand_first = 0, hand_last = 0;
  SweepTiming last;
  for (int r = 0; r < reps; ++r) {
    const auto h0 = Clock::now();
    for (int i = 0; i < kRuns; ++i) {
      const double rms = w1_hand<false>(d, kp[static_cast<std::size_t>(i)], log.data());
      if (i == 0) hand_first = rms;
      if (i == kRuns - 1) hand_last = rms;
    }
    hand.push_back(std::chrono::duration<double>(Clock::now() - h0).count());
    last = engine_sweep(text, out, 1, true);
    one.push_back(last.total);
    pinning.unpin();  // the 2-thread figure runs on every core
    const SweepTiming t2 = engine_sweep(text, out, 2, true);
    pinning.pin();
    two.push_back(t2.total);
    const SweepTiming tb = engine_sweep(text, out, 1, false);
    rebuild.push_back(tb.total);
    setup_kept.push_back(engine_sweep(text, out, 1, true, one_sample).total / kRuns);
    setup_built.push_back(engine_sweep(text, out, 1, false, one_sample).total / kRuns);
    if (!last.ok || !t2.ok || !tb.ok)
      std::fprintf(stderr, "W2: warning: some runs did not complete\n");
  }
  std::filesystem::remove_all(dir);

  const double t1 = median(one), t2 = median(two), th = median(hand), tb = median(rebuild);
  // The ratios are medians of each repetition's own ratio: a repetition times the hand loop and
  // the sweeps within seconds of each other, and the machine's speed drifts over minutes.
  std::vector<double> per_rep_ratio, per_rep_speedup;
  for (std::size_t r = 0; r < one.size(); ++r) {
    per_rep_ratio.push_back(one[r] / hand[r]);
    per_rep_speedup.push_back(one[r] / two[r]);
  }
  const double ratio = median(per_rep_ratio), speedup = median(per_rep_speedup);
  std::printf(
      "W2 time_ms=%.3f ratio_same=%.2f ratio_exact=%.2f speedup_2threads=%.2f  "
      "(%d runs, metrics only: 1 thread %.3f s, 2 threads %.3f s, hand loop %.3f s = "
      "%.3f ms per copy; without reuse 1 thread %.3f s; setup per run (the sweep cut "
      "to one sample) %.1f us with the kept diagram (%zu of %d runs reused it), %.1f us "
      "parsing and building every run; "
      "RMS(e) first %.6e, last %.6e m)\n",
      1e3 * t1 / kRuns, ratio, ratio, speedup, kRuns, t1, t2, th, 1e3 * th / kRuns, tb,
      1e6 * median(setup_kept), last.reused, kRuns, 1e6 * median(setup_built), last.rms_first,
      last.rms_last);
  if (!close_to(last.rms_first, kRmsFirst) || !close_to(last.rms_last, kRmsLast)) {
    std::printf(
        "W2: warning: RMS(e) of the engine (%.7e, %.7e) is not the reference (%.7e, "
        "%.7e) within 1e-6\n",
        last.rms_first, last.rms_last, kRmsFirst, kRmsLast);
  }
  if (!close_to(hand_first, kRmsFirst) || !close_to(hand_last, kRmsLast)) {
    std::printf(
        "W2: warning: RMS(e) of the hand loop (%.7e, %.7e) is not the reference (%.7e, "
        "%.7e) within 1e-6\n",
        hand_first, hand_last, kRmsFirst, kRmsLast);
  }
}
