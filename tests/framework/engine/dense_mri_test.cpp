// Dense-output logging with MRIStep (MRIStepGetDky): rows between the slow steps agree with a
// run that stops at every row.
#include <doctest/doctest.h>

#include <cmath>

#include "output/hdf5_log.hpp"
#include "support/cli.hpp"
#include "support/h5_read.hpp"
#include "support/run_scenario.hpp"

using namespace piezosim;

namespace {

std::string scenario(const std::string& extra) {
  return R"(
[simulation]
t_end = 0.01
[solver]
method = "mri"
max_step = 2e-5
fast = ["fast"]
rtol = 1e-9
atol = 1e-13
)" + extra +
         R"(
[[block]]
name = "force"
type = "trajectory.sine"
amplitude = 1.0
frequency = 100.0
[[block]]
name = "g"
type = "math.gain"
gain = 1.0
[[block]]
name = "slow"
type = "plant.second_order"
wn = 600.0
zeta = 0.5
[[block]]
name = "fast"
type = "plant.second_order"
wn = 27000.0
zeta = 0.3
[connections]
g.u = "force.y"
slow.u = "g.y"
fast.u = "slow.y"
[log]
signals = ["slow.y", "fast.y"]
period = 1e-5
)";
}

}  // namespace

TEST_CASE("dense output with mri: rows from MRIStep's interpolant agree with stops") {
  testing::TempDir dir;
  const auto run = [&](const std::string& extra, const std::string& name, RunStatistics* stats) {
    const std::string text = scenario(extra);
    const std::string out = dir.file(name);
    {
      Hdf5Log log(out, text);
      auto r = testing::run_text(text, &log);
      CAPTURE(r->result.message);
      REQUIRE(r->result.status == RunResult::Status::kCompleted);
      *stats = r->result.stats;
      log.close({}, {});
    }
    return testing::read_dataset(out, "/signals/fast/y");
  };
  RunStatistics dense_stats, stops_stats;
  const auto dense = run("", "dense.h5", &dense_stats);
  const auto stops = run("dense_output = false\n", "stops.h5", &stops_stats);
  REQUIRE(dense.rows == 1001);
  REQUIRE(stops.rows == 1001);
  CHECK(dense_stats.dense_rows == 999);
  CHECK(dense_stats.solver.steps * 2 == stops_stats.solver.steps);  // 20 µs steps, or 10 µs stops
  double peak = 0, diff = 0;
  for (hsize_t k = 0; k < dense.rows; ++k) {
    peak = std::max(peak, std::abs(stops.data[k]));
    diff = std::max(diff, std::abs(dense.data[k] - stops.data[k]));
  }
  CAPTURE(diff / peak);
  CHECK(peak > 0.1);
  CHECK(diff / peak < 1e-6);  // measured 4.8e-8: the interpolant between 20 µs slow steps
}
