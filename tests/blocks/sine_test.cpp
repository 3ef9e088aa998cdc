#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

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

TEST_CASE("trajectory.sine: frequency is required and must not be negative") {
  CHECK(parameter_error("trajectory.sine", {}).parameter() == "frequency");
  CHECK(parameter_error("trajectory.sine", {{"frequency", -1.0}}).parameter() == "frequency");
}
