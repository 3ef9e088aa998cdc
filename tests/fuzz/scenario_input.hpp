// Fuzz target (a), one input: the scenario loader and the diagram build, subsystems included.
// TOML text in; out comes a built diagram and simulator (not run), or a UserError. Shared by
// scenario_fuzzer.cpp and the regression tests (tests/framework/fuzz_regressions_test.cpp).
//
// The text is the scenario <work>/fuzz.toml, so that `file = "models/axis.toml"` (the include
// of scenarios/two_axis_subsystem.toml, a seed) and `file = "models/nested.toml"` (a subsystem
// that includes axis.toml twice) resolve to the small subsystem files prepare_scenario_files()
// writes, and a trajectory.from_file block can read "table.csv".
#pragma once

#include <toml++/toml.h>

#include <filesystem>
#include <string>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/scenario.hpp"
#include "fuzz/fuzz_support.hpp"

namespace piezosim::fuzz {

inline constexpr const char* kAxis = R"([ports]
inputs  = { r = ["pid.r", "ff.u"], disturbance = "drive.u3" }
outputs = { y = "stage.y", u = "pid.u" }

[[block]]
name = "pid"
type = "control.pid"
period = 50e-6
kp = 2.0e5
ki = 5.0e8

[[block]]
name = "ff"
type = "math.gain"
gain = 0.5e6

[[block]]
name = "drive"
type = "math.sum"
signs = "+++"

[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
gain = 1e-6

[connections]
pid.y    = "stage.y"
drive.u1 = "pid.u"
drive.u2 = "ff.y"
stage.u  = "drive.y"
)";

inline constexpr const char* kNested = R"([ports]
inputs  = { x = "x_axis.r", y = "y_axis.r", d = ["x_axis.disturbance", "y_axis.disturbance"] }
outputs = { x = "x_axis.y", y = "y_axis.y" }

[[block]]
name = "x_axis"
type = "subsystem"
file = "axis.toml"

[[block]]
name = "y_axis"
type = "subsystem"
file = "axis.toml"
set = { "stage.wn" = 3400.0 }
)";

inline constexpr const char* kTable = "t, y\n0.0, 0.0\n0.01, 1.0\n0.02, 0.5\n";

/// Whether the text loads plugins: native code from any path the fuzzer spells, which a fuzzer
/// must not dlopen. (A text TOML cannot parse has no plugins.)
inline bool loads_plugins(const std::string& text) {
  try {
    const toml::table root = toml::parse(text);
    return root.contains("plugins");
  } catch (const toml::parse_error&) {
    return false;
  }
}

/// Writes the files a fuzzed scenario may include or read; call once before the first input.
inline void prepare_scenario_files() {
  std::filesystem::create_directories(work_dir().file("models"));
  write_file("models/axis.toml", kAxis);
  write_file("models/nested.toml", kNested);
  write_file("table.csv", kTable);
}

/// Loads, builds and prepares `text` as a scenario. @throws UserError when it is refused.
inline void scenario_input(const std::string& text) {
  const Scenario sc = parse_scenario(text, work_dir().file("fuzz.toml"));
  auto diagram = Diagram::build(sc);
  const Simulator sim(*diagram, sc);
}

}  // namespace piezosim::fuzz
