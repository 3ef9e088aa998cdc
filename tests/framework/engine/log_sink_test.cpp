// The engine writes its log through framework/log_sink.hpp only: a run into an in-memory sink
// (no HDF5) declares the axes and signals, and its rows are the analytic solution.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "support/recording_log_sink.hpp"
#include "support/run_scenario.hpp"

using namespace piezosim;

namespace {

// A first-order lag dx/dt = −a·x + a·u, y = x, fed a constant u = 2 from x(0) = 0: y(t) =
// 2·(1 − e^(−a·t)), a = 500 1/s. Advanced by exact discretisation (a linear block with a held
// input), so the rows agree with the closed form to rounding.
const std::string kLag = R"(
[simulation]
t_end = 0.01
[[block]]
name = "u"
type = "trajectory.constant"
value = 2.0
[[block]]
name = "lag"
type = "plant.state_space"
A = [[-500.0]]
B = [[500.0]]
C = [[1.0]]
[connections]
lag.u = "u.y"
[log]
signals = ["lag.y", "u.y"]
period = 1e-3
)";

}  // namespace

TEST_CASE("a run logs into a LogSink without HDF5: the lag's rows are 2(1 - exp(-a t))") {
  testing::RecordingLogSink sink;
  auto run = testing::run_text(kLag, &sink);
  REQUIRE(run->result.status == RunResult::Status::kCompleted);
  CHECK(sink.begun());
  CHECK_FALSE(sink.closed());  // the caller closes the log, not the engine

  // One axis, "log", holding both signals in the order [log] lists them.
  REQUIRE(sink.axes().size() == 1);
  const auto& axis = sink.axes()[0];
  CHECK(axis.name == "log");
  REQUIRE(sink.signals().size() == 2);
  CHECK(sink.signals()[0].info.block == "lag");
  CHECK(sink.signals()[1].info.block == "u");
  CHECK(sink.signals()[0].info.block_type == "plant.state_space");
  CHECK(sink.signals()[0].info.sample_period == doctest::Approx(1e-3));

  // Rows at 0, 1 ms, …, 10 ms.
  REQUIRE(axis.times.size() == 11);
  const auto& y = sink.signal("lag", "y");
  const auto& u = sink.signal("u", "y");
  REQUIRE(y.values.size() == 11);
  REQUIRE(u.values.size() == 11);
  for (std::size_t k = 0; k < axis.times.size(); ++k) {
    const double t = axis.times[k];
    CAPTURE(t);
    CHECK(t == doctest::Approx(1e-3 * static_cast<double>(k)).epsilon(1e-12));
    CHECK(u.values[k] == 2.0);
    CHECK(std::abs(y.values[k] - 2.0 * (1.0 - std::exp(-500.0 * t))) < 1e-12);
  }
  CHECK(run->result.stats.logged_rows == 11);
  CHECK(sink.flush_if_full_calls() >= 11);  // after every instant that logged a row
}

TEST_CASE("each signal at its own rate: a sink gets one axis per rate and the rows of each") {
  testing::RecordingLogSink sink;
  auto run = testing::run_text(R"(
[simulation]
t_end = 0.01
[[block]]
name = "u"
type = "trajectory.constant"
value = 2.0
[[block]]
name = "lag"
type = "plant.state_space"
A = [[-500.0]]
B = [[500.0]]
C = [[1.0]]
[[block]]
name = "adc"
type = "daq.sample_hold"
period = 2e-3
[connections]
lag.u = "u.y"
adc.u = "lag.y"
[log]
signals = ["adc.y", "u.y"]
)",
                               &sink);
  REQUIRE(run->result.status == RunResult::Status::kCompleted);
  const auto& adc = sink.signal("adc", "y");
  const auto& adc_axis = sink.axis_of(adc);
  CHECK(adc_axis.name == "discrete_0.002");
  REQUIRE(adc_axis.times.size() == 6);  // hits at 0, 2, …, 10 ms
  for (std::size_t k = 0; k < adc_axis.times.size(); ++k) {
    const double t = 2e-3 * static_cast<double>(k);
    CAPTURE(t);
    CHECK(adc_axis.times[k] == doctest::Approx(t).epsilon(1e-12));
    CHECK(std::abs(adc.values[k] - 2.0 * (1.0 - std::exp(-500.0 * t))) < 1e-12);
  }
  // The constant is logged once.
  const auto& u = sink.signal("u", "y");
  CHECK(sink.axis_of(u).name == "constant");
  REQUIRE(u.values.size() == 1);
  CHECK(u.values[0] == 2.0);
}
