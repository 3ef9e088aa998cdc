#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;

BlockHarness raster(const std::string& fast, double rate, std::int64_t lines) {
  return BlockHarness("trajectory.raster", {{"fast", fast},
                                            {"line_rate", rate},
                                            {"x_range", V{-5e-6, 15e-6}},
                                            {"y_range", V{2e-6, 10e-6}},
                                            {"lines", lines}});
}
}  // namespace

TEST_CASE("trajectory.raster: sine fast axis x = lo + A(1 − cos 2πft) with its derivatives") {
  const double f = 30.0, a = 10e-6, w = 2 * std::numbers::pi * f;
  BlockHarness h = raster("sine", f, 4);
  for (double t : {0.0, 0.25 / f, 0.5 / f, 0.8 / f, 3.1 / f}) {
    h.eval(t);
    CHECK(h.out("x") == doctest::Approx(-5e-6 + a * (1 - std::cos(w * t))).epsilon(1e-12));
    CHECK(h.out("dx") == doctest::Approx(a * w * std::sin(w * t)).epsilon(1e-12));
    CHECK(h.out("ddx") == doctest::Approx(a * w * w * std::cos(w * t)).epsilon(1e-12));
  }
  h.eval(0.0);  // a line starts at x_range[0] at rest …
  CHECK(h.out("x") == -5e-6);
  CHECK(h.out("dx") == 0.0);
  h.eval(0.5 / f);  // … and turns at x_range[1]
  CHECK(h.out("x") == doctest::Approx(15e-6).epsilon(1e-12));
  // dx is the derivative of x (central difference, error O(h²)).
  const double t = 0.3 / f, dt = 1e-7;
  h.eval(t + dt);
  const double up = h.out("x");
  h.eval(t - dt);
  const double down = h.out("x");
  h.eval(t);
  CHECK(h.out("dx") == doctest::Approx((up - down) / (2 * dt)).epsilon(1e-6));
}

TEST_CASE("trajectory.raster: triangle fast axis rises and falls at ±2·span·f") {
  const double f = 20.0, span = 20e-6;
  BlockHarness h = raster("triangle", f, 4);
  const double slope = 2 * span * f;
  h.eval(0.25 / f);
  CHECK(h.out("x") == doctest::Approx(5e-6).epsilon(1e-12));  // the middle, rising
  CHECK(h.out("dx") == slope);
  CHECK(h.out("ddx") == 0.0);
  h.eval(0.5 / f - 1e-9);
  CHECK(h.out("x") == doctest::Approx(15e-6 - slope * 1e-9).epsilon(1e-9));
  h.eval(0.75 / f);
  CHECK(h.out("x") == doctest::Approx(5e-6).epsilon(1e-12));  // the middle, falling
  CHECK(h.out("dx") == -slope);
  h.eval(2.75 / f);  // periodic: line 3 as line 1
  CHECK(h.out("x") == doctest::Approx(5e-6).epsilon(1e-9));
  CHECK(h.out("dx") == -slope);
}

TEST_CASE("trajectory.raster: slow axis ramps over `lines` lines, then holds") {
  const double f = 25.0;
  const std::int64_t lines = 8;
  BlockHarness h = raster("sine", f, lines);
  const double end = static_cast<double>(lines) / f;  // 0.32 s
  const double rate = 8e-6 / end;
  for (double t : {0.0, 0.1, 0.25}) {
    h.eval(t);
    CHECK(h.out("y") == doctest::Approx(2e-6 + rate * t).epsilon(1e-12));
    CHECK(h.out("dy") == doctest::Approx(rate).epsilon(1e-12));
    CHECK(h.out("ddy") == 0.0);
  }
  h.eval(end);
  CHECK(h.out("y") == 10e-6);
  CHECK(h.out("dy") == 0.0);
  h.eval(5.0);
  CHECK(h.out("y") == 10e-6);
  // Each line moves y by one line's share of the range.
  h.eval(1.0 / f);
  CHECK(h.out("y") - 2e-6 == doctest::Approx(8e-6 / static_cast<double>(lines)).epsilon(1e-12));
}

TEST_CASE("trajectory.raster: bad ranges and waveforms are parameter errors") {
  const auto e = parameter_error("trajectory.raster", {{"line_rate", 10.0},
                                                       {"x_range", V{1e-6, 1e-6}},
                                                       {"y_range", V{0.0, 1e-6}},
                                                       {"lines", std::int64_t{4}}});
  CHECK(e.parameter() == "x_range");
  const auto y = parameter_error("trajectory.raster", {{"line_rate", 10.0},
                                                       {"x_range", V{0.0, 1e-6}},
                                                       {"y_range", V{2e-6, 1e-6}},
                                                       {"lines", std::int64_t{4}}});
  CHECK(y.parameter() == "y_range");
}
