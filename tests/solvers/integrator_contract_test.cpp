// The Integrator contract the engine relies on, checked for every method: exact stop times,
// one-step mode, reset, exception propagation and solver failures.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <typeinfo>

#include "framework/error.hpp"
#include "test_problems.hpp"

using namespace piezosim;
using piezosim::testing::LambdaProblem;
using piezosim::testing::Oscillator;

namespace {

// x' = -x; for mri the whole (1-entry) state is slow and the fast RHS is zero.
LambdaProblem make_decay() {
  return LambdaProblem([](double, const double* x, double* dxdt, Partition part) {
    dxdt[0] = part == Partition::kFast ? 0.0 : -x[0];
  });
}

}  // namespace

TEST_CASE("contract: advance stops bitwise on t_stop") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    Oscillator osc(3.0);
    auto integrator = make_integrator(testing::accurate_settings(method), osc, 2, 0, {});
    const double x0[] = {1.0, 0.0};
    integrator->initialize(0.0, x0);
    for (int k = 1; k <= 9; ++k) {
      const double t_stop = k / 3.0;  // not representable: exactness cannot come from luck
      REQUIRE(integrator->advance(t_stop, false) == AdvanceOutcome::kReachedStop);
      CHECK(integrator->time() == t_stop);
    }
    CHECK(testing::relative_error(integrator->state(), osc.exact(3.0, 1.0, 0.0)) < 1e-7);
  }
}

TEST_CASE("contract: a 20 kHz loop of reset + advance lands on every sample time") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    Oscillator osc(2.0 * M_PI * 50.0);  // 50 Hz
    SolverSettings s = testing::accurate_settings(method);
    if (method == "rk4" || method == "mri") s.max_step = 1e-5;
    auto integrator = make_integrator(s, osc, 2, 0, {});
    const double x0[] = {1.0, 0.0};
    integrator->initialize(0.0, x0);
    const double period = 50e-6;
    bool exact = true;
    for (int k = 1; k <= 400; ++k) {  // 20 ms = one full 50 Hz cycle
      const double t_stop = k * period;
      integrator->reset(integrator->time(), integrator->state());
      if (integrator->advance(t_stop, false) != AdvanceOutcome::kReachedStop ||
          integrator->time() != t_stop) {
        exact = false;
      }
    }
    CHECK(exact);
    CHECK(integrator->stats().resets == 400);
    CHECK(testing::relative_error(integrator->state(), osc.exact(0.02, 1.0, 0.0)) < 1e-7);
  }
}

TEST_CASE("contract: one_step mode returns kStep before t_stop, then kReachedStop") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    Oscillator osc(2.0);
    SolverSettings s = testing::accurate_settings(method);
    s.max_step = 0.01;
    auto integrator = make_integrator(s, osc, 2, 0, {});
    const double x0[] = {1.0, 0.0};
    integrator->initialize(0.0, x0);
    int steps = 0;
    double previous = 0.0;
    AdvanceOutcome outcome = AdvanceOutcome::kStep;
    while (steps < 10000 && (outcome = integrator->advance(1.05, true)) == AdvanceOutcome::kStep) {
      ++steps;
      CHECK(integrator->time() > previous);
      CHECK(integrator->time() < 1.05);
      previous = integrator->time();
    }
    CHECK(outcome == AdvanceOutcome::kReachedStop);
    CHECK(integrator->time() == 1.05);
    CHECK(steps >= 100);  // max_step 0.01 over 1.05 s: at least 100 steps before the last
    CHECK(testing::relative_error(integrator->state(), osc.exact(1.05, 1.0, 0.0)) < 1e-7);
  }
}

TEST_CASE("contract: t_stop equal to the current time, or one ulp ahead of it") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    auto decay = make_decay();
    auto integrator = make_integrator(testing::accurate_settings(method), decay, 1, 0, {});
    const double x0[] = {1.0};
    integrator->initialize(1.0, x0);
    CHECK(integrator->advance(1.0, false) == AdvanceOutcome::kReachedStop);
    CHECK(integrator->time() == 1.0);
    const double next = std::nextafter(1.0, 2.0);
    CHECK(integrator->advance(next, false) == AdvanceOutcome::kReachedStop);
    CHECK(integrator->time() == next);
    CHECK(integrator->state()[0] == doctest::Approx(1.0));
    // the same right after a reset (no step size yet)
    integrator->reset(2.0, x0);
    const double next2 = std::nextafter(2.0, 3.0);
    CHECK(integrator->advance(next2, false) == AdvanceOutcome::kReachedStop);
    CHECK(integrator->time() == next2);
    CHECK(integrator->advance(3.0, false) == AdvanceOutcome::kReachedStop);
    CHECK(integrator->state()[0] == doctest::Approx(std::exp(-1.0)).epsilon(1e-8));
  }
}

TEST_CASE("contract: reset restarts from the new state and is counted") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    auto decay = make_decay();
    auto integrator = make_integrator(testing::accurate_settings(method), decay, 1, 0, {});
    const double x0[] = {1.0};
    integrator->initialize(0.0, x0);
    integrator->advance(1.0, false);
    CHECK(integrator->state()[0] == doctest::Approx(std::exp(-1.0)).epsilon(1e-8));
    CHECK(integrator->stats().resets == 0);

    const double jumped[] = {2.0};
    integrator->reset(1.0, jumped);
    CHECK(integrator->time() == 1.0);
    CHECK(integrator->state()[0] == 2.0);
    integrator->advance(2.0, false);
    CHECK(integrator->state()[0] == doctest::Approx(2.0 * std::exp(-1.0)).epsilon(1e-8));
    CHECK(integrator->stats().resets == 1);
    CHECK(integrator->stats().steps > 0);

    // A reset may also move time backwards (the engine re-runs an interval).
    integrator->reset(0.0, x0);
    integrator->advance(0.5, false);
    CHECK(integrator->state()[0] == doctest::Approx(std::exp(-0.5)).epsilon(1e-8));
    CHECK(integrator->stats().resets == 2);
  }
}

TEST_CASE("contract: an exception thrown by the RHS propagates out of advance") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    LambdaProblem problem([](double t, const double* x, double* dxdt, Partition part) {
      if (t > 0.25) throw std::runtime_error("model exploded");
      dxdt[0] = part == Partition::kFast ? 0.0 : -x[0];
    });
    auto integrator = make_integrator(testing::accurate_settings(method), problem, 1, 0, {});
    const double x0[] = {1.0};
    integrator->initialize(0.0, x0);
    bool caught = false;
    try {
      integrator->advance(1.0, false);
    } catch (const std::exception& e) {
      caught = true;
      CHECK(typeid(e) == typeid(std::runtime_error));  // not wrapped into a SolverError
      CHECK(std::string(e.what()) == "model exploded");
    }
    CHECK(caught);
    // time() is where ARKODE gave up (possibly a stage time), the state its last accepted one.
    CHECK(integrator->time() < 0.3);
    CHECK(integrator->state()[0] >= std::exp(-0.3));
    CHECK(integrator->state()[0] < 1.0);

    // The integrator stays usable after a reset.
    integrator->reset(0.0, x0);
    CHECK(integrator->advance(0.2, false) == AdvanceOutcome::kReachedStop);
    CHECK(integrator->state()[0] == doctest::Approx(std::exp(-0.2)).epsilon(1e-8));
  }
}

TEST_CASE("contract: an exception thrown by a root function propagates out of advance") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    struct Thrower : OdeProblem {
      void rhs(double, const double* x, double* dxdt, Partition part) override {
        dxdt[0] = part == Partition::kFast ? 0.0 : -x[0];
      }
      void roots(double t, const double*, double* g) override {
        if (t > 0.5) throw std::logic_error("bad guard");
        g[0] = 1.0;
      }
    } problem;
    auto integrator = make_integrator(testing::accurate_settings(method), problem, 1, 1, {});
    const double x0[] = {1.0};
    integrator->initialize(0.0, x0);
    CHECK_THROWS_AS(integrator->advance(1.0, false), std::logic_error);
  }
}

TEST_CASE("contract: a NaN derivative raises SolverError, not a crash") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    // NaN once the state leaves the model's domain (x < 0.75, reached at t = 0.288).
    LambdaProblem problem([](double, const double* x, double* dxdt, Partition part) {
      const double slope = x[0] < 0.75 ? std::numeric_limits<double>::quiet_NaN() : -x[0];
      dxdt[0] = part == Partition::kFast ? 0.0 : slope;
    });
    SolverSettings s = testing::accurate_settings(method);
    // ARKStep may creep up to the domain boundary in steps below the rounding of t until the
    // step budget runs out (ARK_TOO_MUCH_WORK); keep that budget small here.
    s.max_internal_steps = 20000;
    auto integrator = make_integrator(s, problem, 1, 0, {});
    const double x0[] = {1.0};
    integrator->initialize(0.0, x0);
    bool caught = false;
    try {
      integrator->advance(1.0, false);
    } catch (const SolverError& e) {
      caught = true;
      CHECK_FALSE(e.flag_name().empty());
      CHECK_FALSE(e.call().empty());
      CHECK(e.time() == doctest::Approx(std::log(1.0 / 0.75)).epsilon(0.02));
      CHECK(std::string(e.what()).find(e.flag_name()) != std::string::npos);
    }
    CHECK(caught);
  }
}

TEST_CASE("contract: a solution that blows up in finite time raises SolverError") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    // x' = x², x(0) = 1: x = 1/(1 - t) is infinite at t = 1.
    LambdaProblem problem([](double, const double* x, double* dxdt, Partition part) {
      dxdt[0] = part == Partition::kFast ? 0.0 : x[0] * x[0];
    });
    SolverSettings s = testing::accurate_settings(method);
    s.max_internal_steps = 20000;
    auto integrator = make_integrator(s, problem, 1, 0, {});
    const double x0[] = {1.0};
    integrator->initialize(0.0, x0);
    bool caught = false;
    try {
      integrator->advance(2.0, false);
    } catch (const SolverError& e) {
      caught = true;
      CHECK_FALSE(e.flag_name().empty());
      CHECK(e.time() > 0.9);
      CHECK(e.time() < 1.01);  // the fixed-step methods overshoot the singularity by a step or two
    }
    CHECK(caught);
  }
}

TEST_CASE("contract: advance before initialize or backwards in time is a logic error") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    auto decay = make_decay();
    auto integrator = make_integrator(testing::accurate_settings(method), decay, 1, 0, {});
    CHECK_THROWS_AS(integrator->advance(1.0, false), Error);
    const double x0[] = {1.0};
    integrator->initialize(1.0, x0);
    CHECK_THROWS_AS(integrator->advance(0.5, false), Error);
    CHECK_THROWS_AS(integrator->advance(std::nan(""), false), Error);
  }
}

TEST_CASE("contract: stats().rhs_evals counts every call of the RHS") {
  for (const auto& method : testing::all_methods()) {
    CAPTURE(method);
    const double omega = 3.0;
    LambdaProblem problem(
        [omega](double, const double* x, double* dxdt, Partition part) {
          dxdt[0] = part == Partition::kFast ? 0.0 : x[1];
          dxdt[1] = part == Partition::kSlow ? 0.0 : -omega * omega * x[0];
        },
        [](double, const double* x, double* g) { g[0] = x[0]; });
    SolverSettings s = testing::accurate_settings(method);
    s.rtol = 1e-6;
    s.atol = 1e-8;
    auto integrator = make_integrator(s, problem, 2, 1, {});
    const double x0[] = {1.0, 0.0};
    integrator->initialize(0.0, x0);
    int roots = 0;
    for (int k = 1; k <= 20; ++k) {
      while (integrator->advance(0.1 * k, false) == AdvanceOutcome::kRoot) {
        ++roots;
        integrator->reset(integrator->time(), integrator->state());
      }
    }
    CHECK(roots == 2);  // cos(3t) crosses zero at π/6 and π/2 within 2 s
    const SolverStats st = integrator->stats();
    CHECK(st.rhs_evals == problem.rhs_calls);
    CHECK(st.root_events == 2);
    CHECK(st.resets == 2);
    CHECK(st.steps > 0);
  }
}
