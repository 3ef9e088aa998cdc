// The engine allocates nothing per instant or per step (issue #5): a run ten times longer makes
// exactly as many heap allocations (setup, solver creation, the instant plans of the first hits)
// as a short one. The counting operator new is the test binary's
// (tests/support/allocation_counter.cpp).
#include <doctest/doctest.h>

#include "support/allocation_counter.hpp"
#include "support/run_scenario.hpp"

using namespace piezosim;

namespace {

/// Allocations made by Simulator::run (without a log file) for `text` with t_end = `t_end`.
std::int64_t run_allocations(const std::string& text, const std::string& t_end) {
  const Scenario sc = parse_scenario(text, "alloc.toml", {"simulation.t_end=" + t_end});
  auto diagram = Diagram::build(sc);
  Simulator sim(*diagram, sc);
  const testing::AllocationCounter allocations;
  const RunResult r = sim.run(nullptr);
  const std::int64_t count = allocations.count();
  REQUIRE(r.status == RunResult::Status::kCompleted);
  return count;
}

const char* const kLoop = R"(
[simulation]
t_end = 0.01
[solver]
%SOLVER%
[[block]]
name = "ref"
type = "trajectory.sine"
amplitude = 15e-6
frequency = 50.0
[[block]]
name = "slow"
type = "trajectory.step"
time = 2e-3
final = 1e-6
[[block]]
name = "r"
type = "math.sum"
signs = "++"
[[block]]
name = "pid"
type = "control.pid"
period = 50e-6
kp = 2e5
ki = 5e8
[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
gain = 1e-6
[[block]]
name = "err"
type = "metrics.tracking_error"
[connections]
r.u1 = "ref.y"
r.u2 = "slow.y"
pid.r = "r.y"
pid.y = "stage.y"
stage.u = "pid.u"
err.r = "r.y"
err.y = "stage.y"
[log]
period = 1e-5
)";

std::string loop(const std::string& solver) {
  std::string text = kLoop;
  text.replace(text.find("%SOLVER%"), 8, solver);
  return text;
}

}  // namespace

TEST_CASE("engine allocation: nothing per instant, per step or per dense row") {
  for (const char* solver : {"method = \"erk\"",                        // exact plant
                             "method = \"erk\"\nexact_linear = false",  // ERK, dense rows
                             "method = \"erk\"\nexact_linear = false\ndense_output = false",
                             "method = \"rk4\"\nmax_step = 5e-6\nexact_linear = false"}) {
    CAPTURE(solver);
    const std::int64_t short_run = run_allocations(loop(solver), "0.01");
    const std::int64_t long_run = run_allocations(loop(solver), "0.1");
    CHECK(long_run == short_run);
  }
}
