// erk: ERKStep Dormand–Prince — accuracy, zero crossings, statistics.
#include <doctest/doctest.h>

#include <cmath>

#include "test_problems.hpp"

using namespace piezosim;
using piezosim::testing::FallingBall;
using piezosim::testing::Oscillator;

TEST_CASE("erk: harmonic oscillator matches cos/sin") {
  Oscillator osc(2.0 * M_PI);  // period 1 s
  auto integrator = make_integrator(testing::accurate_settings("erk"), osc, 2, 0, {});
  const double x0[] = {1.0, 0.5};
  integrator->initialize(0.0, x0);
  REQUIRE(integrator->advance(2.75, false) == AdvanceOutcome::kReachedStop);
  CHECK(integrator->time() == 2.75);
  CHECK(testing::relative_error(integrator->state(), osc.exact(2.75, 1.0, 0.5)) < 1e-7);
}

TEST_CASE("erk: max_step bounds the internal step") {
  Oscillator osc(1.0);
  SolverSettings s = testing::accurate_settings("erk");
  s.rtol = 1e-3;
  s.atol = 1e-3;
  s.max_step = 0.01;
  auto integrator = make_integrator(s, osc, 2, 0, {});
  const double x0[] = {1.0, 0.0};
  integrator->initialize(0.0, x0);
  integrator->advance(1.0, false);
  // Loose tolerances alone would allow a handful of steps; the bound forces >= 100.
  CHECK(integrator->stats().steps >= 100);
}

TEST_CASE("erk: falling ball hits the floor at sqrt(2h/g)") {
  FallingBall ball;
  const double height = 10.0;
  const double expected = std::sqrt(2.0 * height / FallingBall::kGravity);
  auto integrator = make_integrator(testing::accurate_settings("erk"), ball, 2, 1, {});
  const double x0[] = {height, 0.0};
  integrator->initialize(0.0, x0);

  REQUIRE(integrator->advance(5.0, false) == AdvanceOutcome::kRoot);
  CHECK(std::abs(integrator->time() - expected) < 1e-9);
  CHECK(std::abs(integrator->state()[0]) < 1e-8);
  CHECK(integrator->state()[1] == doctest::Approx(-FallingBall::kGravity * expected));
  int fired = 0;
  integrator->root_info(&fired);
  CHECK(fired == -1);
  CHECK(integrator->stats().root_events == 1);

  SUBCASE("continuing without a reset does not report the same crossing again") {
    CHECK(integrator->advance(5.0, false) == AdvanceOutcome::kReachedStop);
    CHECK(integrator->time() == 5.0);
    CHECK(integrator->state()[0] ==
          doctest::Approx(height - 0.5 * FallingBall::kGravity * 25.0).epsilon(1e-9));
  }
  SUBCASE("a stop time inside the step that found the root is served exactly") {
    const double t_stop = integrator->time() + 1e-6;
    CHECK(integrator->advance(t_stop, false) == AdvanceOutcome::kReachedStop);
    CHECK(integrator->time() == t_stop);
    CHECK(integrator->state()[1] == doctest::Approx(-FallingBall::kGravity * t_stop).epsilon(1e-9));
  }
}

TEST_CASE("erk: root direction +1 ignores the falling crossing") {
  FallingBall ball;
  auto integrator = make_integrator(testing::accurate_settings("erk"), ball, 2, 1, {+1});
  const double x0[] = {10.0, 0.0};
  integrator->initialize(0.0, x0);
  CHECK(integrator->advance(3.0, false) == AdvanceOutcome::kReachedStop);
  CHECK(integrator->time() == 3.0);
  CHECK(integrator->stats().root_events == 0);
}

TEST_CASE("erk: rising crossing fires with direction +1, root_info says +1") {
  FallingBall ball;
  auto integrator = make_integrator(testing::accurate_settings("erk"), ball, 2, 1, {+1});
  const double x0[] = {-1.0, 10.0};  // below the floor, thrown up: x = -1 + 10 t - g t²/2
  integrator->initialize(0.0, x0);
  REQUIRE(integrator->advance(1.0, false) == AdvanceOutcome::kRoot);
  const double g = FallingBall::kGravity;
  const double expected = (10.0 - std::sqrt(100.0 - 2.0 * g)) / g;
  CHECK(std::abs(integrator->time() - expected) < 1e-9);
  int fired = 0;
  integrator->root_info(&fired);
  CHECK(fired == 1);
}

TEST_CASE("erk: description and statistics") {
  Oscillator osc(1.0);
  auto integrator = make_integrator(testing::accurate_settings("erk"), osc, 2, 0, {});
  CHECK(integrator->description().find("ERKStep (SUNDIALS 6.") == 0);
  CHECK(integrator->description().find("Dormand-Prince") != std::string::npos);
  CHECK(integrator->description().find("rtol=1e-10") != std::string::npos);
  const double x0[] = {1.0, 0.0};
  integrator->initialize(0.0, x0);
  integrator->advance(1.0, false);
  const SolverStats s = integrator->stats();
  CHECK(s.steps > 10);
  // Dormand–Prince is FSAL with 7 stages: 6 new RHS values per attempted step plus start-up.
  CHECK(s.rhs_evals >= 6 * s.steps);
  CHECK(s.rhs_evals <= 6 * (s.steps + s.failed_steps) + 4);
  CHECK(s.resets == 0);
  CHECK(s.linear_setups == 0);
  CHECK(integrator->size() == 2);
}
