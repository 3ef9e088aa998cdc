// The engine prints nothing: what it warns about goes to the caller's WarningCallback
// (Simulator's constructor), which the CLI prints.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/scenario.hpp"

using namespace piezosim;

namespace {

std::vector<std::string> warnings_for(const std::string& period) {
  const Scenario sc = parse_scenario(R"(
[simulation]
t_end = 0.01
[[block]]
name = "u"
type = "trajectory.step"
time = 1e-3
[[block]]
name = "adc"
type = "daq.sample_hold"
period = )" + period + R"(
[connections]
adc.u = "u.y"
)",
                                     "warning.toml");
  auto diagram = Diagram::build(sc);
  std::vector<std::string> warnings;
  const Simulator sim(*diagram, sc, [&](const std::string& w) { warnings.push_back(w); });
  return warnings;
}

}  // namespace

TEST_CASE("periods without a common tick of 1 ps warn through the callback, once") {
  const std::vector<std::string> warnings = warnings_for("1.234567890123457e-4");
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("no common tick up to 1 ps") != std::string::npos);
  CHECK(warnings[0].find("largest rounding") != std::string::npos);
  CHECK(warnings[0].find("warning") == std::string::npos);  // the CLI adds its prefix
}

TEST_CASE("commensurate periods give no warning") { CHECK(warnings_for("1e-4").empty()); }
