// mri: MRIStep with an explicit fast ARKStep — accuracy of the split, fixed fast steps, the
// partition mask, and its settings requirements.
#include <doctest/doctest.h>

#include <cmath>

#include "framework/error.hpp"
#include "test_problems.hpp"

using namespace piezosim;
using piezosim::testing::LambdaProblem;
using piezosim::testing::Oscillator;

TEST_CASE("mri: split oscillator (position slow, velocity fast) matches cos/sin") {
  Oscillator osc(2.0 * M_PI);
  auto integrator = make_integrator(testing::accurate_settings("mri"), osc, 2, 0, {});
  const double x0[] = {1.0, 0.5};
  integrator->initialize(0.0, x0);
  REQUIRE(integrator->advance(2.75, false) == AdvanceOutcome::kReachedStop);
  CHECK(integrator->time() == 2.75);
  CHECK(testing::relative_error(integrator->state(), osc.exact(2.75, 1.0, 0.5)) < 1e-7);
  // Fixed slow steps of 1 ms over 2.75 s.
  CHECK(integrator->stats().steps == doctest::Approx(2750).epsilon(0.01));
}

TEST_CASE("mri: fixed fast steps") {
  Oscillator osc(2.0 * M_PI);
  SolverSettings s = testing::accurate_settings("mri");
  s.fast_step = 1e-4;
  auto integrator = make_integrator(s, osc, 2, 0, {});
  const double x0[] = {1.0, 0.0};
  integrator->initialize(0.0, x0);
  integrator->advance(1.0, false);
  CHECK(testing::relative_error(integrator->state(), osc.exact(1.0, 1.0, 0.0)) < 1e-7);
  CHECK(integrator->description().find("fixed step 0.0001 s") != std::string::npos);
}

TEST_CASE("mri: fast_mask zeroes the other partition for a problem that ignores it") {
  // A problem that always returns the full derivative: without the mask both partitions would
  // integrate everything, doubling the speed of the oscillation.
  const double omega = 2.0 * M_PI;
  LambdaProblem careless([omega](double, const double* x, double* dxdt, Partition) {
    dxdt[0] = x[1];
    dxdt[1] = -omega * omega * x[0];
  });
  SolverSettings s = testing::accurate_settings("mri");
  s.fast_mask = {false, true};
  auto integrator = make_integrator(s, careless, 2, 0, {});
  const double x0[] = {1.0, 0.0};
  integrator->initialize(0.0, x0);
  integrator->advance(0.6, false);
  CHECK(testing::relative_error(integrator->state(), Oscillator(omega).exact(0.6, 1.0, 0.0)) <
        1e-7);
}

TEST_CASE("mri: settings it requires") {
  Oscillator osc(1.0);
  SolverSettings s = testing::accurate_settings("mri");
  s.max_step = 0.0;
  CHECK_THROWS_WITH_AS(make_integrator(s, osc, 2, 0, {}),
                       doctest::Contains("mri needs max_step > 0"), Error);
  s.max_step = 1e-3;
  s.fast_mask = {true};
  CHECK_THROWS_WITH_AS(make_integrator(s, osc, 2, 0, {}), doctest::Contains("fast_mask"), Error);
}

TEST_CASE("mri: description names both levels") {
  Oscillator osc(1.0);
  auto integrator = make_integrator(testing::accurate_settings("mri"), osc, 2, 0, {});
  const std::string d = integrator->description();
  CHECK(d.find("MRIStep (SUNDIALS 6.") == 0);
  CHECK(d.find("slow step 0.001 s") != std::string::npos);
  CHECK(d.find("rtol=1e-10") != std::string::npos);
}

TEST_CASE("mri: with fixed steps at both levels a NaN is still reported, not returned") {
  // Nothing rejects a fixed step, so ARKODE itself would hand back the NaN as a success.
  LambdaProblem problem([](double, const double* x, double* dxdt, Partition part) {
    const double slope = x[0] < 0.75 ? std::nan("") : -x[0];
    dxdt[0] = part == Partition::kSlow ? slope : 0.0;
    dxdt[1] = part == Partition::kFast ? -x[1] : 0.0;
  });
  SolverSettings s = testing::accurate_settings("mri");
  s.fast_step = 1e-4;
  s.fast_mask = {false, true};
  auto integrator = make_integrator(s, problem, 2, 0, {});
  const double x0[] = {1.0, 1.0};
  integrator->initialize(0.0, x0);
  try {
    for (int k = 1; k <= 100; ++k) integrator->advance(0.01 * k, false);
    FAIL("expected a SolverError");
  } catch (const SolverError& e) {
    CHECK(e.flag_name() == "NONFINITE_STATE");
    CHECK(e.call() == "MRIStepEvolve");
    CHECK(e.time() == doctest::Approx(std::log(1.0 / 0.75)).epsilon(0.05));
  }
}
