// framework/tune/tune_spec: the [tune] table and the --vary / --constraint texts, read and
// checked against a scenario, with located errors.
#include "framework/tune/tune_spec.hpp"

#include <doctest/doctest.h>

#include <string>

#include "framework/error.hpp"
#include "support/cli.hpp"

namespace {

using namespace piezosim;

TEST_CASE("tune spec: --vary and --constraint texts") {
  const TuneVariable v = parse_vary("x_axis.pid.kp=-1e5:2.5e6", {"cmd"});
  CHECK(v.name == "x_axis.pid.kp");
  CHECK(v.lower == -1e5);
  CHECK(v.upper == 2.5e6);
  CHECK_THROWS_AS(parse_vary("pid.kp=1e5", {}), UserError);
  CHECK_THROWS_AS(parse_vary("pid.kp=a:b", {}), UserError);
  CHECK_THROWS_AS(parse_vary("kp=1:2", {}), UserError);
  CHECK_THROWS_AS(parse_vary("pid.kp=1:inf", {}), UserError);
  const TuneConstraint c = parse_constraint("err.max_error_percent <= 5", {});
  CHECK(c.metric == "err.max_error_percent");
  CHECK(c.at_most);
  CHECK(c.value(7.0) == 2.0);
  const TuneConstraint g = parse_constraint("err.samples>=100", {});
  CHECK_FALSE(g.at_most);
  CHECK(g.value(150.0) == -50.0);
  CHECK(g.text() == "err.samples >= 100.0");
  CHECK_THROWS_AS(parse_constraint("err.rms_error < 3", {}), UserError);
  CHECK_THROWS_AS(parse_constraint("<= 3", {}), UserError);
}

TEST_CASE("tune spec: the [tune] table, in the order written, checked against the scenario") {
  const std::string path = piezosim::testing::source_path("scenarios/tune_pid.toml");
  const std::string text = piezosim::testing::read_text(path);
  const Scenario base = parse_scenario(text, path);
  TuneSpec spec = parse_tune(text, path);
  CHECK(spec.has_table);
  CHECK(spec.metric == "err.rms_error");
  CHECK_FALSE(spec.maximize);
  REQUIRE(spec.vary.size() == 3);
  CHECK(spec.vary[0].name == "pid.kp");  // not sorted by key: kp, ki, kd as written
  CHECK(spec.vary[1].name == "pid.ki");
  CHECK(spec.vary[2].name == "pid.kd");
  REQUIRE(spec.constraints.size() == 1);
  CHECK(spec.constraints[0].bound == 5.0);
  check_tune(spec, base);
  CHECK(spec.vary[2].unit == "s");
  CHECK(tune_start(spec, base) == std::vector<double>{2.0e5, 5.0e8, 20.0});
  // Clipped into the bounds.
  spec.vary[0].lower = 3e5;
  CHECK(tune_start(spec, base)[0] == 3e5);

  const auto fails = [&](const std::string& tune, const std::string& what) {
    CAPTURE(tune);
    const std::string t = text.substr(0, text.find("\n[tune]\n") + 1) + tune;
    try {
      TuneSpec s = parse_tune(t, "x.toml");
      check_tune(s, parse_scenario(t, "x.toml"));
      FAIL("no error");
    } catch (const UserError& e) {
      CHECK(std::string(e.what()).find(what) != std::string::npos);
    }
  };
  fails("[tune]\nminimize = \"err.rms_error\"\nvary = { \"pid.kq\" = [1, 2] }\n",
        "has no parameter 'kq'");
  fails("[tune]\nminimize = \"err.rms_error\"\nvary = { \"pdi.kp\" = [1, 2] }\n",
        "no block named 'pdi'");
  fails("[tune]\nminimize = \"err.rms_error\"\nvary = { \"adc.bits\" = [1, 2] }\n",
        "only a number parameter");
  fails("[tune]\nminimize = \"err.rms_error\"\nvary = { \"pid.kp\" = [2, 1] }\n", "empty");
  fails("[tune]\nminimize = \"err.rms_error\"\nvary = { \"pid.kp\" = 1 }\n", "[LO, HI]");
  fails("[tune]\nminimise = \"err.rms_error\"\n", "unknown key 'minimise' in [tune]");
  fails("[tune]\nminimize = \"a.b\"\nmaximize = \"a.b\"\n", "both minimize and maximize");
  fails("[tune]\nvary = { \"pid.kp\" = [1, 2] }\n", "nothing to optimise");
  fails("[tune]\nminimize = \"err.rms_error\"\n", "no parameter to vary");
  fails("[tune]\nminimize = \"e.r\"\nvary = { \"pid.kp\" = [1, 2] }\nmax_evals = 0\n",
        "'max_evals' must be a whole number");
  // The scenario parser accepts [tune] (a run ignores it).
  CHECK_NOTHROW(parse_scenario(text, path));
}

}  // namespace
