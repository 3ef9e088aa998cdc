#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
constexpr double kPi = std::numbers::pi;
using V = std::vector<double>;
}  // namespace

TEST_CASE("trajectory.multisine: the sum of its components, with analytic derivatives") {
  const V a{1.0, 0.5, 0.25};
  const V f{1.0, 7.0, 30.0};
  const V p{0.0, 1.0, -2.0};
  BlockHarness h("trajectory.multisine",
                 {{"amplitudes", a}, {"frequencies", f}, {"phases", p}, {"offset", 0.5}});
  for (double t : {0.0, 0.013, 0.25, 1.7}) {
    double y = 0.5, dy = 0.0, ddy = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double w = 2 * kPi * f[i];
      y += a[i] * std::sin(w * t + p[i]);
      dy += a[i] * w * std::cos(w * t + p[i]);
      ddy -= a[i] * w * w * std::sin(w * t + p[i]);
    }
    h.eval(t);
    CHECK(h.out("y") == doctest::Approx(y).epsilon(1e-13));
    CHECK(h.out("dy") == doctest::Approx(dy).epsilon(1e-13));
    CHECK(h.out("ddy") == doctest::Approx(ddy).epsilon(1e-13));
  }
}

TEST_CASE("trajectory.multisine: phases default to zero") {
  BlockHarness h("trajectory.multisine",
                 {{"amplitudes", V{2.0, 1.0}}, {"frequencies", V{5.0, 10.0}}});
  h.eval(0.0);
  CHECK(h.out("y") == 0.0);
  CHECK(h.out("dy") == doctest::Approx(2 * kPi * (2.0 * 5.0 + 1.0 * 10.0)).epsilon(1e-15));
  h.eval(0.05);  // a quarter period of the 5 Hz component, half of the 10 Hz one
  CHECK(h.out("y") == doctest::Approx(2.0).epsilon(1e-14));
}

TEST_CASE("trajectory.multisine: lists of different lengths name the offending list") {
  CHECK(parameter_error("trajectory.multisine",
                        {{"amplitudes", V{1.0, 2.0}}, {"frequencies", V{1.0}}})
            .parameter() == "frequencies");
  CHECK(parameter_error(
            "trajectory.multisine",
            {{"amplitudes", V{1.0, 2.0}}, {"frequencies", V{1.0, 2.0}}, {"phases", V{0.0}}})
            .parameter() == "phases");
  CHECK(parameter_error("trajectory.multisine", {{"amplitudes", V{}}, {"frequencies", V{}}})
            .parameter() == "amplitudes");
}
