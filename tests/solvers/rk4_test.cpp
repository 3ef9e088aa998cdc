// rk4: classical fixed-step Runge–Kutta — order, exact landing on t_stop, root location.
#include <doctest/doctest.h>

#include <cmath>

#include "framework/error.hpp"
#include "test_problems.hpp"

using namespace piezosim;
using piezosim::testing::FallingBall;
using piezosim::testing::LambdaProblem;
using piezosim::testing::Oscillator;

namespace {

SolverSettings rk4(double h) {
  SolverSettings s;
  s.method = "rk4";
  s.max_step = h;
  return s;
}

double oscillator_error(double h) {
  Oscillator osc(2.0 * M_PI);
  auto integrator = make_integrator(rk4(h), osc, 2, 0, {});
  const double x0[] = {1.0, 0.5};
  integrator->initialize(0.0, x0);
  integrator->advance(1.0, false);
  return testing::relative_error(integrator->state(), osc.exact(1.0, 1.0, 0.5));
}

}  // namespace

TEST_CASE("rk4: harmonic oscillator matches cos/sin") {
  Oscillator osc(2.0 * M_PI);
  auto integrator = make_integrator(rk4(1e-3), osc, 2, 0, {});
  const double x0[] = {1.0, 0.5};
  integrator->initialize(0.0, x0);
  REQUIRE(integrator->advance(2.75, false) == AdvanceOutcome::kReachedStop);
  CHECK(testing::relative_error(integrator->state(), osc.exact(2.75, 1.0, 0.5)) < 1e-7);
  CHECK(integrator->stats().steps == 2750);
  CHECK(integrator->stats().rhs_evals == 4 * 2750);
}

TEST_CASE("rk4: global error is fourth order in h") {
  const double coarse = oscillator_error(0.02);
  const double fine = oscillator_error(0.01);
  CHECK(coarse / fine == doctest::Approx(16.0).epsilon(0.1));
}

TEST_CASE("rk4: the last step is shortened onto t_stop") {
  // x' = 1: every step is exact, so the state tells the total length integrated.
  LambdaProblem ramp([](double, const double*, double* dxdt, Partition) { dxdt[0] = 1.0; });
  auto integrator = make_integrator(rk4(1e-3), ramp, 1, 0, {});
  const double x0[] = {0.0};
  integrator->initialize(0.0, x0);
  CHECK(integrator->advance(0.0025, false) == AdvanceOutcome::kReachedStop);
  CHECK(integrator->time() == 0.0025);
  CHECK(integrator->state()[0] == doctest::Approx(0.0025).epsilon(1e-14));
  CHECK(integrator->stats().steps == 3);  // 1 ms, 1 ms, 0.5 ms

  // A remainder within rounding of h is one step, not a step plus a sliver.
  integrator->reset(0.0, x0);
  CHECK(integrator->advance(0.003, false) == AdvanceOutcome::kReachedStop);
  CHECK(integrator->stats().steps == 6);
}

TEST_CASE("rk4: falling ball hits the floor at sqrt(2h/g)") {
  FallingBall ball;
  const double height = 10.0;
  const double expected = std::sqrt(2.0 * height / FallingBall::kGravity);
  auto integrator = make_integrator(rk4(0.01), ball, 2, 1, {});
  const double x0[] = {height, 0.0};
  integrator->initialize(0.0, x0);
  REQUIRE(integrator->advance(5.0, false) == AdvanceOutcome::kRoot);
  CHECK(std::abs(integrator->time() - expected) < 1e-9);
  CHECK(std::abs(integrator->state()[0]) < 1e-8);
  int fired = 0;
  integrator->root_info(&fired);
  CHECK(fired == -1);
  CHECK(integrator->stats().root_events == 1);

  SUBCASE("bounce: reset with reversed velocity, the next impact is 2 t_root later") {
    const double bounced[] = {0.0, -integrator->state()[1]};
    integrator->reset(integrator->time(), bounced);
    REQUIRE(integrator->advance(5.0, false) == AdvanceOutcome::kRoot);
    CHECK(std::abs(integrator->time() - 3.0 * expected) < 1e-9);
    CHECK(integrator->stats().root_events == 2);
  }
  SUBCASE("continuing without a reset does not fire again") {
    CHECK(integrator->advance(5.0, false) == AdvanceOutcome::kReachedStop);
    CHECK(integrator->time() == 5.0);
  }
}

TEST_CASE("rk4: a transcendental root is located to the accuracy of the RK4 step") {
  Oscillator osc(2.0 * M_PI);  // x = cos(2πt): first root at t = 0.25
  auto integrator = make_integrator(rk4(2e-3), osc, 2, 1, {});
  const double x0[] = {1.0, 0.0};
  integrator->initialize(0.0, x0);
  REQUIRE(integrator->advance(1.0, false) == AdvanceOutcome::kRoot);
  // RK4's phase error, (ωh)⁴·ωt/120 ≈ 3e-10 rad, moves the root by ≈ 5e-11 s; the root finder
  // must not add to that.
  CHECK(std::abs(integrator->time() - 0.25) < 1e-10);
}

TEST_CASE("rk4: direction filtering and root_info with two functions") {
  // g0 = x (falling crossing at sqrt(2h/g)), g1 = x - 5 (falls through 5 m earlier).
  struct TwoGuards : FallingBall {
    void roots(double, const double* x, double* g) override {
      g[0] = x[0];
      g[1] = x[0] - 5.0;
    }
  } ball;
  const double x0[] = {10.0, 0.0};
  const double g = FallingBall::kGravity;

  SUBCASE("both enabled: the earlier crossing (g1) fires alone") {
    auto integrator = make_integrator(rk4(0.01), ball, 2, 2, {0, 0});
    integrator->initialize(0.0, x0);
    REQUIRE(integrator->advance(5.0, false) == AdvanceOutcome::kRoot);
    CHECK(std::abs(integrator->time() - std::sqrt(2.0 * 5.0 / g)) < 1e-9);
    int fired[2] = {9, 9};
    integrator->root_info(fired);
    CHECK(fired[0] == 0);
    CHECK(fired[1] == -1);
  }
  SUBCASE("rising only: no falling crossing is reported") {
    auto integrator = make_integrator(rk4(0.01), ball, 2, 2, {+1, +1});
    integrator->initialize(0.0, x0);
    CHECK(integrator->advance(5.0, false) == AdvanceOutcome::kReachedStop);
    CHECK(integrator->stats().root_events == 0);
  }
  SUBCASE("g1 rising only: g0 falling fires, g1 is skipped") {
    auto integrator = make_integrator(rk4(0.01), ball, 2, 2, {0, +1});
    integrator->initialize(0.0, x0);
    REQUIRE(integrator->advance(5.0, false) == AdvanceOutcome::kRoot);
    CHECK(std::abs(integrator->time() - std::sqrt(2.0 * 10.0 / g)) < 1e-9);
    int fired[2] = {9, 9};
    integrator->root_info(fired);
    CHECK(fired[0] == -1);
    CHECK(fired[1] == 0);
  }
}

TEST_CASE("rk4: settings it requires and its step budget") {
  FallingBall ball;
  CHECK_THROWS_WITH_AS(make_integrator(rk4(0.0), ball, 2, 0, {}),
                       doctest::Contains("rk4 needs max_step > 0"), Error);
  SolverSettings s = rk4(1e-3);
  s.max_internal_steps = 10;
  auto integrator = make_integrator(s, ball, 2, 0, {});
  const double x0[] = {10.0, 0.0};
  integrator->initialize(0.0, x0);
  CHECK(integrator->advance(0.01, false) == AdvanceOutcome::kReachedStop);  // exactly 10 steps
  try {
    integrator->advance(0.0215, false);
    FAIL("expected a SolverError");
  } catch (const SolverError& e) {
    CHECK(e.flag_name() == "RK4_TOO_MUCH_WORK");
    CHECK(e.time() == doctest::Approx(0.02));
  }
  CHECK(integrator->description() == "RK4 (classical Runge-Kutta, fixed step h=0.001 s)");
}
