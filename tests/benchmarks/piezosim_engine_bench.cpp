// Benchmark (not a test): the quickstart loop — 20 kHz control.pid + daq.sample_hold +
// plant.second_order, 10 s simulated (200 000 samples), three signals logged — run (a) through
// the engine from TOML, logging to HDF5, and (b) as a hand-written fused loop over the same
// ARKODE ERKStep integration (same table, tolerances, a reset at every sample), logging to
// memory. Prints the median wall time of each over several repetitions and the ratio a/b.
//
//   piezosim_engine_bench [repetitions=7]
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/scenario.hpp"
#include "output/hdf5_log.hpp"
#include "support/quickstart_adc_loop.hpp"

namespace {

using Clock = std::chrono::steady_clock;

constexpr double kT = 50e-6, kEnd = 10.0;
constexpr double kWn = 2700.0, kZeta = 0.3, kGain = 1e-6;
constexpr double kKp = 2.0e5, kKi = 5.0e8, kKd = 20.0;
constexpr double kAmp = 15e-6, kFreq = 50.0, kOffset = 15e-6;
constexpr double kRtol = 1e-8, kAtol = 1e-12;

// The engine's side: the same loop as scenario text (its values are the constants above).
const std::string kScenario =
    piezosim::testing::QuickstartAdcLoop{
        .t_end = "10.0",
        .solver =
            "method = \"erk\"\nrtol = 1e-8\natol = 1e-12\n"
            "exact_linear = false        # the same integration as the hand-written loop\n"}
        .text();

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string(call) + " failed");
}

struct HandLoop {
  double u = 0.0;
  static int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
    const double u = static_cast<HandLoop*>(data)->u;
    const double* x = N_VGetArrayPointer(y);
    double* dx = N_VGetArrayPointer(ydot);
    dx[0] = x[1];
    dx[1] = kWn * kWn * (kGain * u - x[0]) - 2.0 * kZeta * kWn * x[1];
    return 0;
  }

  /// Returns the sum of the logged stage positions (to keep the work observable).
  double final_position = 0.0;

  double run(std::vector<double>& log) {
    SUNContext ctx = nullptr;
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    N_Vector y = N_VNew_Serial(2, ctx);
    // The engine's vectors use fused operations (solvers/sundials_common.cpp): the same here.
    check(N_VEnableFusedOps_Serial(y, SUNTRUE), "N_VEnableFusedOps_Serial");
    double* x = N_VGetArrayPointer(y);
    x[0] = x[1] = 0.0;
    void* mem = ERKStepCreate(rhs, 0.0, y, ctx);
    check(ERKStepSetTableNum(mem, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
    check(ERKStepSStolerances(mem, kRtol, kAtol), "ERKStepSStolerances");
    check(ERKStepSetUserData(mem, this), "ERKStepSetUserData");
    check(ERKStepSetMaxNumSteps(mem, 1000000), "ERKStepSetMaxNumSteps");
    const long n = static_cast<long>(std::llround(kEnd / kT));
    const double lo = 0.0, hi = 60e-6, step = (hi - lo) / 65536.0;
    double integral = 0.0, e_prev = 0.0, sum = 0.0;
    log.clear();
    for (long k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / 20000.0;
      const double r = kOffset + kAmp * std::sin(2.0 * M_PI * kFreq * t);
      double v = std::clamp(x[0], lo, hi);
      v = lo + step * std::min(std::floor((v - lo) / step + 0.5), 65535.0);
      const double e = r - v;
      const double i_new = integral + kT * e;
      u = kKp * e + kKi * i_new + kKd * (e - e_prev) / kT;
      integral = i_new;
      e_prev = e;
      log.push_back(r);
      log.push_back(x[0]);
      log.push_back(u);
      sum += x[0];
      if (k == n) break;
      const double t_next = static_cast<double>(k + 1) / 20000.0;
      if (k > 0) check(ERKStepReset(mem, t, y), "ERKStepReset");
      check(ERKStepSetStopTime(mem, t_next), "ERKStepSetStopTime");
      double t_ret = t;
      check(ERKStepEvolve(mem, t_next, y, &t_ret, ARK_NORMAL), "ERKStepEvolve");
    }
    final_position = x[0];
    ERKStepFree(&mem);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
    return sum;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  const std::string out =
      (std::filesystem::temp_directory_path() / "piezosim_engine_bench.h5").string();
  std::vector<double> engine_times, hand_times;
  long engine_steps = 0;
  double engine_last = 0.0, hand_last = 0.0;
  for (int rep = 0; rep < reps; ++rep) {
    {
      const auto t0 = Clock::now();
      const piezosim::Scenario sc = piezosim::parse_scenario(kScenario, "bench.toml");
      auto diagram = piezosim::Diagram::build(sc);
      piezosim::Simulator sim(*diagram, sc);
      piezosim::Hdf5Log log(out, sc.text_as_run);
      const auto r = sim.run(&log);
      log.close({}, r.metrics);
      engine_times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
      engine_steps = r.stats.solver.steps;
      engine_last = diagram->block(diagram->find("stage")).outputs()[0].data[0];
    }
    {
      HandLoop loop;
      std::vector<double> log;
      log.reserve(3 * 200001);
      const auto t0 = Clock::now();
      loop.run(log);
      hand_last = loop.final_position;
      hand_times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
  }
  std::filesystem::remove(out);
  const double a = median(engine_times), b = median(hand_times);
  std::printf("quickstart loop, 10 s simulated (200000 samples), %d repetitions, medians:\n", reps);
  std::printf("  (a) piezosim engine from TOML, HDF5 log : %8.2f ms  (%ld solver steps)\n", 1e3 * a,
              engine_steps);
  std::printf("  (b) hand-written ERKStep loop, memory log: %8.2f ms\n", 1e3 * b);
  std::printf("ratio = %.3f\n", a / b);
  std::printf("check: final stage position %.12e m (engine) vs %.12e m (hand loop)\n", engine_last,
              hand_last);
  return 0;
}
