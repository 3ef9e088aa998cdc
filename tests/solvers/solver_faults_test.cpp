// Solver faults (issue 15): each is a run failure with bounded work and a message that says
// what happened and what to change, never a hang or a crash.
#include <doctest/doctest.h>

#include <string>

#include "support/run_scenario.hpp"

namespace {

using piezosim::RunResult;
using piezosim::testing::run_text;

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string with_method(std::string text, const std::string& method) {
  const std::string erk = "method = \"erk\"";
  text.replace(text.find(erk), erk.size(), "method = \"" + method + "\"");
  return text;
}

const std::string kStiff =
    R"(# A stiff plant (modes at -1 and -1e7 1/s) driven through a nonlinearity, so that the solver
# integrates it: erk's stable step is ~3e-7 s, far below what accuracy needs.
[simulation]
t_end = 1.0
[solver]
method = "erk"
max_internal_steps = 20000
[[block]]
name = "ref"
type = "trajectory.sine"
amplitude = 1.0
frequency = 1.0
[[block]]
name = "shape"
type = "math.expression"
expression = "u1^3"
[[block]]
name = "plant"
type = "plant.state_space"
A = [[-1.0, 0.0], [0.0, -1e7]]
B = [[1.0], [1e7]]
C = [[1.0, 1.0]]
[connections]
shape.u1 = "ref.y"
plant.u = "shape.y"
[log]
signals = ["plant.y"]
period = 1.0    # rows at 0 and t_end only: the solver takes [0, 1] s in one call
)";

const std::string kChatter =
    R"(# A relay with no hysteresis (off = on) in a loop that reverses at its switching point:
# x' = relay(x), on (−1) for x ≥ 0, off (+1) below: x reaches 0 at t = 0.5 s and chatters there.
[simulation]
t_end = 1.0
[solver]
method = "erk"
[[block]]
name = "x"
type = "math.integrator"
initial = 0.5
[[block]]
name = "relay"
type = "math.relay"
on = 0.0
off = 0.0
on_value = -1.0
off_value = 1.0
[connections]
x.u = "relay.y"
relay.u = "x.y"
)";

const std::string kBlowUp =
    R"(# x' = x^2, x(0) = 1: x = 1/(1 - t) has a singularity at t = 1 s; the step size shrinks to nothing.
[simulation]
t_end = 2.0
[solver]
method = "erk"
[[block]]
name = "x"
type = "math.integrator"
initial = 1.0
[[block]]
name = "sq"
type = "math.expression"
expression = "u1^2"
[connections]
x.u = "sq.y"
sq.u1 = "x.y"
)";

}  // namespace

TEST_CASE("solver faults: a stiff problem given to erk runs out of steps, the message names ark") {
  const auto run = run_text(kStiff);
  const RunResult& r = run->result;
  CAPTURE(r.message);
  CHECK(r.status == RunResult::Status::kFailed);
  CHECK(has(r.message, "ERKStepEvolve"));
  CHECK(has(r.message, "ARK_TOO_MUCH_WORK"));
  CHECK(has(r.message, "probably stiff"));
  CHECK(has(r.message, "method = \"ark\""));
  // Bounded work: the step budget, not the horizon, ended it.
  CHECK(r.stats.t_reached < 0.1);
  // What the message recommends works: the implicit method takes the same scenario to t_end.
  const auto ark = run_text(with_method(kStiff, "ark"));
  CAPTURE(ark->result.message);
  CHECK(ark->result.status == RunResult::Status::kCompleted);
}

TEST_CASE("solver faults: a relay with no hysteresis chatters, the run fails naming it and t") {
  const auto run = run_text(kChatter);
  const RunResult& r = run->result;
  CAPTURE(r.message);
  CHECK(r.status == RunResult::Status::kFailed);
  CHECK(has(r.message, "block 'relay' (math.relay)"));
  CHECK(has(r.message, "zero crossings in a row"));
  CHECK(has(r.message, "at t = 0.5"));
  CHECK(has(r.message, "give it hysteresis"));
  // Bounded work: about kMaxChatter crossings, then the stop (x reaches 0 at t = 0.5 s).
  CHECK(r.stats.zero_crossings <= 1100);
  CHECK(r.stats.t_reached == doctest::Approx(0.5).epsilon(1e-9));
  // With hysteresis the same loop is a limit cycle: x between off and on, switching every
  // 0.2 s (slope ±1 across a band of 0.1).
  std::string banded = kChatter;
  banded.replace(banded.find("off = 0.0"), 9, "off = -0.1");
  banded.replace(banded.find("on = 0.0"), 8, "on = 0.1");
  const auto cycle = run_text(banded);
  CAPTURE(cycle->result.message);
  CHECK(cycle->result.status == RunResult::Status::kCompleted);
  CHECK(cycle->result.stats.zero_crossings >= 2);
}

TEST_CASE("solver faults: a finite-time blow-up stops with the block named, in bounded work") {
  for (const char* method : {"erk", "ark"}) {
    CAPTURE(method);
    const auto run = run_text(with_method(kBlowUp, method));
    const RunResult& r = run->result;
    CAPTURE(r.message);
    CHECK(r.status == RunResult::Status::kFailed);
    CHECK(has(r.message, "block 'x' (math.integrator)"));
    const bool said_why = has(r.message, "step size fell to its minimum") ||
                          has(r.message, "Newton iteration failed repeatedly");
    CHECK(said_why);
    // x = 1/(1 − t): the run stops at the singularity, t = 1 s, not at t_end = 2 s.
    CHECK(r.stats.t_reached == doctest::Approx(1.0).epsilon(1e-6));
  }
}

TEST_CASE("solver faults: a zero crossing exactly at a restart time is not lost") {
  // x = −0.25 + t reaches the relay's `on` (0) at t = 0.25 s, which is also a sample hit of
  // the ADC (a discrete change: the solver restarts there). ARKODE treats a root function that
  // is exactly zero at a restart as inactive (sundials#881-like edge): the relay must switch
  // on all the same, and stay on (x keeps rising).
  const std::string text = R"([simulation]
t_end = 0.5
[solver]
method = "erk"
[[block]]
name = "one"
type = "trajectory.constant"
value = 1.0
[[block]]
name = "x"
type = "math.integrator"
initial = -0.25
[[block]]
name = "relay"
type = "math.relay"
on = 0.0
off = -1.0
[[block]]
name = "adc"
type = "daq.sample_hold"
period = 0.25
[connections]
x.u = "one.y"
relay.u = "x.y"
adc.u = "x.y"
)";
  for (const char* method : {"erk", "ark"}) {
    CAPTURE(method);
    const auto run = run_text(with_method(text, method));
    CAPTURE(run->result.message);
    REQUIRE(run->result.status == RunResult::Status::kCompleted);
    CHECK(run->block("x").outputs()[0].data[0] == doctest::Approx(0.25));
    CHECK(run->block("relay").outputs()[0].data[0] == 1.0);  // on_value
  }
}
