// make_integrator: dispatch by method and validation of the settings.
#include <doctest/doctest.h>

#include "framework/error.hpp"
#include "test_problems.hpp"

using namespace piezosim;
using piezosim::testing::Oscillator;

TEST_CASE("make_integrator: each method yields its integrator") {
  Oscillator osc(1.0);
  const std::pair<const char*, const char*> expected[] = {
      {"erk", "ERKStep"}, {"ark", "ARKStep implicit"}, {"mri", "MRIStep"}, {"rk4", "RK4"}};
  for (const auto& [method, prefix] : expected) {
    const auto& method_of_case =
        method;  // clang 14 (asan preset) cannot capture a structured binding
    CAPTURE(method_of_case);
    auto integrator = make_integrator(testing::accurate_settings(method), osc, 2, 1, {-1});
    REQUIRE(integrator != nullptr);
    CHECK(integrator->description().rfind(prefix, 0) == 0);
    CHECK(integrator->size() == 2);
  }
}

TEST_CASE("make_integrator: rejects invalid settings with an Error naming the problem") {
  Oscillator osc(1.0);
  auto attempt = [&](SolverSettings s, int size = 2, int roots = 0, std::vector<int> dirs = {}) {
    return [=, &osc] { make_integrator(s, osc, size, roots, dirs); };
  };
  SolverSettings good = testing::accurate_settings("erk");

  SolverSettings unknown = good;
  unknown.method = "euler";
  CHECK_THROWS_WITH_AS(attempt(unknown)(), doctest::Contains("unknown solver method 'euler'"),
                       Error);

  SolverSettings bad_tol = good;
  bad_tol.rtol = -1.0;
  CHECK_THROWS_WITH_AS(attempt(bad_tol)(), doctest::Contains("rtol and atol"), Error);
  bad_tol.rtol = 0.0;
  bad_tol.atol = 0.0;
  CHECK_THROWS_WITH_AS(attempt(bad_tol)(), doctest::Contains("rtol and atol"), Error);
  bad_tol = good;
  bad_tol.atol = std::nan("");
  CHECK_THROWS_WITH_AS(attempt(bad_tol)(), doctest::Contains("rtol and atol"), Error);

  SolverSettings bad_step = good;
  bad_step.max_step = -1e-3;
  CHECK_THROWS_WITH_AS(attempt(bad_step)(), doctest::Contains("max_step"), Error);
  SolverSettings bad_fast = good;
  bad_fast.fast_step = -1.0;
  CHECK_THROWS_WITH_AS(attempt(bad_fast)(), doctest::Contains("fast_step"), Error);
  SolverSettings bad_budget = good;
  bad_budget.max_internal_steps = 0;
  CHECK_THROWS_WITH_AS(attempt(bad_budget)(), doctest::Contains("max_internal_steps"), Error);

  CHECK_THROWS_WITH_AS(attempt(good, 0)(), doctest::Contains("at least one continuous state"),
                       Error);
  CHECK_THROWS_WITH_AS(attempt(good, 2, 2, {1})(), doctest::Contains("1 root directions for 2"),
                       Error);
  CHECK_THROWS_WITH_AS(attempt(good, 2, 1, {2})(), doctest::Contains("root direction 2"), Error);
  CHECK_NOTHROW(attempt(good, 2, 1, {})());  // empty directions = both
}
