// TOML's inf / -inf as parameter values (issue #12): a parameter whose range admits infinity
// (a limit: math.saturation's upper/lower, a rate limit, a PID's u_min/u_max, a window's end)
// takes it, in the file and with --set; NaN is never a value; a parameter that must be finite
// refuses inf with its own message, at the value's line.
#include <doctest/doctest.h>

#include <string>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/scenario.hpp"
#include "support/run_scenario.hpp"

namespace {

using namespace piezosim;

/// A ramp-like sine of amplitude 3 through math.saturation with the given limits.
std::string saturation(const std::string& limits) {
  return R"([simulation]
t_end = 0.01
[[block]]
name = "src"
type = "trajectory.sine"
amplitude = 3.0
frequency = 25.0
[[block]]
name = "sat"
type = "math.saturation"
)" + limits +
         R"(
[connections]
sat.u = "src.y"
)";
}

/// The ScenarioError build() throws for `text` (with `overrides`), or "" if none.
std::string build_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    const Scenario sc = parse_scenario(text, "inf.toml", overrides);
    Diagram::build(sc);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("inf parameters: saturation limits of ±inf pass the signal, a finite one clips") {
  // sin(2π·25·0.01) = sin(π/2) = 1 at t_end: 3.0 unclipped, 2.0 under upper = 2.
  auto open = testing::run_text(saturation("lower = -inf\nupper = inf"));
  REQUIRE(open->result.status == RunResult::Status::kCompleted);
  const double y = open->block("sat").outputs()[0].data[0];
  CHECK(y == doctest::Approx(3.0).epsilon(1e-12));
  CHECK(y == open->block("src").outputs()[0].data[0]);
  auto clipped = testing::run_text(saturation("lower = -inf\nupper = 2.0"));
  CHECK(clipped->block("sat").outputs()[0].data[0] == 2.0);
}

TEST_CASE("inf parameters: --set takes inf as a value") {
  auto run = testing::run_text(saturation("upper = 2.0"), nullptr, {"sat.upper=inf"});
  REQUIRE(run->result.status == RunResult::Status::kCompleted);
  CHECK(run->block("sat").outputs()[0].data[0] == doctest::Approx(3.0).epsilon(1e-12));
}

TEST_CASE("inf parameters: the wrong infinity, NaN and an infinite amplitude are refused") {
  const std::string wrong = build_error(saturation("upper = -inf"));
  CHECK(wrong.find("parameter 'upper' must be a finite number or inf (no limit), got -inf") !=
        std::string::npos);
  CHECK(wrong.find("inf.toml:11") != std::string::npos);  // the value's line
  const std::string nan = build_error(saturation("upper = nan"));
  CHECK(nan.find("parameter 'upper' must be a finite number or inf (no limit), got nan") !=
        std::string::npos);
  const std::string amplitude = build_error(R"([simulation]
t_end = 0.01
[[block]]
name = "src"
type = "trajectory.sine"
frequency = 25.0
amplitude = inf
)");
  CHECK(amplitude.find("parameter 'amplitude' must be a finite number, got inf") !=
        std::string::npos);
  CHECK(amplitude.find("inf.toml:7") != std::string::npos);
}

TEST_CASE("inf parameters: the existing limits admit their infinity") {
  SUBCASE("control.pid u_min / u_max, math.rate_limiter rising / falling") {
    CHECK(build_error(R"([simulation]
t_end = 0.01
[[block]]
name = "src"
type = "trajectory.constant"
value = 1.0
[[block]]
name = "pid"
type = "control.pid"
period = 1e-4
kp = 1.0
u_min = -inf
u_max = inf
[[block]]
name = "slew"
type = "math.rate_limiter"
rising = inf
falling = inf
[connections]
pid.r = "src.y"
pid.y = "src.y"
slew.u = "pid.u"
)")
              .empty());
  }
  SUBCASE("a rate limit admits inf, not -inf") {
    const std::string e = build_error(R"([simulation]
t_end = 0.01
[[block]]
name = "src"
type = "trajectory.constant"
value = 1.0
[[block]]
name = "slew"
type = "math.rate_limiter"
rising = -inf
[connections]
slew.u = "src.y"
)");
    CHECK(e.find("parameter 'rising' must be a finite number or inf (no limit), got -inf") !=
          std::string::npos);
  }
  SUBCASE("math.dead_zone one-sided; daq.sample_hold's range open on one side") {
    auto run = testing::run_text(R"([simulation]
t_end = 0.001
[[block]]
name = "src"
type = "trajectory.constant"
value = 5.0
[[block]]
name = "dz"
type = "math.dead_zone"
lower = -inf
upper = 1.0
[[block]]
name = "adc"
type = "daq.sample_hold"
period = 1e-4
range = [-inf, 4.0]
[connections]
dz.u = "src.y"
adc.u = "src.y"
)");
    REQUIRE(run->result.status == RunResult::Status::kCompleted);
    CHECK(run->block("dz").outputs()[0].data[0] == 4.0);
    CHECK(run->block("adc").outputs()[0].data[0] == 4.0);
  }
  SUBCASE("daq.sample_hold refuses an infinite range for quantisation") {
    const std::string e = build_error(R"([simulation]
t_end = 0.001
[[block]]
name = "src"
type = "trajectory.constant"
value = 5.0
[[block]]
name = "adc"
type = "daq.sample_hold"
period = 1e-4
range = [-inf, 4.0]
bits = 12
[connections]
adc.u = "src.y"
)");
    CHECK(e.find("parameter 'range' must be finite for quantisation (bits > 0)") !=
          std::string::npos);
  }
}

TEST_CASE("inf parameters: [log] t_to = inf is the default, to the end of the run") {
  const Scenario sc = parse_scenario(saturation("") + "[log]\nt_to = inf\n", "t_to.toml");
  CHECK_FALSE(sc.log.t_to.has_value());
  CHECK_THROWS_WITH_AS(parse_scenario(saturation("") + "[log]\nt_to = -inf\n", "t_to.toml"),
                       doctest::Contains("'t_to' must be a finite time in seconds"), ScenarioError);
}
