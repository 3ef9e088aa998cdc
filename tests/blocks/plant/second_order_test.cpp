#include <doctest/doctest.h>

#include <cmath>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
}  // namespace

TEST_CASE("plant.second_order: derivatives of Eq. (3.4), outputs are the states") {
  const double wn = 2700.0, zeta = 0.3, k = 1e-6;
  BlockHarness h("plant.second_order",
                 {{"wn", wn}, {"zeta", zeta}, {"gain", k}, {"y0", 2e-6}, {"dy0", -1e-3}});
  CHECK(h.block().continuous_state_size() == 2);
  CHECK_FALSE(h.block().inputs()[0].feedthrough);
  CHECK(h.state() == V{2e-6, -1e-3});

  h.set_input("u", 3.0);
  const V d = h.derivatives(0.0);
  CHECK(d[0] == -1e-3);
  // x'' = gain·ωn²·u − 2ζωn·x' − ωn²·x
  CHECK(
      d[1] ==
      doctest::Approx(k * wn * wn * 3.0 - 2 * zeta * wn * (-1e-3) - wn * wn * 2e-6).epsilon(1e-14));
  h.eval(0.0);
  CHECK(h.out("y") == 2e-6);
  CHECK(h.out("dy") == -1e-3);
}

TEST_CASE("plant.second_order: RK4 on its derivatives follows the closed-form step response") {
  const double wn = 2700.0, zeta = 0.3, k = 1e-6;
  BlockHarness h("plant.second_order", {{"wn", wn}, {"zeta", zeta}, {"gain", k}});
  h.set_input("u", 1.0);
  const double step = 1e-6;
  V& x = h.state();
  const auto f = [&](const V& at) {
    const V saved = x;
    x = at;
    V d = h.derivatives(0.0);
    x = saved;
    return d;
  };
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  double t = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const V k1 = f(x);
    const V k2 = f({x[0] + 0.5 * step * k1[0], x[1] + 0.5 * step * k1[1]});
    const V k3 = f({x[0] + 0.5 * step * k2[0], x[1] + 0.5 * step * k2[1]});
    const V k4 = f({x[0] + step * k3[0], x[1] + step * k3[1]});
    for (int j = 0; j < 2; ++j) x[j] += step / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    t += step;
  }
  const double closed =
      k * (1 - std::exp(-zeta * wn * t) *
                   (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
  CHECK(x[0] == doctest::Approx(closed).epsilon(1e-9));
}

TEST_CASE("plant.second_order: wn and zeta are required, wn > 0, zeta >= 0") {
  CHECK(parameter_error("plant.second_order", {{"zeta", 0.3}}).parameter() == "wn");
  CHECK(parameter_error("plant.second_order", {{"wn", 1.0}}).parameter() == "zeta");
  CHECK(parameter_error("plant.second_order", {{"wn", 0.0}, {"zeta", 0.3}}).parameter() == "wn");
  CHECK(parameter_error("plant.second_order", {{"wn", 1.0}, {"zeta", -0.1}}).parameter() == "zeta");
}
