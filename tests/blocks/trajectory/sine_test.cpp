#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <vector>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
constexpr double kPi = std::numbers::pi;
}  // namespace

TEST_CASE("trajectory.sine: value and analytic derivatives") {
  BlockHarness h("trajectory.sine",
                 {{"amplitude", 2.0}, {"frequency", 50.0}, {"phase", 0.3}, {"offset", 1.0}});
  const double w = 2 * kPi * 50.0;
  for (double t : {0.0, 1e-3, 7.3e-3, 0.4567}) {
    h.eval(t);
    CHECK(h.out("y") == doctest::Approx(1.0 + 2.0 * std::sin(w * t + 0.3)).epsilon(1e-14));
    CHECK(h.out("dy") == doctest::Approx(2.0 * w * std::cos(w * t + 0.3)).epsilon(1e-14));
    CHECK(h.out("ddy") == doctest::Approx(-2.0 * w * w * std::sin(w * t + 0.3)).epsilon(1e-14));
  }
  // A quarter period after a zero phase the sine peaks.
  BlockHarness p("trajectory.sine", {{"amplitude", 3.0}, {"frequency", 10.0}, {"offset", -1.0}});
  p.eval(0.025);
  CHECK(p.out("y") == doctest::Approx(2.0).epsilon(1e-15));
  CHECK(std::abs(p.out("dy")) < 1e-12);
  CHECK(p.out("ddy") == doctest::Approx(-3.0 * std::pow(2 * kPi * 10.0, 2)).epsilon(1e-14));
}

TEST_CASE("trajectory.sine: dy and ddy agree with central differences of y and dy") {
  BlockHarness h("trajectory.sine", {{"amplitude", 1.5}, {"frequency", 13.0}, {"phase", -1.0}});
  const double hstep = 1e-6;
  for (double t : {0.01, 0.1234, 0.9}) {
    h.eval(t + hstep);
    const double yp = h.out("y");
    const double dyp = h.out("dy");
    h.eval(t - hstep);
    const double ym = h.out("y");
    const double dym = h.out("dy");
    h.eval(t);
    CHECK((yp - ym) / (2 * hstep) == doctest::Approx(h.out("dy")).epsilon(1e-7));
    CHECK((dyp - dym) / (2 * hstep) == doctest::Approx(h.out("ddy")).epsilon(1e-7));
  }
}

namespace {
// sin(ωt + φ) for t = tick / ticks_per_second, in long double: the reference the block's values
// are held to.
long double exact_sine(long double w, long double phase, std::int64_t tick, std::int64_t tps) {
  return std::sin(w * (static_cast<long double>(tick) / static_cast<long double>(tps)) + phase);
}
}  // namespace

TEST_CASE("trajectory.sine: at instants on the tick grid it steps by rotations, as exact") {
  // 20 kHz for 10 s (200 000 instants, one gap). The reference is sin(ωt + φ) in long double at
  // the exact instants k/20000 s; the block may be off by what the closed form in double is off
  // (t and ωt + φ rounded: ~1e-12 at t = 10 s), carried from a resync, plus 1e-14 of the
  // amplitude for the rotations since.
  const double amplitude = 2.0, f = 50.0, phase = 0.3;
  const double w = 2 * kPi * f;
  const long double w_long = 2 * std::numbers::pi_v<long double> * f;
  BlockHarness h("trajectory.sine",
                 {{"amplitude", amplitude}, {"frequency", f}, {"phase", phase}, {"offset", 0.5}});
  const piezosim::TimeBase tb = piezosim::TimeBase::for_times({{1, 20000}}, {10, 1});
  const std::int64_t step = tb.ticks({1, 20000});
  double worst = 0.0, worst_dy = 0.0, closed_form = 0.0;
  for (std::int64_t k = 0; k <= 200000; ++k) {
    h.eval_at_tick(k * step, tb);
    const double t = tb.seconds(k * step);
    const long double theta = w_long * (static_cast<long double>(k * step) /
                                        static_cast<long double>(tb.ticks_per_second())) +
                              phase;
    const long double s = std::sin(theta), c = std::cos(theta);
    worst = std::max(worst, static_cast<double>(std::abs(h.out("y") - (0.5 + amplitude * s))));
    worst_dy = std::max(
        worst_dy, static_cast<double>(std::abs(h.out("dy") - amplitude * w_long * c) / w_long));
    closed_form = std::max(
        closed_form,
        static_cast<double>(std::abs(amplitude * std::sin(w * t + phase) - amplitude * s)));
  }
  CHECK(closed_form > 1e-13);  // the reference is finer than the closed form
  CHECK(worst <= closed_form + 1e-14 * amplitude);
  CHECK(worst_dy <= closed_form + 1e-14 * amplitude);
}

TEST_CASE(
    "trajectory.sine: alternating gaps, repeats and a new run give the closed form's values") {
  BlockHarness h("trajectory.sine", {{"amplitude", 1.0}, {"frequency", 7.0}});
  BlockHarness fresh("trajectory.sine", {{"amplitude", 1.0}, {"frequency", 7.0}});
  const piezosim::TimeBase tb = piezosim::TimeBase::for_times({{1, 3000}, {1, 1000}}, {1, 1});
  const long double w = 2 * std::numbers::pi_v<long double> * 7.0;
  // Two rates: instants 1, 2, 3, 3, ... ticks apart, with the same instant evaluated twice.
  std::vector<double> first;
  std::int64_t tick = 0;
  for (int k = 0; k < 3000; ++k) {
    tick += 1 + k % 3;
    h.eval_at_tick(tick, tb);
    const double y = h.out("y");
    h.eval_at_tick(tick, tb);
    CHECK(h.out("y") == y);  // the same instant again: the same value
    CHECK(std::abs(y - static_cast<double>(exact_sine(w, 0.0, tick, tb.ticks_per_second()))) <
          3e-14);  // t ≤ 2 s: the closed form's rounding of ωt is up to ~1.4e-14
    first.push_back(y);
  }
  // Off the grid (solver stages): the closed form, and the instants' sequence is not disturbed.
  h.eval(0.123456);
  CHECK(h.out("y") == doctest::Approx(std::sin(2 * kPi * 7.0 * 0.123456)).epsilon(1e-14));
  // A new run (initialize) repeats the first one bit for bit, as a new block would.
  h.initialize();
  tick = 0;
  for (int k = 0; k < 3000; ++k) {
    tick += 1 + k % 3;
    h.eval_at_tick(tick, tb);
    fresh.eval_at_tick(tick, tb);
    REQUIRE(h.out("y") == first[static_cast<std::size_t>(k)]);
    REQUIRE(fresh.out("y") == first[static_cast<std::size_t>(k)]);
  }
}

TEST_CASE("trajectory.sine: frequency is required and must not be negative") {
  CHECK(parameter_error("trajectory.sine", {}).parameter() == "frequency");
  CHECK(parameter_error("trajectory.sine", {{"frequency", -1.0}}).parameter() == "frequency");
}

TEST_CASE("trajectory.sine: the rotation cache survives trial stages, repeats and skipped calls") {
  // One gap Δ, so the rotation is cached. Solver stages between the instants (tick −1,
  // ctx.major false) and an instant evaluated twice must leave the sequence of the instants
  // bit for bit as it is without them; an instant not evaluated at all makes the next gap 2Δ,
  // which reads the closed form again, so the values stay the closed form's.
  const double f = 50.0, phase = 0.3;
  const long double w = 2 * std::numbers::pi_v<long double> * f;
  const std::map<std::string, piezosim::ParamValue> params{{"frequency", f}, {"phase", phase}};
  const piezosim::TimeBase tb = piezosim::TimeBase::for_times({{1, 20000}}, {1, 1});
  const std::int64_t step = tb.ticks({1, 20000});
  BlockHarness plain("trajectory.sine", params);
  BlockHarness perturbed("trajectory.sine", params);
  BlockHarness skipping("trajectory.sine", params);
  for (std::int64_t k = 0; k < 2000; ++k) {
    CAPTURE(k);
    const double t = tb.seconds(k * step);
    plain.eval_at_tick(k * step, tb);
    if (k % 5 == 1) {
      perturbed.eval(t - 1e-5, false);
      CHECK(perturbed.out("y") ==
            doctest::Approx(std::sin(2 * kPi * f * (t - 1e-5) + phase)).epsilon(1e-13));
    }
    perturbed.eval_at_tick(k * step, tb);
    if (k % 4 == 2) perturbed.eval_at_tick(k * step, tb);
    REQUIRE(perturbed.out("y") == plain.out("y"));
    REQUIRE(perturbed.out("dy") == plain.out("dy"));
    if (k % 7 == 3) continue;
    skipping.eval_at_tick(k * step, tb);
    CHECK(std::abs(skipping.out("y") - static_cast<double>(exact_sine(
                                           w, phase, k * step, tb.ticks_per_second()))) < 3e-14);
  }
}
