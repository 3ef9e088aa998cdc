// scenarios/quickstart.toml's loop, shortened, as scenario text: trajectory.sine "ref" →
// control.pid "pid" (20 kHz) → plant.second_order "stage" → daq.sample_hold "adc" (16 bits,
// 20 kHz) → pid.y; ref.y, stage.y and pid.u logged every 50 µs. The loop the fuzz targets
// (tests/fuzz/overrides_input.hpp: every --set of the docs is written against it) and the
// engine benchmark (tests/benchmarks/piezosim_engine_bench.cpp) run: one text instead of a
// pasted copy in each; the knobs are what they vary. (tests/support/pid_loop_fixture.hpp is the
// tests' loop, without the ADC.)
#pragma once

#include <string>

namespace piezosim::testing {

struct QuickstartAdcLoop {
  std::string t_end = "0.01";                              ///< [simulation] t_end, s
  std::string solver = "method = \"erk\"\nrtol = 1e-8\n";  ///< [solver] lines

  std::string text() const {
    return "[simulation]\nt_end = " + t_end + "\n\n[solver]\n" + solver +
           (solver.empty() || solver.back() == '\n' ? "" : "\n") + R"(
[[block]]
name = "ref"
type = "trajectory.sine"
amplitude = 15e-6
frequency = 50.0
offset = 15e-6

[[block]]
name = "adc"
type = "daq.sample_hold"
period = 50e-6
bits = 16
range = [0.0, 60e-6]

[[block]]
name = "pid"
type = "control.pid"
period = 50e-6
kp = 2.0e5
ki = 5.0e8
kd = 20.0

[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
gain = 1e-6

[connections]
pid.r   = "ref.y"
pid.y   = "adc.y"
stage.u = "pid.u"
adc.u   = "stage.y"

[log]
signals = ["ref.y", "stage.y", "pid.u"]
period = 50e-6
)";
  }
};

}  // namespace piezosim::testing
