// hysteresis.creep: the multi-time-constant creep operator.
#include <doctest/doctest.h>

#include "framework/error.hpp"
#include "support/hysteresis_support.hpp"

using piezosim::ParameterError;
using piezosim::testing::BlockHarness;
using namespace piezosim::testing::hyst;

TEST_CASE("creep: step response equals the exponential sum") {
  const std::vector<double> c = {0.02, 0.03, 0.05};
  const std::vector<double> tau = {0.1, 1.0, 10.0};
  BlockHarness h("hysteresis.creep", {{"gain", 1.0}, {"creep_gains", c}, {"time_constants", tau}});
  CHECK(h.block().continuous_state_size() == 3);
  const double U = 40.0;
  const auto inputs = [&](double) { h.set_input("u", U); };
  inputs(0.0);
  h.eval(0.0);
  CHECK(h.out("y") == doctest::Approx(U));  // instantaneous part only
  double t = 0.0;
  const double dt = 2e-3;
  double worst = 0.0;
  for (int k = 0; k < 15000; ++k) {
    rk4_step(h, t, dt, inputs);
    t += dt;
    h.eval(t);
    double expected = U;
    for (std::size_t i = 0; i < c.size(); ++i) expected += U * c[i] * (1.0 - std::exp(-t / tau[i]));
    worst = std::max(worst, std::abs(h.out("y") - expected));
  }
  CHECK(worst < 1e-9);
}

TEST_CASE("creep: one lag per decade with equal gains creeps logarithmically") {
  // τ_k = 10^k s (k = −2 … 4), c_k = c: between 1 s and 100 s each decade adds ≈ c·U.
  std::vector<double> tau, c;
  for (int k = -2; k <= 4; ++k) {
    tau.push_back(std::pow(10.0, k));
    c.push_back(0.01);
  }
  const auto y = [&](double t) {  // closed-form step response, U = 1
    double s = 1.0;
    for (std::size_t i = 0; i < c.size(); ++i) s += c[i] * (1.0 - std::exp(-t / tau[i]));
    return s;
  };
  for (double t : {1.0, 3.0, 10.0}) CHECK(std::abs((y(10 * t) - y(t)) - 0.01) < 0.0005);
  BlockHarness h("hysteresis.creep", {{"creep_gains", c}, {"time_constants", tau}});
  h.set_input("u", 1.0);
  h.eval(0.0);
  CHECK(h.out("y") == doctest::Approx(1.0));
}

TEST_CASE("creep: initial input and parameter errors") {
  BlockHarness h("hysteresis.creep", {{"creep_gains", std::vector<double>{0.1}},
                                      {"time_constants", std::vector<double>{1.0}},
                                      {"initial_input", 20.0}});
  h.set_input("u", 20.0);
  CHECK(h.derivatives(0.0)[0] == 0.0);  // at rest
  h.eval(0.0);
  CHECK(h.out("y") == doctest::Approx(22.0));
  CHECK_THROWS_AS(BlockHarness("hysteresis.creep", {{"creep_gains", std::vector<double>{0.1, 0.2}},
                                                    {"time_constants", std::vector<double>{1.0}}}),
                  ParameterError);
  CHECK_THROWS_AS(BlockHarness("hysteresis.creep", {{"creep_gains", std::vector<double>{0.1}},
                                                    {"time_constants", std::vector<double>{0.0}}}),
                  ParameterError);
}
