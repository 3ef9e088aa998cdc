// The engine allocates nothing per instant or per step (issue #5): a run ten times longer makes
// exactly as many heap allocations (setup, solver creation, the instant plans of the first hits)
// as a short one. The counting operator new is the test binary's
// (tests/support/allocation_counter.cpp).
#include <doctest/doctest.h>

#include "support/allocation_counter.hpp"
#include "support/pid_loop_fixture.hpp"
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

std::string loop(const std::string& solver) {
  using testing::pid_loop_block;
  return testing::PidLoop{
      .solver = solver,
      .reference = "amplitude = 15e-6\nfrequency = 50.0",
      .gains = "kp = 2e5\nki = 5e8",
      .stage = "wn = 2700.0\nzeta = 0.3\ngain = 1e-6",
      .blocks = pid_loop_block("slow", "trajectory.step", "time = 2e-3\nfinal = 1e-6") +
                pid_loop_block("r", "math.sum", "signs = \"++\"") +
                pid_loop_block("err", "metrics.tracking_error"),
      .setpoint = "r.y",
      .connections = "r.u1 = \"ref.y\"\nr.u2 = \"slow.y\"\nerr.r = \"r.y\"\nerr.y = \"stage.y\"",
      .log = "period = 1e-5"}
      .text();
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
