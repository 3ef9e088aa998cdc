// piezosim-bench: the peer workloads of bench/peers (W1, W3; W2 = W1 × 1000 over kp) run as
// TOML scenarios through the whole engine, logging to HDF5 as a user would, next to
// hand-written loops of the same models compiled into this binary. One line per workload:
//   W1 time_ms=… ratio_same=… ratio_exact=…
// time per run (median), ratio to the hand-written loop with the same integration, ratio to the
// hand-written exact loop. Not a test: machines are noisy; quote medians.
//
//   piezosim-bench [repetitions=15] [ch5]   (ch5: only the CH5-* and STAGE-PROBE-* lines; W2, 1000
//   runs per repetition, uses a third of them; AFM, issue 13's imaging scenario (bench_afm.cpp), a
//   fifth)
// CH5-*: the Chapter 5 rod under state tracking, adaptive `ark`/`erk`/`mri` against the
// paper's fixed 100 MHz step (run_ch5).
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "benchmarks/bench_afm.hpp"
#include "benchmarks/bench_tune.hpp"
#include "benchmarks/bench_w2.hpp"
#include "benchmarks/w1_workload.hpp"
#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/scenario.hpp"
#include "output/hdf5_log.hpp"
#include "output/hdf5_reader.hpp"
#include "support/build_paths.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace piezosim;
using namespace piezosim::bench;

double time_it(const std::function<void()>& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string temp_file(const char* name) {
  // Per process, so that two benchmarks running at once do not write one file.
  return (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name))
      .string();
}

struct EngineTiming {
  double simulate = 0;  ///< Simulator::run with HDF5 logging, s
  double no_log = 0;    ///< Simulator::run without a log file, s
  double whole = 0;     ///< parse + build + run + close, s
  double rms = 0;
  RunStatistics stats;  ///< of the last logged run
};

/// `between` runs after every repetition (both loops): the hand-written loop timed there is
/// sampled in the same minutes as the engine, which a machine whose speed drifts needs.
EngineTiming engine_run(const std::string& text, const std::string& out, int reps,
                        const std::function<void()>& between = {}) {
  std::vector<double> sim, whole;
  EngineTiming t;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    const Scenario sc = parse_scenario(text, "bench.toml");
    auto diagram = Diagram::build(sc);
    Simulator simulator(*diagram, sc);
    Hdf5Log log(out, sc.text_as_run);
    const auto t1 = Clock::now();
    const RunResult res = simulator.run(&log);
    const auto t2 = Clock::now();
    log.close({}, res.metrics);
    whole.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    sim.push_back(std::chrono::duration<double>(t2 - t1).count());
    t.stats = res.stats;
    if (res.status != RunResult::Status::kCompleted) {
      std::fprintf(stderr, "engine run failed: %s\n", res.message.c_str());
      std::exit(1);
    }
    if (between) between();
  }
  t.simulate = median(sim);
  t.whole = median(whole);
  std::vector<double> bare;
  const Scenario sc = parse_scenario(text, "bench.toml");
  auto diagram = Diagram::build(sc);
  Simulator simulator(*diagram, sc);
  for (int r = 0; r < reps; ++r) {
    bare.push_back(time_it([&] { simulator.run(nullptr); }));
    if (between) between();
  }
  t.no_log = median(bare);
  return t;
}

// ---------------------------------------------------------------------------------------------
// W3: 8-state modal plant (7.31, 24.09, 43.04, 62.79 kHz, ζ = 0.01, unit static gain per mode)
// under F = sin(2π·1000 t), 0..10 ms, y logged every 1 µs: 10001 rows. Adaptive DP5(4) at
// rtol 1e-6, atol 1e-9, steps landing on every output time.

constexpr int kModes = 4;
const double kModeHz[kModes] = {7.31e3, 24.09e3, 43.04e3, 62.79e3};

std::string w3_scenario(const std::string& solver) {
  std::string a = "[", b = "[", c = "[[";
  for (int i = 0; i < kModes; ++i) {
    const double w = 2 * M_PI * kModeHz[i];
    for (int row = 0; row < 2; ++row) {
      a += (a.size() > 1 ? ", [" : "[");
      for (int col = 0; col < 2 * kModes; ++col) {
        double v = 0;
        if (col / 2 == i && row == 0 && col % 2 == 1) v = 1;
        if (col / 2 == i && row == 1 && col % 2 == 0) v = -w * w;
        if (col / 2 == i && row == 1 && col % 2 == 1) v = -2 * 0.01 * w;
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", v);
        a += (col ? ", " : "") + std::string(buf);
      }
      a += "]";
      char bb[40];
      std::snprintf(bb, sizeof bb, "%.17g", row == 0 ? 0.0 : w * w);
      b += (b.size() > 1 ? ", [" : "[") + std::string(bb) + "]";
      c += (i || row ? ", " : "") + std::string(row == 0 ? "1.0" : "0.0");
    }
  }
  a += "]";
  b += "]";
  c += "]]";
  return R"(
[simulation]
t_end = 0.01
[solver]
)" + solver +
         R"(
rtol = 1e-6
atol = 1e-9
[[block]]
name = "force"
type = "trajectory.sine"
amplitude = 1.0
frequency = 1000.0
[[block]]
name = "plant"
type = "plant.state_space"
A = )" + a +
         "\nB = " + b + "\nC = " + c + R"(
[connections]
plant.u = "force.y"
[log]
signals = ["plant.y"]
period = 1e-6
)";
}

/// Hand-written Dormand–Prince 5(4), steps clamped onto every 1 µs output (what the engine's
/// log instants do), the controller of bench/peers/cpp/w3.cpp.
double w3_hand_dp5(std::vector<double>& y_out) {
  double w2[kModes], cc[kModes];
  for (int i = 0; i < kModes; ++i) {
    const double w = 2 * M_PI * kModeHz[i];
    w2[i] = w * w;
    cc[i] = 2 * 0.01 * w;
  }
  const auto f = [&](double t, const double* x, double* dx) {
    const double force = std::sin(2 * M_PI * 1000 * t);
    for (int i = 0; i < kModes; ++i) {
      dx[2 * i] = x[2 * i + 1];
      dx[2 * i + 1] = w2[i] * (force - x[2 * i]) - cc[i] * x[2 * i + 1];
    }
  };
  static const double a21 = 1. / 5, a31 = 3. / 40, a32 = 9. / 40, a41 = 44. / 45, a42 = -56. / 15,
                      a43 = 32. / 9, a51 = 19372. / 6561, a52 = -25360. / 2187, a53 = 64448. / 6561,
                      a54 = -212. / 729, a61 = 9017. / 3168, a62 = -355. / 33, a63 = 46732. / 5247,
                      a64 = 49. / 176, a65 = -5103. / 18656, b1 = 35. / 384, b3 = 500. / 1113,
                      b4 = 125. / 192, b5 = -2187. / 6784, b6 = 11. / 84, e1 = 71. / 57600,
                      e3 = -71. / 16695, e4 = 71. / 1920, e5 = -17253. / 339200, e6 = 22. / 525,
                      e7 = -1. / 40;
  constexpr int n = 2 * kModes;
  double x[n] = {0}, k1[n], k2[n], k3[n], k4[n], k5[n], k6[n], k7[n], tmp[n], xn[n];
  double t = 0, h = 1e-7;
  y_out.assign(10001, 0.0);
  f(t, x, k1);
  for (int k = 1; k <= 10000; ++k) {
    const double t_out = k * 1e-6;
    while (t < t_out) {
      const double hh = std::min(h, t_out - t);
      for (int i = 0; i < n; ++i) tmp[i] = x[i] + hh * a21 * k1[i];
      f(t + hh / 5, tmp, k2);
      for (int i = 0; i < n; ++i) tmp[i] = x[i] + hh * (a31 * k1[i] + a32 * k2[i]);
      f(t + 3 * hh / 10, tmp, k3);
      for (int i = 0; i < n; ++i) tmp[i] = x[i] + hh * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
      f(t + 4 * hh / 5, tmp, k4);
      for (int i = 0; i < n; ++i)
        tmp[i] = x[i] + hh * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
      f(t + 8 * hh / 9, tmp, k5);
      for (int i = 0; i < n; ++i)
        tmp[i] = x[i] + hh * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
      f(t + hh, tmp, k6);
      for (int i = 0; i < n; ++i)
        xn[i] = x[i] + hh * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
      f(t + hh, xn, k7);
      double err = 0;
      for (int i = 0; i < n; ++i) {
        const double ei =
            hh * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
        const double sc = 1e-9 + 1e-6 * std::max(std::abs(x[i]), std::abs(xn[i]));
        err += (ei / sc) * (ei / sc);
      }
      err = std::sqrt(err / n);
      if (err <= 1.0) {
        t += hh;
        std::copy(xn, xn + n, x);
        std::copy(k7, k7 + n, k1);
      }
      h = hh * std::min(5.0, std::max(0.2, 0.9 * std::pow(std::max(err, 1e-10), -0.2)));
    }
    y_out[static_cast<std::size_t>(k)] = x[0] + x[2] + x[4] + x[6];
  }
  return y_out.back();
}

/// The exact W3 trace: plant and sine generator as one 10-state linear system, its 1 µs
/// transition matrix computed once (velocities scaled by 1/ωᵢ before the exponential, which
/// otherwise loses ~1e-6 to round-off on this badly scaled matrix). Returns the matrix.
std::vector<double> w3_transition() {
  Eigen::Matrix<double, 10, 10> m = Eigen::Matrix<double, 10, 10>::Zero();
  const double wf = 2 * M_PI * 1000;
  Eigen::Matrix<double, 10, 1> d = Eigen::Matrix<double, 10, 1>::Ones();
  for (int i = 0; i < kModes; ++i) {
    const double w = 2 * M_PI * kModeHz[i];
    m(2 * i, 2 * i + 1) = 1;
    m(2 * i + 1, 2 * i) = -w * w;
    m(2 * i + 1, 2 * i + 1) = -2 * 0.01 * w;
    m(2 * i + 1, 8) = w * w;  // force = sin state
    d(2 * i + 1) = 1 / w;
  }
  m(8, 9) = wf;   // s' = ωf c
  m(9, 8) = -wf;  // c' = −ωf s
  const Eigen::Matrix<double, 10, 10> scaled =
      d.asDiagonal() * m * 1e-6 * d.cwiseInverse().asDiagonal();
  const Eigen::Matrix<double, 10, 10> e =
      d.cwiseInverse().asDiagonal() * Eigen::Matrix<double, 10, 10>(scaled.exp()) * d.asDiagonal();
  std::vector<double> phi(100);
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) phi[static_cast<std::size_t>(i * 10 + j)] = e(i, j);
  }
  return phi;
}

/// The hand-written exact loop of bench/peers/cpp/w3.cpp: 10 001 mat-vecs.
void w3_hand_exact(const std::vector<double>& phi, std::vector<double>& y_out) {
  double z[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 1}, zn[10];
  y_out.assign(10001, 0.0);
  for (int k = 1; k <= 10000; ++k) {
    for (int i = 0; i < 10; ++i) {
      double sum = 0;
      for (int j = 0; j < 10; ++j) sum += phi[static_cast<std::size_t>(i * 10 + j)] * z[j];
      zn[i] = sum;
    }
    std::copy(zn, zn + 10, z);
    y_out[static_cast<std::size_t>(k)] = z[0] + z[2] + z[4] + z[6];
  }
}

/// Largest |y − y_exact| relative to max |y_exact| (the "acc." of RESULTS.md).
double relative_error(const std::vector<double>& y, const std::vector<double>& exact) {
  double e = 0, peak = 0;
  for (std::size_t k = 0; k < exact.size() && k < y.size(); ++k) {
    e = std::max(e, std::abs(y[k] - exact[k]));
    peak = std::max(peak, std::abs(exact[k]));
  }
  return y.size() == exact.size() ? e / peak : std::numeric_limits<double>::infinity();
}

/// Median wall time (s) of `reps` processes of `args` (args[0] the program's path), each
/// started with posix_spawn and waited for, as a shell starts a command.
double process_time(std::vector<std::string> args, int reps) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<double> times;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    pid_t pid = 0;
    if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
      std::fprintf(stderr, "cannot start %s\n", argv[0]);
      std::exit(1);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "%s failed\n", argv[0]);
      std::exit(1);
    }
    times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return median(times);
}

/// The whole `piezosim run FILE -o OUT --quiet` process of a scenario: start-up, TOML parsing,
/// building, the run, the HDF5 file and exit.
double run_process_time(const std::string& scenario_text, const std::string& out, int reps) {
  const std::string file = temp_file("piezosim_bench.toml");
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (f == nullptr || std::fputs(scenario_text.c_str(), f) < 0 || std::fclose(f) != 0) {
    std::fprintf(stderr, "cannot write %s\n", file.c_str());
    std::exit(1);
  }
  const double t =
      process_time({piezosim::testing::cli_path(), "run", file, "-o", out, "--quiet"}, reps);
  std::filesystem::remove(file);
  return t;
}

std::vector<double> logged_column(const std::string& file, const std::string& dataset) {
  return Hdf5Reader(file).read(dataset).column(0);
}

// ---------------------------------------------------------------------------------------------
// Chapter 5 (issue #14, Multirate): scenarios/ch5_state_tracking.toml — three 4-mode C3 rods
// (modes 7.3–62.8 kHz) under the law (5.34), one through a Luenberger observer — run
//   (a) with `ark` against a fixed step at the paper's 100 MHz (RK4, h = 10 ns): steps, wall
//       time, and the largest difference of the tip displacements (accuracy);
//   (b) with `mri`, the rods the fast partition, against single-rate `erk` and `ark`.

std::string read_source(const std::string& rel) {
  const std::string path = piezosim::testing::source_path(rel);
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    std::exit(1);
  }
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  return text;
}

/// The scenario with its [solver] table replaced by `solver` (the rest as written).
std::string with_solver(const std::string& text, const std::string& solver) {
  const std::size_t at = text.find("\n[solver]") + 1;  // not one a comment names
  const std::size_t next = text.find("\n[", at + 1);
  return text.substr(0, at) + "[solver]\n" + solver + "\n" + text.substr(next + 1);
}

void run_ch5(int reps) {
  const std::string text = read_source("scenarios/ch5_state_tracking.toml");
  const std::string out = temp_file("piezosim_bench_ch5.h5");
  const std::vector<std::string> tips = {"rod_full", "rod_obs", "rod_nofb"};
  struct Line {
    const char* label;
    std::string solver;
  };
  // mri: the observer's loop (rod_obs → obs → law_obs → rod_obs) in one partition. Cut by the
  // partition (rod_obs fast, obs slow) the explicit coupling of its gain L ~ 1e11 is stable only
  // for slow steps below 4–5e-7 s (CH5-mri-cut; docs/state-tracking.md).
  const std::vector<Line> lines = {
      {"CH5-fixed100MHz", "method = \"rk4\"\nmax_step = 1e-8"},
      {"CH5-ark", "method = \"ark\"\nrtol = 1e-8\natol = 1e-14"},
      {"CH5-erk", "method = \"erk\"\nrtol = 1e-8\natol = 1e-14"},
      {"CH5-ark-rtol1e-6", "method = \"ark\"\nrtol = 1e-6\natol = 1e-12"},
      {"CH5-erk-rtol1e-6", "method = \"erk\"\nrtol = 1e-6\natol = 1e-12"},
      {"CH5-erk-rtol1e-4", "method = \"erk\"\nrtol = 1e-4\natol = 1e-10"},
      {"CH5-mri",
       "method = \"mri\"\nrtol = 1e-8\natol = 1e-14\nmax_step = 1e-6\n"  // the slow step
       "fast = [\"rod_full\", \"rod_nofb\"]"},
      {"CH5-mri-cut",
       "method = \"mri\"\nrtol = 1e-8\natol = 1e-14\nmax_step = 2e-7\n"
       "fast = [\"rod_full\", \"rod_obs\", \"rod_nofb\"]"},
  };
  std::vector<std::vector<double>> reference;
  long reference_steps = 0;
  for (const Line& line : lines) {
    // The 100 MHz reference is slow: fewer repetitions.
    const int n = line.solver.find("rk4") != std::string::npos ? 1 : std::max(1, reps / 5);
    const EngineTiming t = engine_run(with_solver(text, line.solver), out, n);
    double diff = 0, peak = 0;
    std::vector<std::vector<double>> ys;
    for (const auto& tip : tips) ys.push_back(logged_column(out, "/signals/" + tip + "/y"));
    if (reference.empty()) {
      reference = ys;
      reference_steps = t.stats.solver.steps;
    }
    for (std::size_t k = 0; k < ys.size(); ++k) {
      for (std::size_t i = 0; i < ys[k].size() && i < reference[k].size(); ++i) {
        diff = std::max(diff, std::abs(ys[k][i] - reference[k][i]));
        peak = std::max(peak, std::abs(reference[k][i]));
      }
    }
    std::printf(
        "%s time_ms=%.2f steps=%ld rhs=%ld  (%s; max |y − y_100MHz| %.2e of the peak; "
        "%.0f× fewer steps than 100 MHz)\n",
        line.label, 1e3 * t.simulate, t.stats.solver.steps, t.stats.solver.rhs_evals,
        line.solver.substr(0, line.solver.find('\n')).c_str(), diff / peak,
        static_cast<double>(reference_steps) /
            static_cast<double>(std::max(1L, t.stats.solver.steps)));
  }
  std::filesystem::remove(out);
}

// ---------------------------------------------------------------------------------------------
// Stage plus probe (issue #14, Multirate): scenarios/ch6_stage_probe.toml — the Table 6.1 probe
// (modes 50–900 kHz) driven at f1 on the Table 3.3 stage's 20 kHz loop — with `mri` (probe fast,
// stage slow) against single-rate `erk` and `ark` integrating everything (exact_linear = false),
// and against the engine's exact discretisation (erk's default here: no solver steps). Accuracy:
// max |tip − tip_exact| over the probe's steady amplitude.

void run_stage_probe(int reps) {
  const std::string text = read_source("scenarios/ch6_stage_probe.toml");
  const std::string out = temp_file("piezosim_bench_stage_probe.h5");
  struct Line {
    const char* label;
    std::string solver;
  };
  const std::vector<Line> lines = {
      {"STAGE-PROBE-exact", "method = \"erk\""},
      {"STAGE-PROBE-mri",
       "method = \"mri\"\nrtol = 1e-8\natol = 1e-15\nmax_step = 1e-6\nfast = [\"probe\"]"},
      {"STAGE-PROBE-erk", "method = \"erk\"\nrtol = 1e-8\natol = 1e-15\nexact_linear = false"},
      {"STAGE-PROBE-ark", "method = \"ark\"\nrtol = 1e-8\natol = 1e-15\nexact_linear = false"},
  };
  std::vector<double> reference;
  double amplitude = 0;
  for (const Line& line : lines) {
    const EngineTiming t = engine_run(with_solver(text, line.solver), out, std::max(1, reps / 5));
    const std::vector<double> tip = logged_column(out, "/signals/tip/y");
    if (reference.empty()) {
      reference = tip;
      for (const double v : logged_column(out, "/signals/probe/y")) {
        amplitude = std::max(amplitude, std::abs(v));
      }
    }
    double diff = 0;
    for (std::size_t i = 0; i < tip.size() && i < reference.size(); ++i) {
      diff = std::max(diff, std::abs(tip[i] - reference[i]));
    }
    std::printf(
        "%s time_ms=%.2f steps=%ld rhs=%ld instants=%ld  (%s; max |tip − tip_exact| %.2e of the "
        "probe's amplitude %.3g m)\n",
        line.label, 1e3 * t.simulate, t.stats.solver.steps, t.stats.solver.rhs_evals,
        t.stats.instants, line.solver.substr(0, line.solver.find('\n')).c_str(), diff / amplitude,
        amplitude);
  }
  std::filesystem::remove(out);
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(3, std::atoi(argv[1])) : 15;
  // A second argument runs one group of lines only: "ch5" (CH5-* and STAGE-PROBE-*).
  if (argc > 2 && std::string(argv[2]) == "ch5") {
    run_ch5(reps);
    run_stage_probe(reps);
    return 0;
  }
  const piezosim::bench::CorePinning pinning;
  std::printf(
      "pinned to core %d of %d (PZ_BENCH_CORE=N chooses); the 2-thread figure runs "
      "unpinned\n",
      pinning.core(), pinning.cores_available());
  std::vector<double> log(3 * kN);
  const Disc d = w1_discretise();

  // W1 -----------------------------------------------------------------------------------------
  std::vector<double> hand_exact, hand_rk4;
  double rms_hand = 0;
  for (int r = 0; r < reps; ++r) {
    hand_exact.push_back(time_it([&] { rms_hand = w1_hand<false>(d, kKp, log.data()); }));
    hand_rk4.push_back(time_it([&] { w1_hand<true>(d, kKp, log.data()); }));
  }
  const std::string out = temp_file("piezosim_bench.h5");
  // The hand exact loop is the exact ZOH solution (golden.py's W1): the traces are compared to it.
  std::vector<double> x_exact(kN);
  w1_hand<false>(d, kKp, log.data());
  for (int k = 0; k < kN; ++k)
    x_exact[static_cast<std::size_t>(k)] = log[static_cast<std::size_t>(3 * k)];
  // The hand loops are timed again between the engine's repetitions, so that both medians cover
  // the same minutes.
  const EngineTiming w1 = engine_run(w1_scenario("method = \"erk\""), out, reps, [&] {
    hand_exact.push_back(time_it([&] { w1_hand<false>(d, kKp, log.data()); }));
  });
  const double w1_error = relative_error(logged_column(out, "/signals/stage/y"), x_exact);
  const EngineTiming w1_rk4 =
      engine_run(w1_scenario("method = \"rk4\"\nmax_step = 5e-6\nexact_linear = false"), out, reps,
                 [&] { hand_rk4.push_back(time_it([&] { w1_hand<true>(d, kKp, log.data()); })); });
  const double w1_rk4_error = relative_error(logged_column(out, "/signals/stage/y"), x_exact);
  const double he = median(hand_exact), hr = median(hand_rk4);
  std::printf(
      "W1 time_ms=%.3f ratio_same=%.2f ratio_exact=%.2f whole_run_ms=%.2f  "
      "(exact discretisation; max error %.1e of the peak; without the HDF5 file %.3f ms = "
      "%.2f×; hand exact %.3f ms, RMS(e) %.4e m)\n",
      1e3 * w1.simulate, w1.simulate / he, w1.simulate / he, 1e3 * w1.whole, w1_error,
      1e3 * w1.no_log, w1.no_log / he, 1e3 * he, rms_hand);
  // The same run as a process, and a process that does nothing for scale (what starting any
  // program costs on this machine).
  const double process = run_process_time(w1_scenario("method = \"erk\""), out, 2 * reps);
  const double process_error = relative_error(logged_column(out, "/signals/stage/y"), x_exact);
  const double empty_process = process_time({"/bin/true"}, 2 * reps);
  std::printf(
      "W1-process time_ms=%.2f  (the whole `piezosim run` process with its HDF5 file; "
      "target < 20 ms; max error %.1e; /bin/true takes %.2f ms)\n",
      1e3 * process, process_error, 1e3 * empty_process);
  std::printf(
      "W1-rk4 time_ms=%.3f ratio_same=%.2f ratio_exact=%.2f  (RK4 h = 5 µs; max error %.1e; "
      "hand RK4 %.3f ms)\n",
      1e3 * w1_rk4.simulate, w1_rk4.simulate / hr, w1_rk4.simulate / he, w1_rk4_error, 1e3 * hr);

  // W2 (bench_w2.cpp): W1 × 1000 over kp as a sweep, 1 and 2 threads ---------------------------
  run_w2(std::max(3, reps / 3), pinning);

  // TUNE (bench_tune.cpp): tune's evaluations per second against the sweep's runs per second --
  run_tune_bench(std::max(3, reps / 5));

  // AFM (bench_afm.cpp): issue 13's imaging scenario, beside W1's cost per sample --------------
  run_afm(std::max(3, reps / 5), w1.simulate / kN);

  // W3 -----------------------------------------------------------------------------------------
  const std::vector<double> phi = w3_transition();
  std::vector<double> y, y_exact, hand_dp5, hand_w3_exact;
  w3_hand_exact(phi, y_exact);
  for (int r = 0; r < reps; ++r) {
    hand_dp5.push_back(time_it([&] { w3_hand_dp5(y); }));
    hand_w3_exact.push_back(time_it([&] { w3_hand_exact(phi, y); }));
  }
  const auto w3_line = [&](const char* label, const std::string& solver, const char* what) {
    std::vector<double> dp5 = hand_dp5, exact = hand_w3_exact;
    const EngineTiming w3 = engine_run(w3_scenario(solver), out, reps, [&] {
      dp5.push_back(time_it([&] { w3_hand_dp5(y); }));
      exact.push_back(time_it([&] { w3_hand_exact(phi, y); }));
    });
    const double hd = median(dp5), hx = median(exact);
    const double error = relative_error(logged_column(out, "/signals/plant/y"), y_exact);
    std::printf(
        "%s time_ms=%.3f ratio_same=%.2f ratio_exact=%.2f whole_run_ms=%.2f  (%s; "
        "max error %.1e of the peak; %ld steps, %ld RHS evaluations, %ld of %ld rows "
        "from dense output; without the HDF5 file %.3f ms)\n",
        label, 1e3 * w3.simulate, w3.simulate / hd, w3.simulate / hx, 1e3 * w3.whole, what, error,
        w3.stats.solver.steps, w3.stats.solver.rhs_evals, w3.stats.dense_rows, w3.stats.logged_rows,
        1e3 * w3.no_log);
  };
  w3_line("W3", "method = \"erk\"\nexact_linear = false",
          "ERKStep DP5(4), rows from its dense output");
  w3_line("W3-stops", "method = \"erk\"\nexact_linear = false\ndense_output = false",
          "ERKStep DP5(4), a solver stop at every 1 µs log time");
  w3_line("W3-exact", "method = \"erk\"",
          "exact discretisation of the plant with the sine's generator state");
  w3_hand_dp5(y);  // the timed calls overwrote y with the exact loop's
  std::printf(
      "   hand-written: DP5(4) with a stop at every log time %.3f ms (max error %.1e), "
      "exact 10-state transition %.3f ms\n",
      1e3 * median(hand_dp5), relative_error(y, y_exact), 1e3 * median(hand_w3_exact));
  std::filesystem::remove(out);

  // Chapter 5 multirate (issue #14) ----------------------------------------------------------
  run_ch5(reps);
  run_stage_probe(reps);
  return 0;
}
