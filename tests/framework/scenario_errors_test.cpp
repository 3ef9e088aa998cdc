// Every class of user error: a ScenarioError naming file:line:col, with a hint.
#include <doctest/doctest.h>

#include <string>

#include "support/compare.hpp"
#include "support/pid_loop_fixture.hpp"
#include "support/run_scenario.hpp"

namespace {

using namespace piezosim;
using piezosim::testing::PidLoop;
using piezosim::testing::replace;

// A valid scenario; each test breaks one thing in it.
const std::string kValid =
    PidLoop{.solver = "method = \"erk\"", .log = "signals = [\"stage.y\"]"}.text();

/// Builds `text` (parse + diagram + simulator) and checks it fails with `message` at `line`.
void scenario_should_fail(const std::string& text, const std::string& message, int line) {
  try {
    const Scenario sc = parse_scenario(text, "test.toml");
    auto d = Diagram::build(sc);
    Simulator sim(*d, sc);
    FAIL("no error; expected: " << message);
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    CAPTURE(what);
    CHECK(what.find(message) != std::string::npos);
    if (line > 0) CHECK(what.find("test.toml:" + std::to_string(line) + ":") == 0);
    CHECK(what.find("hint:") != std::string::npos);
  }
}

}  // namespace

TEST_CASE("the valid scenario builds") {
  const Scenario sc = parse_scenario(kValid, "test.toml");
  auto d = Diagram::build(sc);
  CHECK(d->size() == 3);
  CHECK(d->state_size() == 2);
}

TEST_CASE("user errors: TOML syntax") {
  scenario_should_fail(replace(kValid, "kp = 1.0", "kp = = 1.0"), "TOML syntax", 17);
  scenario_should_fail(replace(kValid, "frequency = 50.0", "frequency = 50.0\nfrequency = 5.0"),
                       "TOML syntax", 12);
}

TEST_CASE("user errors: unknown block type suggests the nearest") {
  scenario_should_fail(replace(kValid, "\"plant.second_order\"", "\"plant.secnd_order\""),
                       "unknown block type 'plant.secnd_order'", 21);
  scenario_should_fail(replace(kValid, "\"plant.second_order\"", "\"plant.secnd_order\""),
                       "did you mean 'plant.second_order'", 21);
}

TEST_CASE("user errors: unknown, missing and ill-typed parameters") {
  scenario_should_fail(replace(kValid, "kp = 1.0", "kpp = 1.0"), "did you mean 'kp'", 17);
  scenario_should_fail(replace(kValid, "wn = 2700.0\n", ""), "missing required parameter 'wn'", 19);
  scenario_should_fail(replace(kValid, "kp = 1.0", "kp = \"1.0\""), "must be a number", 17);
  scenario_should_fail(replace(kValid, "wn = 2700.0", "wn = [2700.0]"), "must be a number", 22);
}

TEST_CASE("an infinity equal to a parameter's unlimited default is accepted") {
  // control.pid's u_max defaults to +inf (no limit): writing it out means the same.
  const std::string text = replace(kValid, "kp = 1.0", "kp = 1.0\nu_max = inf\nu_min = -inf");
  const Scenario sc = parse_scenario(text, "test.toml");
  auto d = Diagram::build(sc);
  Simulator sim(*d, sc);
  CHECK(sim.run(nullptr).status == RunResult::Status::kCompleted);
  // The other infinity is still refused, naming the one that is allowed.
  scenario_should_fail(replace(kValid, "kp = 1.0", "kp = 1.0\nu_max = -inf"), "or inf (no limit",
                       18);
  scenario_should_fail(replace(kValid, "kp = 1.0", "kp = 1.0\nu_max = nan"), "finite", 18);
}

TEST_CASE("user errors: out-of-range values") {
  scenario_should_fail(replace(kValid, "period = 50e-6", "period = -50e-6"), "period", 16);
  scenario_should_fail(replace(kValid, "period = 50e-6", "period = 0.0"), "period", 16);
  scenario_should_fail(replace(kValid, "t_end = 0.01", "t_end = 0.0"), "'t_end' must be > 0", 2);
  scenario_should_fail(replace(kValid, "t_end = 0.01", "t_end = -1.0"), "t_end", 2);
  scenario_should_fail(replace(kValid, "wn = 2700.0", "wn = nan"), "finite", 22);
  scenario_should_fail(replace(kValid, "wn = 2700.0", "wn = -2700.0"), "wn", 22);
  scenario_should_fail(replace(kValid, "kp = 1.0", "kp = inf"), "finite", 17);
}

TEST_CASE("user errors: duplicate block name") {
  scenario_should_fail(replace(kValid, "name = \"stage\"", "name = \"pid\""),
                       "duplicate block name 'pid'", 20);
}

TEST_CASE("user errors: unknown block or port in connections and [log]") {
  scenario_should_fail(replace(kValid, "pid.r = \"ref.y\"", "pid.r = \"rf.y\""),
                       "unknown block 'rf'", 26);
  scenario_should_fail(replace(kValid, "pid.r = \"ref.y\"", "pid.r = \"ref.yy\""),
                       "has no output 'yy'", 26);
  scenario_should_fail(replace(kValid, "pid.r = \"ref.y\"", "pid.rr = \"ref.y\""),
                       "has no input 'rr'", 26);
  scenario_should_fail(replace(kValid, "signals = [\"stage.y\"]", "signals = [\"stage.z\"]"),
                       "has no output 'z'", 31);
  scenario_should_fail(replace(kValid, "signals = [\"stage.y\"]", "signals = [\"stg.y\"]"),
                       "unknown block 'stg'", 31);
}

TEST_CASE("[log] compression: gzip with a level, or none, anything else is refused") {
  const auto log = [](const std::string& keys) {
    return replace(kValid, "signals = [\"stage.y\"]", "signals = [\"stage.y\"]\n" + keys);
  };
  CHECK(parse_scenario(kValid, "test.toml").log.gzip_level == 0);
  CHECK(parse_scenario(log("compression = \"gzip\""), "test.toml").log.gzip_level == 4);
  CHECK(parse_scenario(log("compression = \"gzip\"\nlevel = 9"), "test.toml").log.gzip_level == 9);
  CHECK(parse_scenario(log("compression = \"none\""), "test.toml").log.gzip_level == 0);
  scenario_should_fail(log("compression = \"zip\""), "'compression' must be \"none\" or \"gzip\"",
                       32);
  scenario_should_fail(log("compression = \"gzip\"\nlevel = 12"), "'level' must be a whole number",
                       33);
  scenario_should_fail(log("level = 3"), "'level' needs compression = \"gzip\"", 32);
}

TEST_CASE("user errors: input driven twice, input unconnected") {
  scenario_should_fail(
      replace(kValid, "pid.r = \"ref.y\"", "pid.r = \"ref.y\"\n\"pid.r\" = \"ref.y\""),
      "driven twice", 27);
  scenario_should_fail(replace(kValid, "pid.r = \"ref.y\"\n", ""), "input 'pid.r' is not connected",
                       13);
}

TEST_CASE("user errors: port width mismatch") {
  const std::string text = replace(kValid, "[connections]", R"([[block]]
name = "two"
type = "math.mux"
inputs = 2

[connections]
two.u1 = "ref.y"
two.u2 = "ref.y")");
  scenario_should_fail(replace(text, "stage.u = \"pid.u\"", "stage.u = \"two.y\""),
                       "width mismatch", 0);
}

TEST_CASE("user errors: unknown solver method and solver keys") {
  scenario_should_fail(replace(kValid, "method = \"erk\"", "method = \"rk45\""),
                       "unknown solver method 'rk45'", 5);
  scenario_should_fail(replace(kValid, "method = \"erk\"", "method = \"rk4\""), "needs 'max_step'",
                       4);
  scenario_should_fail(replace(kValid, "method = \"erk\"", "methd = \"erk\""),
                       "did you mean 'method'", 5);
}

TEST_CASE("user errors: unknown top-level key and misplaced keys") {
  scenario_should_fail("t_end = 1.0\n" + kValid, "unknown top-level key 't_end'", 1);
  scenario_should_fail(replace(kValid, "[simulation]\nt_end = 0.01\n", ""), "no [simulation]", 0);
}

TEST_CASE("user errors: algebraic loop lists the cycle") {
  const std::string text = R"([simulation]
t_end = 0.01
[[block]]
name = "g1"
type = "math.gain"
gain = 0.5
[[block]]
name = "g2"
type = "math.gain"
gain = 0.5
[connections]
g1.u = "g2.y"
g2.u = "g1.y"
)";
  scenario_should_fail(text, "algebraic loop", 0);
  scenario_should_fail(text, "g2.y → g1.u", 0);
  scenario_should_fail(text, "g1.y → g2.u", 0);
}

TEST_CASE("a loop broken by a delay runs") {
  const std::string text = R"([simulation]
t_end = 0.01
[[block]]
name = "g1"
type = "math.gain"
gain = 0.5
[[block]]
name = "d"
type = "math.delay"
period = 1e-3
samples = 1
initial = 1.0
[[block]]
name = "one"
type = "trajectory.constant"
value = 1.0
[[block]]
name = "s"
type = "math.sum"
signs = "++"
[connections]
s.u1 = "one.y"
s.u2 = "g1.y"
d.u = "s.y"
g1.u = "d.y"
)";
  auto run = testing::run_text(text);
  REQUIRE(run->result.status == RunResult::Status::kCompleted);
  // x_{k+1} = 1 + x_k/2 from x_0 = 1 converges to 2: after 10 hits 2 − 2^−10.
  const double* y = run->block("d").outputs()[0].data;
  CHECK(y[0] == doctest::Approx(2.0 - std::pow(0.5, 10)).epsilon(1e-12));
}

TEST_CASE("--set overrides a parameter and is kept in the scenario as run") {
  const Scenario sc = parse_scenario(kValid, "test.toml", {"pid.kp=3e5", "solver.rtol=1e-9"});
  CHECK(sc.find_block("pid")->params.number("kp") == 3e5);
  CHECK(sc.solver.settings.rtol == 1e-9);
  CHECK(sc.text_as_run.find("kp = 300000") != std::string::npos);
  CHECK_THROWS_WITH_AS(parse_scenario(kValid, "test.toml", {"nosuch.kp=1"}),
                       doctest::Contains("no block named 'nosuch'"), ScenarioError);
  CHECK_THROWS_WITH_AS(parse_scenario(kValid, "test.toml", {"pid.kp=\"x\""}),
                       doctest::Contains("--set pid.kp=\"x\""), ScenarioError);
}
