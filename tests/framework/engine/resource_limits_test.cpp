// Resource limits of a run a typo cannot blow through (issue 15): the tick counter's horizon,
// the run's instants and the log's rows, each refused before anything is allocated or
// simulated, with the limit and the requested amount in the message.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/scenario.hpp"
#include "framework/time_range.hpp"
#include "support/cli.hpp"
#include "support/pid_loop_fixture.hpp"

namespace {

using namespace piezosim;
using piezosim::testing::pid_loop_block;
using piezosim::testing::PidLoop;

/// The ScenarioError that building the simulator of `text` raises ("" when none is raised).
std::string setup_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    const Scenario sc = parse_scenario(text, "limits.toml", overrides);
    auto d = Diagram::build(sc);
    Simulator sim(*d, sc);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return {};
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A 1e-15 s sample period: below the 1 ps tick, and with t_end = 1e9 s the horizon alone would be
// 1e21 ticks of 1 ps, past the counter's 2^61.
const std::string kTinyPeriod =
    PidLoop{.t_end = "1e9",
            .blocks = pid_loop_block("adc", "daq.sample_hold", "period = 1e-15"),
            .connections = "adc.u = \"stage.y\""}
        .text();

}  // namespace

TEST_CASE("limits: t_end past the tick counter is refused, naming both") {
  const std::string what = setup_error(kTinyPeriod);
  CAPTURE(what);
  CHECK(has(what, "limits.toml:2:"));  // at t_end
  CHECK(has(what, "t_end = 1e+09 s is 1e+21 ticks"));
  CHECK(has(what, "1 tick = 1e-12 s"));
  CHECK(has(what, "at most 2.31e+18 ticks"));
  // The same horizon with a period of exact ticks: 20 kHz needs 1/20000 s ticks, 2e13 of them
  // for 1e9 s, well inside the counter (the run is not started here).
  const std::string fine =
      setup_error(PidLoop{.t_end = "1e9", .log = "signals = [\"stage.y\"]\nperiod = 1.0"}.text());
  CHECK(fine.empty());
  // The tick counter's limit is where the message puts it: 2^61 ticks of 1/20000 s.
  const TimeBase tb = TimeBase::for_times({{1, 20000}}, Rational{1, 1});
  CHECK(in_tick_range(tb, Rational{kMaxTicks / 20000, 1}));
  CHECK_FALSE(in_tick_range(tb, Rational{kMaxTicks / 20000 + 1, 1}));
  // Past the range, ticks() saturates instead of wrapping: two saturated values still add.
  CHECK(tb.ticks(Rational{std::int64_t{1} << 62, 1}) == kBeyondRange);
  CHECK(kBeyondRange + kBeyondRange > 0);
}

TEST_CASE("limits: a log of 1e12 rows is refused before the run, saying how to raise the limit") {
  // 1e9 s at a 1 ms log period: 1e12 + 1 rows (t = 0 included).
  const std::string text =
      PidLoop{.t_end = "1e9", .log = "signals = [\"stage.y\"]\nperiod = 1e-3"}.text();
  const std::string what = setup_error(text);
  CAPTURE(what);
  CHECK(has(what, "[log] would write 1000000000001 rows"));
  CHECK(has(what, "the limit is max_rows = 10000000000"));
  CHECK(has(what, "max_rows = 1000000000001 in [log]"));
  // The pid's own 50 µs rate, logged without a [log] period: 2e13 + 1 rows.
  CHECK(has(setup_error(PidLoop{.t_end = "1e9", .log = "signals = [\"pid.u\"]"}.text()),
            "[log] would write 20000000000001 rows"));
  // Counted exactly below the limit: 0.01 s at 1 ms is 11 rows; max_rows = 10 refuses them,
  // max_rows = 11 takes them; a window t_from … t_to counts only its rows (6).
  const auto small = [](const std::string& extra) {
    return setup_error(PidLoop{.log = "signals = [\"stage.y\"]\nperiod = 1e-3\n" + extra}.text());
  };
  CHECK(has(small("max_rows = 10"), "would write 11 rows"));
  CHECK(small("max_rows = 11").empty());
  CHECK(has(small("max_rows = 5\nt_from = 0.005"), "would write 6 rows from t = 0.005 s"));
  // Raised as a float (1e12 is one in TOML); nonsense is refused.
  CHECK(setup_error(text + "max_rows = 2e12\n").empty());
  CHECK(has(small("max_rows = 0"), "'max_rows' must be a whole number from 1 to 9e18"));
  CHECK(has(small("max_rows = 1.5"), "'max_rows' must be a whole number"));
}

TEST_CASE("limits: piezosim run refuses both with status 2, no output file, little memory") {
  const piezosim::testing::TempDir dir;
  const std::string out = dir.file("out.h5");
  const std::string tick = dir.write("tick.toml", kTinyPeriod);
  auto r = piezosim::testing::run_cli_capped("run " + tick + " -o " + out, 512);
  CAPTURE(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, "1e+21 ticks"));
  CHECK_FALSE(std::filesystem::exists(out));
  const std::string rows = dir.write(
      "rows.toml", PidLoop{.t_end = "1e9", .log = "signals = [\"stage.y\"]\nperiod = 1e-3"}.text());
  r = piezosim::testing::run_cli_capped("run " + rows + " -o " + out, 512);
  CAPTURE(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, "would write 1000000000001 rows"));
  CHECK_FALSE(std::filesystem::exists(out));
}

namespace {

// A 1e-9 s ADC period for t_end = 1e9 s: 1e18 sample hits, which fit the tick counter (1 ns
// ticks) but would run for decades. The log (stage.y every second) is small.
const std::string kDecades =
    PidLoop{.t_end = "1e9",
            .blocks = pid_loop_block("adc", "daq.sample_hold", "period = 1e-9"),
            .connections = "adc.u = \"stage.y\"",
            .log = "signals = [\"stage.y\"]\nperiod = 1.0"}
        .text();

}  // namespace

TEST_CASE("limits: 1e18 instants (1e-9 s for 1e9 s) are refused, saying how to raise the limit") {
  const std::string what = setup_error(kDecades);
  CAPTURE(what);
  // pid 2e13 + 1 hits, adc 1e18 + 1, the log 1e9 + 1: the adc is named, at its [[block]].
  CHECK(has(what, "limits.toml:22:"));
  CHECK(has(what, "schedule 1e+18 instants from t = 0 to t_end = 1e+09 s"));
  CHECK(has(what, "(1e+18 of them sample hits of block 'adc' (daq.sample_hold) every 1e-09 s)"));
  CHECK(has(what, "the limit is max_instants = 100000000000000"));
  CHECK(has(what, "max_instants = 1.01e+18 in [simulation]"));  // rounded up: it takes them
  CHECK(setup_error(kDecades, {"simulation.max_instants=1.01e18"}).empty());
  // The default takes the PID loop for 1e9 s (2e13 hits of the pid, logged every second).
  CHECK(setup_error(PidLoop{.t_end = "1e9", .log = "signals = [\"stage.y\"]\nperiod = 1.0"}.text())
            .empty());
}

TEST_CASE("limits: instants are counted exactly per rate, table and log period") {
  // 0.01 s of the pid at 50 µs: 201 hits (t = 0 included).
  const std::string loop = PidLoop{}.text();
  CHECK(has(setup_error(loop, {"simulation.max_instants=200"}), "schedule 201 instants"));
  CHECK(setup_error(loop, {"simulation.max_instants=201"}).empty());
  // A log period adds its times: 1 ms, 11 of them.
  const std::string logged = PidLoop{.log = "signals = [\"stage.y\"]\nperiod = 1e-3"}.text();
  CHECK(has(setup_error(logged, {"simulation.max_instants=211"}), "schedule 212 instants"));
  // An evenly spaced table is its rows, not t_end over its step: 4 events in 1 s.
  const piezosim::testing::TempDir dir;
  const std::string table = dir.write("table.csv", "t,y\n0,1\n1e-3,2\n2e-3,3\n3e-3,4\n");
  const std::string with_table =
      PidLoop{.t_end = "1.0",
              .blocks = pid_loop_block("tab", "trajectory.from_file", "file = \"" + table + "\""),
              .setpoint = "tab.y"}
          .text();
  CHECK(has(setup_error(with_table, {"simulation.max_instants=20004"}), "schedule 20005 instants"));
  CHECK(setup_error(with_table, {"simulation.max_instants=20005"}).empty());
  // Nonsense is refused where it is written.
  CHECK(has(setup_error(loop, {"simulation.max_instants=0"}),
            "'max_instants' must be a whole number from 1 to 9e18"));
  CHECK(has(setup_error(loop, {"simulation.max_instants=2.5"}), "'max_instants' must be a whole"));
}

TEST_CASE("limits: piezosim run refuses 1e18 instants with status 2 and no output file") {
  const piezosim::testing::TempDir dir;
  const std::string out = dir.file("out.h5");
  const std::string scenario = dir.write("decades.toml", kDecades);
  auto r = piezosim::testing::run_cli_capped("run " + scenario + " -o " + out, 512);
  CAPTURE(r.output);
  CHECK(r.status == 2);
  CHECK(has(r.output, "schedule 1e+18 instants"));
  CHECK(has(r.output, "the limit is max_instants = 100000000000000"));
  CHECK_FALSE(std::filesystem::exists(out));
  // Raised on the command line, it is taken (validate: built, not run).
  r = piezosim::testing::run_cli("validate " + scenario + " --set simulation.max_instants=2e18");
  CAPTURE(r.output);
  CHECK(r.status == 0);
}
