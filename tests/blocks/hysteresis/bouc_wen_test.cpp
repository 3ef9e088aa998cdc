// hysteresis.bouc_wen: the Bouc–Wen model with continuous state.
#include <doctest/doctest.h>

#include <numbers>

#include "support/hysteresis_support.hpp"

using piezosim::testing::BlockHarness;
using namespace piezosim::testing::hyst;

namespace {
// A piezo-like parameter set (µm, V): d = 0.15 µm/V, α = 0.3, β = 0.02, γ = 0.005 1/V.
Values params(double n = 1.0) {
  return {{"d", 0.15}, {"alpha", 0.3}, {"beta", 0.02}, {"gamma", 0.005}, {"n", n}};
}
}  // namespace

TEST_CASE("bouc_wen: ramp response matches the closed form (n = 1)") {
  BlockHarness h("hysteresis.bouc_wen", params());
  CHECK(h.block().continuous_state_size() == 1);
  CHECK(h.block().inputs()[1].feedthrough == false);
  const double rate = 20.0;  // V/s
  const auto inputs = [&](double t) {
    h.set_input("u", rate * t);
    h.set_input("du", rate);
  };
  double t = 0.0;
  const double dt = 1e-3;
  double worst = 0.0;
  const double h_max = 0.3 * 0.15 / (0.02 + 0.005);
  for (int k = 0; k < 5000; ++k) {
    rk4_step(h, t, dt, inputs);
    t += dt;
    const double u = rate * t;
    // dh/du = α d − (β + γ) h for h ≥ 0, u̇ > 0.
    const double expected = h_max * (1.0 - std::exp(-(0.02 + 0.005) * u));
    worst = std::max(worst, std::abs(h.state()[0] - expected));
  }
  CHECK(worst < 1e-9);
  h.eval(t);
  CHECK(h.out("y") == doctest::Approx(0.15 * rate * t - h.state()[0]));
  CHECK(h.out("h") == h.state()[0]);
}

TEST_CASE("bouc_wen: bounded loop, rate independent, hysteretic") {
  const double h_max = 0.3 * 0.15 / (0.02 + 0.005);
  std::vector<std::vector<double>> loops;
  for (double f : {1.0, 10.0}) {  // Hz: the same path in u at two speeds
    BlockHarness h("hysteresis.bouc_wen", params());
    const double w = 2.0 * std::numbers::pi * f;
    const auto inputs = [&](double t) {
      h.set_input("u", 50.0 - 50.0 * std::cos(w * t));
      h.set_input("du", 50.0 * w * std::sin(w * t));
    };
    const int steps = 4000;  // per period
    const double dt = 1.0 / f / steps;
    double t = 0.0;
    double peak = 0.0;
    std::vector<double> h_at;  // h at fixed phases of the third period
    for (int k = 0; k < 3 * steps; ++k) {
      rk4_step(h, t, dt, inputs);
      t += dt;
      peak = std::max(peak, std::abs(h.state()[0]));
      if (k >= 2 * steps && (k - 2 * steps) % 100 == 99) h_at.push_back(h.state()[0]);
    }
    CHECK(peak < h_max);
    loops.push_back(h_at);
  }
  CHECK(max_abs_diff(loops[0], loops[1]) < 1e-8);
  // Hysteresis: at u = 50 V rising (phase π/2) and falling (3π/2) the outputs differ.
  const std::size_t quarter = loops[0].size() / 4;
  CHECK(std::abs(loops[0][quarter - 1] - loops[0][3 * quarter - 1]) > 0.1);
}

TEST_CASE("bouc_wen: n > 1 and the initial state") {
  Values p = params(2.0);
  p["h0"] = 0.5;
  BlockHarness h("hysteresis.bouc_wen", p);
  CHECK(h.state()[0] == 0.5);
  h.set_input("u", 0.0);
  h.set_input("du", 10.0);
  // dh/dt = α d u̇ − β|u̇||h| h − γ u̇ |h|² at h = 0.5.
  CHECK(h.derivatives(0.0)[0] ==
        doctest::Approx(0.3 * 0.15 * 10 - 0.02 * 10 * 0.25 - 0.005 * 10 * 0.25));
}
