#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "support/block_harness.hpp"
#include "support/run_scenario.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
}  // namespace

TEST_CASE("math.rate_limiter: discrete, y_k = y_{k−1} + clamp(u_k − y_{k−1}, −F·T, R·T)") {
  // T = 1/4 s, R = 2/s, F = 4/s: steps of at most +0.5 and −1 per hit.
  BlockHarness h("math.rate_limiter", {{"period", 0.25}, {"rising", 2.0}, {"falling", 4.0}});
  const std::vector<double> u{0.0, 3.0, 3.0, 3.0, 0.2, 0.2, 0.2, 0.3};
  const std::vector<double> y{0.0, 0.5, 1.0, 1.5, 0.5, 0.2, 0.2, 0.3};
  for (std::size_t k = 0; k < u.size(); ++k) {
    h.set_input("u", u[k]);
    h.hit(0.25 * static_cast<double>(k));
    CHECK(h.out("y") == y[k]);
  }
}

TEST_CASE("math.rate_limiter: continuous, a steep ramp slews at the limit, a slow one passes") {
  // u = 10·t up to t = 1, then held at 10; R = 4/s: y = 4·t until y reaches u (never, before
  // t = 1: 4 < 10), then 4·t until 10 at t = 2.5. Major times at irregular spacing.
  BlockHarness h("math.rate_limiter", {{"rising", 4.0}, {"falling", 1.0}});
  for (double t = 0.0; t <= 3.0 + 1e-12; t += 0.0371) {
    h.set_input("u", std::min(10.0 * t, 10.0));
    h.eval(t, false);  // a trial stage: the closed form too, nothing stored
    CHECK(h.out("y") == doctest::Approx(std::min(4.0 * t, 10.0)).epsilon(1e-12));
    h.hit(t);
    CHECK(h.out("y") == doctest::Approx(std::min(4.0 * t, 10.0)).epsilon(1e-12));
  }
  // A falling ramp of slope −0.5/s, within F = 1/s: y = u exactly.
  h.initialize();
  for (double t = 0.0; t <= 2.0; t += 0.125) {
    h.set_input("u", 5.0 - 0.5 * t);
    h.hit(t);
    CHECK(h.out("y") == 5.0 - 0.5 * t);
  }
}

TEST_CASE("math.rate_limiter: continuous in the engine, a step is slewed to min(1, R·(t − t0))") {
  const auto run = piezosim::testing::run_text(R"(
[simulation]
t_end = 1.0
[solver]
method = "rk4"
max_step = 1e-2
[[block]]
name = "ref"
type = "trajectory.step"
time = 0.25
[[block]]
name = "lim"
type = "math.rate_limiter"
rising = 2.0
[[block]]
name = "int"
type = "math.integrator"
[connections]
lim.u = "ref.y"
int.u = "lim.y"
[log]
period = 1e-2
)");
  REQUIRE(run->result.status == piezosim::RunResult::Status::kCompleted);
  // The step at t0 = 0.25 is slewed from the last major time, the instant 0.24 (log period):
  // y = 0 before t0, then y = 2·(t − 0.24) up to 1 at t = 0.74, so
  // ∫ y dt over [0, 1] = [(t − 0.24)²] from 0.25 to 0.74 + 0.26 = 0.25 − 1e-4 + 0.26.
  const double* y = run->block("lim").outputs()[0].data;
  CHECK(*y == 1.0);
  const double* area = run->block("int").outputs()[0].data;
  CHECK(*area == doctest::Approx(0.5099).epsilon(1e-9));
}

TEST_CASE("math.rate_limiter: rates must be positive") {
  CHECK(parameter_error("math.rate_limiter", {{"rising", 0.0}}).parameter() == "rising");
  CHECK(parameter_error("math.rate_limiter", {{"falling", -1.0}}).parameter() == "falling");
}
