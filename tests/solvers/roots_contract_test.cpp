// Zero crossings through the Integrator interface, for every method: location, direction,
// restart on the event, one-step mode, stop times before and after a crossing.
#include <doctest/doctest.h>

#include <cmath>

#include "test_problems.hpp"

using namespace piezosim;
using piezosim::testing::FallingBall;

namespace {

constexpr double kHeight = 10.0;
const double kImpact = std::sqrt(2.0 * kHeight / FallingBall::kGravity);

SolverSettings ball_settings(const std::string& method) {
  SolverSettings s = testing::accurate_settings(method);
  if (method == "rk4" || method == "mri") s.max_step = 0.01;
  return s;
}

}  // namespace

TEST_CASE("roots: a bouncing ball, restarted on each impact") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    FallingBall ball;
    auto integrator = make_integrator(ball_settings(method), ball, 2, 1, {});
    const double x0[] = {kHeight, 0.0};
    integrator->initialize(0.0, x0);
    for (int bounce = 0; bounce < 3; ++bounce) {
      CAPTURE(bounce);
      REQUIRE(integrator->advance(100.0, false) == AdvanceOutcome::kRoot);
      // Impacts at t_r, 3 t_r, 5 t_r: an elastic bounce retraces the fall.
      CHECK(std::abs(integrator->time() - (2 * bounce + 1) * kImpact) < 1e-9);
      int fired = 0;
      integrator->root_info(&fired);
      CHECK(fired == -1);
      const double bounced[] = {0.0, -integrator->state()[1]};
      integrator->reset(integrator->time(), bounced);
    }
    CHECK(integrator->stats().root_events == 3);
    CHECK(integrator->stats().resets == 3);
  }
}

TEST_CASE("roots: direction +1 ignores a falling crossing") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    FallingBall ball;
    auto integrator = make_integrator(ball_settings(method), ball, 2, 1, {+1});
    const double x0[] = {kHeight, 0.0};
    integrator->initialize(0.0, x0);
    CHECK(integrator->advance(3.0, false) == AdvanceOutcome::kReachedStop);
    CHECK(integrator->time() == 3.0);
    CHECK(integrator->state()[0] < 0.0);  // it did pass through the floor
  }
}

TEST_CASE("roots: a stop time before the crossing, then the crossing") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    FallingBall ball;
    auto integrator = make_integrator(ball_settings(method), ball, 2, 1, {});
    const double x0[] = {kHeight, 0.0};
    integrator->initialize(0.0, x0);
    const double before = kImpact - 1e-4;
    CHECK(integrator->advance(before, false) == AdvanceOutcome::kReachedStop);
    CHECK(integrator->time() == before);
    REQUIRE(integrator->advance(kImpact + 1.0, false) == AdvanceOutcome::kRoot);
    CHECK(std::abs(integrator->time() - kImpact) < 1e-9);
  }
}

TEST_CASE("roots: one_step mode reports the crossing, then continues stepping") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    FallingBall ball;
    auto integrator = make_integrator(ball_settings(method), ball, 2, 1, {});
    const double x0[] = {kHeight, 0.0};
    integrator->initialize(0.0, x0);
    AdvanceOutcome outcome;
    int guard = 0;
    while ((outcome = integrator->advance(3.0, true)) == AdvanceOutcome::kStep &&
           ++guard < 100000) {
    }
    REQUIRE(outcome == AdvanceOutcome::kRoot);
    CHECK(std::abs(integrator->time() - kImpact) < 1e-9);
    // Without a reset the integrator carries on past the floor, stepping in one_step mode.
    outcome = integrator->advance(3.0, true);
    CHECK(outcome != AdvanceOutcome::kRoot);
    CHECK(integrator->time() > kImpact);
    while (outcome == AdvanceOutcome::kStep && ++guard < 100000) {
      outcome = integrator->advance(3.0, true);
    }
    CHECK(outcome == AdvanceOutcome::kReachedStop);
    CHECK(integrator->time() == 3.0);
    CHECK(integrator->stats().root_events == 1);
  }
}

TEST_CASE("roots: a crossing inside an interval of a few ulps is still reported") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    // g = t - t_c with t_c two ulps after a restart at t = 1.
    const double t_c = std::nextafter(std::nextafter(1.0, 2.0), 2.0);
    testing::LambdaProblem problem(
        [](double, const double*, double* dxdt, Partition part) {
          dxdt[0] = part == Partition::kFast ? 0.0 : 1.0;
        },
        [t_c](double t, const double*, double* g) { g[0] = t - t_c; });
    auto integrator = make_integrator(ball_settings(method), problem, 1, 1, {});
    const double x0[] = {1.0};
    integrator->initialize(1.0, x0);
    const double t_stop = std::nextafter(t_c, 2.0);
    const AdvanceOutcome outcome = integrator->advance(t_stop, false);
    CHECK(outcome == AdvanceOutcome::kRoot);
    CHECK(integrator->time() >= t_c);
    CHECK(integrator->time() <= t_stop);
    int fired = 0;
    integrator->root_info(&fired);
    CHECK(fired == 1);
    CHECK(integrator->state()[0] == doctest::Approx(integrator->time()).epsilon(1e-15));
  }
}
