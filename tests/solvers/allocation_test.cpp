// advance() and reset() run once per 50 µs sample: they must not allocate. The counting
// operator new is the test binary's one (tests/support/allocation_counter.cpp).
#include <doctest/doctest.h>

#include "support/allocation_counter.hpp"
#include "test_problems.hpp"

using namespace piezosim;

TEST_CASE("allocation: the sample loop (reset + advance) allocates nothing") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    testing::Oscillator osc(2.0 * M_PI * 50.0);
    SolverSettings s = testing::accurate_settings(method);
    if (method == "rk4" || method == "mri") s.max_step = 1e-5;
    auto integrator = make_integrator(s, osc, 2, 1, {});
    const double x0[] = {1.0, 0.0};
    integrator->initialize(0.0, x0);
    integrator->advance(50e-6, false);  // first-call setup is allowed to allocate

    const testing::AllocationCounter allocations;
    int roots = 0;
    for (int k = 2; k <= 400; ++k) {
      integrator->reset(integrator->time(), integrator->state());
      AdvanceOutcome outcome;
      while ((outcome = integrator->advance(k * 50e-6, k % 2 == 0)) !=
             AdvanceOutcome::kReachedStop) {
        if (outcome == AdvanceOutcome::kRoot) ++roots;
      }
      (void)integrator->stats();
    }
    CHECK(allocations.count() == 0);
    CHECK(roots == 2);  // cos(2π·50 t) crosses zero at 5 ms and 15 ms: root paths were taken
  }
}
