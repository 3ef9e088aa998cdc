// A strictly periodic schedule runs from a cycle of instants worked out once
// (Simulator::build_cycle / run_cycles). It must give what the general path gives, bit for bit:
// every logged value and time, the statistics, and the time and text of a failure.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "benchmarks/w1_workload.hpp"
#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/scenario.hpp"
#include "output/hdf5_log.hpp"
#include "output/hdf5_reader.hpp"
#include "support/cli.hpp"
#include "support/compare.hpp"

using namespace piezosim;
using piezosim::testing::replace;
using piezosim::testing::same_bits;
using piezosim::testing::TempDir;

namespace {

struct Outcome {
  RunResult result;
  std::vector<std::string> datasets;
  std::vector<std::vector<double>> values;
};

Outcome run(const std::string& text, bool cycles, const std::string& file) {
  const Scenario sc = parse_scenario(text, "cycle.toml");
  auto diagram = Diagram::build(sc);
  Simulator simulator(*diagram, sc);
  simulator.set_cycles(cycles);
  Outcome o;
  {
    Hdf5Log log(file, sc.text_as_run);
    o.result = simulator.run(&log);
    log.close({}, o.result.metrics);
  }
  Hdf5Reader reader(file);
  for (const char* group : {"/signals", "/time"}) {
    for (const std::string& d : reader.datasets(group)) {
      o.datasets.push_back(d);
      o.values.push_back(reader.read(d).data);
    }
  }
  return o;
}

/// Runs `text` both ways and checks that they agree; returns the cycle run.
Outcome check_same(const std::string& text) {
  TempDir dir;
  const Outcome general = run(text, false, dir.file("general.h5"));
  const Outcome cycle = run(text, true, dir.file("cycle.h5"));
  CHECK(cycle.result.status == general.result.status);
  CHECK(cycle.result.message == general.result.message);
  CHECK(same_bits(cycle.result.stats.t_reached, general.result.stats.t_reached));
  CHECK(cycle.result.stats.instants == general.result.stats.instants);
  CHECK(cycle.result.stats.sample_hits == general.result.stats.sample_hits);
  CHECK(cycle.result.stats.logged_rows == general.result.stats.logged_rows);
  REQUIRE(cycle.datasets == general.datasets);
  for (std::size_t k = 0; k < cycle.datasets.size(); ++k) {
    CAPTURE(cycle.datasets[k]);
    CHECK(cycle.values[k].size() == general.values[k].size());
    CHECK(same_bits(cycle.values[k], general.values[k]));
  }
  return cycle;
}

// W1 of the benchmarks (one rate, the log at that rate, the stage advanced exactly), 0.2 s.
std::string single_rate() {
  return replace(bench::w1_scenario("method = \"erk\""), "t_end = 1.0", "t_end = 0.2");
}

// Three rates (one with an offset) and a memory block between them; every signal at its own
// rate, so axes hit at rates, at every instant and once. The hyperperiod of 50, 150 and 40 µs
// (offset 10 µs) is 600 µs: instants with gaps of 10 to 50 µs, each a transition of its own.
const std::string kMultiRate = R"(
[simulation]
t_end = 0.0537
[[block]]
name = "ref"
type = "trajectory.sine"
amplitude = 1.0
frequency = 80.0
[[block]]
name = "adc"
type = "daq.sample_hold"
period = 50e-6
[[block]]
name = "pid"
type = "control.pid"
period = 50e-6
kp = 0.8
ki = 900.0
[[block]]
name = "pi"
type = "hysteresis.prandtl_ishlinskii"
thresholds = [0.0, 0.2, 0.4]
weights = [1.0, 0.3, 0.2]
[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
[[block]]
name = "slow"
type = "daq.sample_hold"
period = 150e-6
[[block]]
name = "probe"
type = "daq.sample_hold"
period = 40e-6
offset = 10e-6
[[block]]
name = "e"
type = "math.sum"
signs = "+-"
[connections]
adc.u = "ref.y"
pid.r = "adc.y"
pid.y = "slow.y"
pi.u = "pid.u"
stage.u = "pi.y"
slow.u = "stage.y"
probe.u = "stage.y"
e.u1 = "ref.y"
e.u2 = "probe.y"
)";

}  // namespace

TEST_CASE("cycles: one rate logged at its rate gives the general path's file, bit for bit") {
  const Outcome o = check_same(single_rate());
  CHECK(o.result.status == RunResult::Status::kCompleted);
  CHECK(o.result.stats.instants == 4001);
  CHECK(o.result.stats.cycle_instants >= 3999);  // all but the first two
}

TEST_CASE("cycles: a log period between the hits gives the general path's file") {
  // Rows every 30 µs against hits every 50 µs: instants every 10 µs of five lengths.
  const Outcome o =
      check_same(replace(single_rate(), "\"e.y\"]\nperiod = 50e-6", "\"e.y\"]\nperiod = 30e-6"));
  CHECK(o.result.stats.cycle_instants > 0);
}

TEST_CASE("cycles: three rates, an offset, a memory block and every kind of axis") {
  const Outcome o = check_same(kMultiRate);
  CHECK(o.result.status == RunResult::Status::kCompleted);
  // The run ends 0.3 ms into a cycle: the general path finishes it, which is checked too.
  CHECK(o.result.stats.instants > 2000);
  CHECK(o.result.stats.cycle_instants > 0);
  CHECK(o.result.stats.cycle_instants < o.result.stats.instants - 2);
}

TEST_CASE("cycles: a plant driven by a sine's generator state, rows at a log period only") {
  // No rate at all: the log period alone makes the instants; the exact step reads the sine's
  // state at the start of each interval, so the cycle must pass it the right time.
  const std::string text = R"(
[simulation]
t_end = 0.01
[[block]]
name = "force"
type = "trajectory.sine"
amplitude = 1.0
frequency = 1000.0
[[block]]
name = "plant"
type = "plant.second_order"
wn = 45000.0
zeta = 0.01
[connections]
plant.u = "force.y"
[log]
signals = ["plant.y"]
period = 1e-6
)";
  const Outcome o = check_same(text);
  CHECK(o.result.stats.cycle_instants > 9000);
}

TEST_CASE("cycles: a run that diverges fails at the same instant with the same message") {
  // Positive feedback: the stage grows without bound until a value overflows.
  const std::string text =
      replace(replace(single_rate(), "kp = 2e5", "kp = -2e12"), "t_end = 0.2", "t_end = 5.0");
  const Outcome o = check_same(text);
  REQUIRE(o.result.status == RunResult::Status::kFailed);
  CHECK(o.result.message.find("non-finite") != std::string::npos);
  CHECK(o.result.stats.cycle_instants > 0);
}

TEST_CASE("cycles: periods without a short common multiple take the general path") {
  // 1/1000 s and 1/997 s: a hyperperiod of a second, far over the cycle's bound.
  const std::string text = replace(replace(kMultiRate, "period = 150e-6", "period = \"1/997\""),
                                   "t_end = 0.0537", "t_end = 0.02");
  CHECK(check_same(text).result.stats.cycle_instants == 0);
}

TEST_CASE("cycles: after an evenly spaced table's last sample, the rates run from the cycle") {
  // trajectory.from_file of five rows 1 ms apart declares one periodic event of five
  // occurrences (TimeEventSpec::count); once the last has fired, only the 100 µs rate is left
  // and the cycle takes over, with the general path's values and rows.
  TempDir dir;
  const std::string table = dir.write("table.csv", "t,y\n0,1\n1e-3,2\n2e-3,3\n3e-3,4\n4e-3,5\n");
  const std::string text =
      "[simulation]\nt_end = 0.02\n[[block]]\nname = \"src\"\n"
      "type = \"trajectory.from_file\"\nfile = \"" +
      table +
      "\"\ninterpolation = \"hold\"\n[[block]]\nname = \"adc\"\n"
      "type = \"daq.sample_hold\"\nperiod = 1e-4\n"
      "[connections]\nadc.u = \"src.y\"\n[log]\nsignals = [\"adc.y\"]\n";
  const Outcome o = check_same(text);
  REQUIRE(o.result.status == RunResult::Status::kCompleted);
  CHECK(o.result.stats.time_events == 5);
  CHECK(o.result.stats.instants == 201);  // every 100 µs from 0 to 20 ms; the samples are hits
  CHECK(o.result.stats.cycle_instants >= 150);  // from the first instant after 4 ms
  const auto& y = o.values[0];  // /signals/adc/y: the table, held, then its last value
  REQUIRE(y.size() == 201);
  CHECK(y[5] == 1.0);
  CHECK(y[25] == 3.0);
  CHECK(y[200] == 5.0);
}

TEST_CASE("cycles: a time event between two hits: the cycle starts at the next hit, not there") {
  // A step at 2.5 ms among 1 kHz hits: its instant is not one of the schedule's, and a cycle
  // started there would repeat its 0.5 ms offset (hits every 0.5 ms).
  const std::string text = R"(
[simulation]
t_end = 0.01
[[block]]
name = "step"
type = "trajectory.step"
time = 2.5e-3
[[block]]
name = "adc"
type = "daq.sample_hold"
period = 1e-3
[connections]
adc.u = "step.y"
[log]
signals = ["adc.y"]
)";
  const Outcome o = check_same(text);
  CHECK(o.result.stats.instants == 12);  // 0, 1, …, 10 ms and the step at 2.5 ms
  CHECK(o.result.stats.sample_hits == 11);
  CHECK(o.result.stats.cycle_instants > 0);
}
