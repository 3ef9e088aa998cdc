// [log] modes: each signal at its own rate, one period, every solver step; the window.
#include <doctest/doctest.h>

#include "output/hdf5_log.hpp"
#include "support/cli.hpp"
#include "support/h5_read.hpp"
#include "support/run_scenario.hpp"

using namespace piezosim;

namespace {

const std::string kLoop = R"(
[simulation]
t_end = 0.01
[solver]
method = "erk"
rtol = 1e-8
exact_linear = false  # these tests are about the solver's own steps
[[block]]
name = "ref"
type = "trajectory.sine"
amplitude = 1.0
frequency = 100.0
[[block]]
name = "adc"
type = "daq.sample_hold"
period = 1e-3
[[block]]
name = "c"
type = "trajectory.constant"
value = 2.0
[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
[connections]
adc.u = "ref.y"
stage.u = "adc.y"
)";

}  // namespace

TEST_CASE("log: each signal at its own rate") {
  testing::TempDir dir;
  const std::string out = dir.file("own.h5");
  {
    Hdf5Log log(out, kLoop);
    auto run =
        testing::run_text(kLoop + "[log]\nsignals = [\"adc.y\", \"stage.y\", \"c.y\"]\n", &log);
    REQUIRE(run->result.status == RunResult::Status::kCompleted);
    log.close({}, {});
    const auto adc = testing::read_dataset(out, "/signals/adc/y");
    CHECK(adc.rows == 11);  // hits at 0, 1, …, 10 ms
    const auto t_adc = testing::read_dataset(out, "/time/discrete_0.001");
    REQUIRE(t_adc.ok);
    for (hsize_t k = 0; k < t_adc.rows; ++k)
      CHECK(t_adc.data[k] == static_cast<double>(k) / 1000.0);
    // Continuous: every accepted step plus every instant.
    const auto stage = testing::read_dataset(out, "/signals/stage/y");
    const auto t_stage = testing::read_dataset(out, "/time/continuous");
    REQUIRE(t_stage.rows == stage.rows);
    CHECK(stage.rows > static_cast<hsize_t>(run->result.stats.instants));
    CHECK(stage.rows <=
          static_cast<hsize_t>(run->result.stats.solver.steps + run->result.stats.instants));
    int on_hits = 0;
    for (hsize_t k = 1; k < t_stage.rows; ++k) {
      CHECK(t_stage.data[k] > t_stage.data[k - 1]);
      on_hits += std::fmod(t_stage.data[k] * 1000.0, 1.0) == 0.0 ? 1 : 0;
    }
    CHECK(on_hits == 10);  // every instant is in the continuous log, between the steps
    const auto c = testing::read_dataset(out, "/signals/c/y");
    CHECK(c.rows == 1);
    CHECK(c.data[0] == 2.0);
  }
}

TEST_CASE("log: period and window") {
  testing::TempDir dir;
  const std::string out = dir.file("period.h5");
  Hdf5Log log(out, kLoop);
  auto run = testing::run_text(
      kLoop +
          "[log]\nsignals = [\"stage.y\", \"adc.y\"]\nperiod = 1e-4\nt_from = 2e-3\nt_to = 5e-3\n",
      &log);
  REQUIRE(run->result.status == RunResult::Status::kCompleted);
  log.close({}, {});
  const auto t = testing::read_dataset(out, "/time/log");
  REQUIRE(t.rows == 31);
  for (hsize_t k = 0; k < t.rows; ++k) CHECK(t.data[k] == static_cast<double>(20 + k) / 10000.0);
  // The held ADC output between its hits equals the value sampled at the last hit.
  const auto adc = testing::read_dataset(out, "/signals/adc/y");
  for (hsize_t k = 0; k < t.rows; ++k) {
    const double hit = std::floor(t.data[k] * 1000.0 + 1e-9) / 1000.0;
    CHECK(adc.data[k] == doctest::Approx(std::sin(2 * M_PI * 100.0 * hit)).epsilon(1e-12));
  }
}

TEST_CASE("log: every solver step") {
  testing::TempDir dir;
  const std::string out = dir.file("step.h5");
  Hdf5Log log(out, kLoop);
  auto run = testing::run_text(kLoop + "[log]\nsignals = [\"stage.y\"]\nperiod = \"step\"\n", &log);
  REQUIRE(run->result.status == RunResult::Status::kCompleted);
  log.close({}, {});
  const auto t = testing::read_dataset(out, "/time/step");
  // One row per accepted step that does not end on an instant, one per instant.
  CHECK(t.rows == static_cast<hsize_t>(run->result.stats.logged_rows));
  CHECK(t.rows > 11);
  for (hsize_t k = 1; k < t.rows; ++k) CHECK(t.data[k] > t.data[k - 1]);
  CHECK(t.data[t.rows - 1] == 0.01);
}
