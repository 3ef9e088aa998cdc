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
#include <unistd.h>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "framework/sweep.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace piezosim;

constexpr double kWn = 2700, kZeta = 0.3, kA = 1e-6, kTs = 5e-5, kAr = 15e-6, kFr = 50;
constexpr double kKi = 5e8, kKd = 20;
constexpr int kN = 20001;       // samples per run, t = 0 … 1 s
constexpr int kRuns = 1000;
// RMS(e) of the first (kp = 1e5) and last (kp = 3e5) copy, RESULTS.md.
constexpr double kRmsFirst = 5.611149e-6, kRmsLast = 5.259737e-6;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// W1's scenario (piezosim-bench.cpp, ERK, so the plant is advanced exactly) plus the metric
/// and the sweep.
std::string w2_scenario() {
  return R"(
[simulation]
t_end = 1.0
[solver]
method = "erk"
[[block]]
name = "ref"
type = "trajectory.sine"
amplitude = 15e-6
frequency = 50.0
[[block]]
name = "pid"
type = "control.pid"
period = 50e-6
kp = 2e5
ki = 5e8
kd = 20.0
[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
gain = 1e-6
[[block]]
name = "e"
type = "math.sum"
signs = "+-"
[[block]]
name = "err"
type = "metrics.tracking_error"
period = 50e-6
[connections]
pid.r = "ref.y"
pid.y = "stage.y"
stage.u = "pid.u"
e.u1 = "ref.y"
e.u2 = "stage.y"
err.r = "ref.y"
err.y = "stage.y"
[log]
signals = ["stage.y", "pid.u", "e.y"]
period = 50e-6
[sweep]
"pid.kp" = { linspace = [1e5, 3e5, 1000] }
)";
}

struct Disc {
  double a11, a12, a21, a22, b1, b2;
};

/// Exact ZOH discretisation of the plant over one sample: exp([A B; 0 0]·Ts).
Disc discretise() {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 1) = kTs;
  m(1, 0) = -kWn * kWn * kTs;
  m(1, 1) = -2 * kZeta * kWn * kTs;
  m(1, 2) = kWn * kWn * kA * kTs;
  const Eigen::Matrix3d e = m.exp();
  return {e(0, 0), e(0, 1), e(1, 0), e(1, 1), e(0, 2), e(1, 2)};
}

/// One copy, fused, exact ZOH; the trace (x, u, e) goes to `log`. Returns RMS(e).
double hand_copy(const Disc& d, double kp, double* log) {
  const double w = 2 * M_PI * kFr, kdT = kKd / kTs;
  double x = 0, v = 0, integral = 0, ep = 0, se2 = 0;
  for (int k = 0; k < kN; ++k) {
    const double t = k * kTs;
    const double r = kAr * std::sin(w * t);
    const double e = r - x;
    integral += kTs * e;
    const double u = kp * e + kKi * integral + kdT * (e - ep);
    ep = e;
    se2 += e * e;
    log[3 * k] = x;
    log[3 * k + 1] = u;
    log[3 * k + 2] = e;
    const double xn = d.a11 * x + d.a12 * v + d.b1 * u;
    v = d.a21 * x + d.a22 * v + d.b2 * u;
    x = xn;
  }
  return std::sqrt(se2 / kN);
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

SweepTiming engine_sweep(const std::string& text, const std::string& out, int threads,
                         bool reuse, const std::vector<std::string>& sets = {}) {
  SweepTiming t;
  const auto t0 = Clock::now();
  const SweepPlan plan = plan_sweep(text, "w2.toml", sets);
  SweepOptions opt;
  opt.output = out;
  opt.threads = threads;
  opt.write_runs = false;
  opt.reuse_diagrams = reuse;
  const SweepOutcome o = run_sweep(plan, opt);
  t.total = std::chrono::duration<double>(Clock::now() - t0).count();
  for (const auto& r : o.runs) t.ok = t.ok && r.status == RunStatus::kCompleted;
  t.rms_first = rms_of(o.runs.front());
  t.rms_last = rms_of(o.runs.back());
  t.reused = o.reused_runs;
  return t;
}

bool close_to(double v, double ref) { return std::abs(v - ref) <= 1e-6 * std::abs(ref); }

}  // namespace

void run_w2(int reps) {
  reps = std::max(reps, 1);
  const std::string text = w2_scenario();
  // The hand loop runs the kp values the sweep runs, bit for bit.
  const SweepPlan plan = plan_sweep(text, "w2.toml");
  std::vector<double> kp;
  for (std::size_t i = 0; i < plan.size(); ++i) kp.push_back(plan.spec.values[i][0].number);
  const Disc d = discretise();
  std::vector<double> log(3 * kN);
  // Per process: two benchmarks running at once must not share (and delete) one folder.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("piezosim_bench_w2_" + std::to_string(::getpid()));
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
      const double rms = hand_copy(d, kp[static_cast<std::size_t>(i)], log.data());
      if (i == 0) hand_first = rms;
      if (i == kRuns - 1) hand_last = rms;
    }
    hand.push_back(std::chrono::duration<double>(Clock::now() - h0).count());
    last = engine_sweep(text, out, 1, true);
    one.push_back(last.total);
    const SweepTiming t2 = engine_sweep(text, out, 2, true);
    two.push_back(t2.total);
    const SweepTiming tb = engine_sweep(text, out, 1, false);
    rebuild.push_back(tb.total);
    setup_kept.push_back(engine_sweep(text, out, 1, true, one_sample).total / kRuns);
    setup_built.push_back(engine_sweep(text, out, 1, false, one_sample).total / kRuns);
    if (!last.ok || !t2.ok || !tb.ok) std::fprintf(stderr, "W2: warning: some runs did not complete\n");
  }
  std::filesystem::remove_all(dir);

  const double t1 = median(one), t2 = median(two), th = median(hand), tb = median(rebuild);
  std::printf("W2 time_ms=%.3f ratio_same=%.2f ratio_exact=%.2f speedup_2threads=%.2f  "
              "(%d runs, metrics only: 1 thread %.3f s, 2 threads %.3f s, hand loop %.3f s = "
              "%.3f ms per copy; without reuse 1 thread %.3f s; setup per run (the sweep cut "
              "to one sample) %.1f us with the kept diagram (%zu of %d runs reused it), %.1f us "
              "parsing and building every run; "
              "RMS(e) first %.6e, last %.6e m)\n",
              1e3 * t1 / kRuns, t1 / th, t1 / th, t1 / t2, kRuns, t1, t2, th, 1e3 * th / kRuns,
              tb, 1e6 * median(setup_kept), last.reused, kRuns, 1e6 * median(setup_built),
              last.rms_first, last.rms_last);
  if (!close_to(last.rms_first, kRmsFirst) || !close_to(last.rms_last, kRmsLast)) {
    std::printf("W2: warning: RMS(e) of the engine (%.7e, %.7e) is not the reference (%.7e, "
                "%.7e) within 1e-6\n",
                last.rms_first, last.rms_last, kRmsFirst, kRmsLast);
  }
  if (!close_to(hand_first, kRmsFirst) || !close_to(hand_last, kRmsLast)) {
    std::printf("W2: warning: RMS(e) of the hand loop (%.7e, %.7e) is not the reference (%.7e, "
                "%.7e) within 1e-6\n",
                hand_first, hand_last, kRmsFirst, kRmsLast);
  }
}
