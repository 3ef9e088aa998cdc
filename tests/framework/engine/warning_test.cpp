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

/// What the Simulator of `text` warns of, through its callback.
std::vector<std::string> simulator_warnings(const std::string& text, const std::string& name) {
  const Scenario sc = parse_scenario(text, name);
  auto diagram = Diagram::build(sc);
  std::vector<std::string> warnings;
  const Simulator sim(*diagram, sc, [&](const std::string& w) { warnings.push_back(w); });
  return warnings;
}

std::vector<std::string> warnings_for(const std::string& period) {
  return simulator_warnings(R"(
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

namespace {

/// Two second-order plants `a` (fast) and `b` (slow) under mri, `b` driving `a` and `a`
/// driving `b` through `b_input` (with `link`'s extra blocks and connections).
std::vector<std::string> mri_warnings(const std::string& fast, const std::string& b_input,
                                      const std::string& link_blocks = "",
                                      const std::string& link_connections = "") {
  return simulator_warnings(R"(
[simulation]
t_end = 1e-3
[solver]
method = "mri"
max_step = 1e-5
fast = )" + fast + R"(
[[block]]
name = "ref"
type = "trajectory.sine"
amplitude = 1.0
frequency = 100.0
[[block]]
name = "sum"
type = "math.sum"
signs = "+-"
[[block]]
name = "a"
type = "plant.second_order"
wn = 27000.0
zeta = 0.3
[[block]]
name = "b"
type = "plant.second_order"
wn = 600.0
zeta = 0.5
)" + link_blocks + R"(
[connections]
sum.u1 = "ref.y"
sum.u2 = "a.y"
b.u = ")" + b_input + R"("
a.u = "b.y"
)" + link_connections,
                            "mri_loop.toml");
}

}  // namespace

TEST_CASE("mri: a continuous feedback loop across the partition warns, naming both sides") {
  const auto w = mri_warnings(R"(["a"])", "sum.y");
  REQUIRE(w.size() == 1);
  CHECK(w[0].find("feedback loop through sum, a, b") != std::string::npos);
  CHECK(w[0].find("fast partition (a)") != std::string::npos);
  CHECK(w[0].find("slow one (b)") != std::string::npos);
  CHECK(w[0].find("[solver] fast") != std::string::npos);
}

TEST_CASE("mri: no warning when the loop is inside one partition or broken by a hold") {
  CHECK(mri_warnings(R"(["a", "b"])", "sum.y").empty());
  // The slow plant reads the error through a sample-and-hold: held between instants, the loop
  // does not couple the partitions inside a step.
  CHECK(mri_warnings(R"(["a"])", "adc.y", R"(
[[block]]
name = "adc"
type = "daq.sample_hold"
period = 1e-4
)",
                     "adc.u = \"sum.y\"\n")
            .empty());
}
