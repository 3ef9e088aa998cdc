// The AFM workload of piezosim-bench; see bench_afm.hpp.
#include "benchmarks/bench_afm.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "benchmarks/w1_workload.hpp"
#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/scenario.hpp"
#include "output/hdf5_log.hpp"
#include "support/build_paths.hpp"

namespace {

using Clock = std::chrono::steady_clock;

/// The scenario file without its [sweep] table: one run at the file's 30 Hz.
std::string single_run_text() {
  const std::string path = piezosim::testing::source_path("scenarios/ch3_afm_raster.toml");
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "AFM: cannot read %s\n", path.c_str());
    std::exit(1);
  }
  std::ostringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  return all.substr(0, all.find("\n[sweep]"));
}

}  // namespace

void run_afm(int reps, double w1_seconds_per_sample) {
  using namespace piezosim;
  const std::string text = single_run_text();
  const std::string out =
      (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_afm_bench.h5"))
          .string();
  std::vector<double> wall;
  RunStatistics stats;
  double simulated = 0;
  for (int r = 0; r < reps; ++r) {
    const Scenario sc = parse_scenario(text, "ch3_afm_raster.toml");
    auto diagram = Diagram::build(sc);
    Simulator simulator(*diagram, sc);
    Hdf5Log log(out, sc.text_as_run);
    const auto t0 = Clock::now();
    const RunResult res = simulator.run(&log);
    log.close({}, res.metrics);
    wall.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    if (res.status != RunResult::Status::kCompleted) {
      std::fprintf(stderr, "AFM run failed: %s\n", res.message.c_str());
      std::exit(1);
    }
    stats = res.stats;
    simulated = sc.t_end.to_double();
  }
  const double t = bench::median(wall);
  const double samples = simulated / 50e-6;  // 20 kHz
  std::printf(
      "AFM time_s=%.3f per_simulated_s_ms=%.2f per_sample_ns=%.0f w1_per_sample_ns=%.0f  "
      "(ch3_afm_raster at 30 Hz, 256 lines, %.2f s simulated: two imaging chains, %ld instants, "
      "%ld sample hits, %ld solver steps; run + HDF5 file with both 128 × 128 images)\n",
      t, 1e3 * t / simulated, 1e9 * t / samples, 1e9 * w1_seconds_per_sample, simulated,
      stats.instants, stats.sample_hits, stats.solver.steps);
  std::filesystem::remove(out);
}
