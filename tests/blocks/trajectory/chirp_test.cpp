#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "support/block_harness.hpp"

namespace {
using piezosim::Rational;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
constexpr double kPi = std::numbers::pi;

// The instantaneous frequency φ'/2π recovered from the outputs alone:
// y − offset = A sin φ and dy = A φ' cos φ, so |φ'| = |dy| / sqrt(A² − (y − offset)²).
double instantaneous_frequency(BlockHarness& h, double amplitude, double offset) {
  const double s = h.out("y") - offset;
  return std::abs(h.out("dy")) / std::sqrt(amplitude * amplitude - s * s) / (2 * kPi);
}
}  // namespace

TEST_CASE("trajectory.chirp: a linear sweep from f0 to f1, then a sine at f1") {
  const double a = 2.0, off = 0.5, f0 = 1.7, f1 = 21.3, dur = 2.0;
  BlockHarness h("trajectory.chirp",
                 {{"amplitude", a}, {"f0", f0}, {"f1", f1}, {"duration", dur}, {"offset", off}});
  REQUIRE(h.block().time_events().size() == 1);
  CHECK(h.block().time_events()[0].first == Rational{2, 1});

  int checked = 0;
  for (double t = 0.01; t < 2.0; t += 0.0731) {
    h.advance(t);
    const double phase = 2 * kPi * (f0 * t + (f1 - f0) * t * t / (2 * dur));
    CHECK(h.out("y") == doctest::Approx(off + a * std::sin(phase)).epsilon(1e-12));
    if (std::abs(std::cos(phase)) > 0.3) {  // away from the peaks, where the estimate is exact
      CHECK(instantaneous_frequency(h, a, off) ==
            doctest::Approx(f0 + (f1 - f0) * t / dur).epsilon(1e-9));
      ++checked;
    }
  }
  CHECK(checked > 10);

  // At the end of the sweep y and dy are continuous, ddy loses the sweep term.
  h.eval(dur);
  const double y_before = h.out("y"), dy_before = h.out("dy"), ddy_before = h.out("ddy");
  h.advance(dur);
  CHECK(h.out("y") == doctest::Approx(y_before).epsilon(1e-12));
  CHECK(h.out("dy") == doctest::Approx(dy_before).epsilon(1e-12));
  const double phase_end = kPi * dur * (f0 + f1);
  CHECK(h.out("ddy") ==
        doctest::Approx(-a * std::pow(2 * kPi * f1, 2) * std::sin(phase_end)).epsilon(1e-9));
  CHECK(ddy_before - h.out("ddy") ==
        doctest::Approx(a * 2 * kPi * (f1 - f0) / dur * std::cos(phase_end)).epsilon(1e-9));

  for (double t : {2.3, 3.71, 9.05}) {
    h.advance(t);
    CHECK(h.out("y") ==
          doctest::Approx(off + a * std::sin(phase_end + 2 * kPi * f1 * (t - dur))).epsilon(1e-11));
    const double c = std::cos(phase_end + 2 * kPi * f1 * (t - dur));
    if (std::abs(c) > 0.3)
      CHECK(instantaneous_frequency(h, a, off) == doctest::Approx(f1).epsilon(1e-9));
  }
}

TEST_CASE("trajectory.chirp: dy and ddy agree with central differences") {
  BlockHarness h("trajectory.chirp", {{"f0", 0.0}, {"f1", 300.0}, {"duration", 1.0}});
  const double e = 1e-7;
  for (double t : {0.05, 0.3, 0.77}) {
    h.eval(t + e);
    const double yp = h.out("y"), dyp = h.out("dy");
    h.eval(t - e);
    const double ym = h.out("y"), dym = h.out("dy");
    h.eval(t);
    CHECK((yp - ym) / (2 * e) == doctest::Approx(h.out("dy")).epsilon(1e-6));
    CHECK((dyp - dym) / (2 * e) == doctest::Approx(h.out("ddy")).epsilon(1e-5));
  }
}

TEST_CASE("trajectory.chirp: duration must be positive") {
  CHECK(parameter_error("trajectory.chirp", {{"f0", 1.0}, {"f1", 2.0}, {"duration", 0.0}})
            .parameter() == "duration");
  CHECK(parameter_error("trajectory.chirp", {{"f0", 1.0}, {"duration", 1.0}}).parameter() == "f1");
}
