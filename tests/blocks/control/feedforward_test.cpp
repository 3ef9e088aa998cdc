#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "support/block_harness.hpp"
#include "support/run_scenario.hpp"

namespace {
using piezosim::Rational;
using piezosim::SampleTime;
using piezosim::testing::BlockHarness;

// A double as TOML text that reads back to the same double.
std::string exact(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}
}  // namespace

TEST_CASE("control.feedforward: w = r + 2ζ·dr/ωn + ddr/ωn² (Eq. 3.6)") {
  BlockHarness h("control.feedforward", {{"wn", 2700.0}, {"zeta", 0.3}});
  CHECK(h.block().sample_time().kind == SampleTime::Kind::kInherited);
  h.set_input("r", 3e-6);
  h.set_input("dr", 1e-3);
  h.set_input("ddr", 20.0);
  h.eval(0.0);
  CHECK(h.out("w") ==
        doctest::Approx(3e-6 + 2 * 0.3 * 1e-3 / 2700.0 + 20.0 / (2700.0 * 2700.0)).epsilon(1e-15));
  // ωn → ∞: the dynamic terms vanish, w = r: with a gain 1/a the "proportional" feedforward.
  BlockHarness stiff("control.feedforward", {{"wn", 1e12}, {"zeta", 0.3}});
  stiff.set_input("r", 3e-6);
  stiff.set_input("dr", 1e-3);
  stiff.set_input("ddr", 20.0);
  stiff.eval(0.0);
  CHECK(stiff.out("w") == doctest::Approx(3e-6).epsilon(1e-9));
}

TEST_CASE("control.feedforward: with `period` it samples at the hits and holds") {
  BlockHarness h("control.feedforward", {{"wn", 1000.0}, {"zeta", 0.5}, {"period", 1e-3}});
  CHECK(h.block().sample_time().kind == SampleTime::Kind::kDiscrete);
  CHECK(h.block().sample_time().period == Rational{1, 1000});
  CHECK(h.out("w") == 0.0);
  h.set_input("r", 1.0);
  h.set_input("dr", 1000.0);
  h.hit(0.0);
  CHECK(h.out("w") == doctest::Approx(2.0).epsilon(1e-15));
}

TEST_CASE("control.feedforward: composed with 1/a it inverts the linear stage (3.4) exactly") {
  // r = 10 µm sin(2π·200 t), where the stage's dynamics matter: driven by (1/a)·w the stage
  // follows r, since the error dynamics (3.7) are unforced (p = 0) and start from
  // e(0) = ė(0) = 0 (the stage starts at y0 = r(0) = 0, dy0 = dr(0) = 2πf·A). The stage driven
  // by (1/a)·r alone (the proportional feedforward) lags and overshoots.
  const double amplitude = 10e-6, f = 200.0;
  const std::string text = R"([simulation]
t_end = 0.02

[solver]
rtol = 1e-10
atol = 1e-16

[[block]]
name = "ref"
type = "trajectory.sine"
amplitude = 10e-6
frequency = 200.0

[[block]]
name = "ff"
type = "control.feedforward"
wn = 2700.0
zeta = 0.3

[[block]]
name = "inv"
type = "math.gain"
gain = 1e6

[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
gain = 1e-6
dy0 = )" + exact(2 * M_PI * f * amplitude) +
                           R"(

[[block]]
name = "err"
type = "metrics.tracking_error"

[[block]]
name = "direct"
type = "metrics.tracking_error"

[[block]]
name = "direct_gain"
type = "math.gain"
gain = 1e6

[[block]]
name = "direct_stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
gain = 1e-6

[connections]
ff.r = "ref.y"
ff.dr = "ref.dy"
ff.ddr = "ref.ddy"
inv.u = "ff.w"
stage.u = "inv.y"
err.r = "ref.y"
err.y = "stage.y"
direct_gain.u = "ref.y"
direct_stage.u = "direct_gain.y"
direct.r = "ref.y"
direct.y = "direct_stage.y"
)";
  const auto run = piezosim::testing::run_text(text);
  double with_dynamics = -1, proportional = -1;
  for (const auto& m : run->result.metrics) {
    if (m.name != "max_abs_error") continue;
    if (m.block == "err") with_dynamics = m.value;
    if (m.block == "direct") proportional = m.value;
  }
  MESSAGE("max |e|: inverse dynamics " << with_dynamics << " m, proportional " << proportional
                                       << " m");
  CHECK(with_dynamics < 1e-6 * amplitude);
  CHECK(proportional > 0.1 * amplitude);  // ignoring the dynamics at 200 Hz costs > 10 %
}
