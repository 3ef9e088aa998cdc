// hysteresis.memory_exponential: the exponential-mapping memory model, Eq. (2.6)–(2.10), built to
// the project's exact definition of the memory machine (docs/hysteresis.md).
#include <doctest/doctest.h>

#include "blocks/hysteresis/memory_exponential.hpp"
#include "framework/error.hpp"
#include "support/memory_properties.hpp"

using piezosim::ParameterError;
using piezosim::blocks::MemoryExponential;
using piezosim::testing::BlockHarness;
using namespace piezosim::testing::hyst;

namespace {

// The paper's shaping parameters (τ in 1/V).
constexpr double kAAsc = 0.37, kTauAsc = -0.019, kADesc = 0.58, kTauDesc = 0.0074;

/// Eq. (2.6)–(2.7), written independently of the block.
double exponential_map(double v1, double x1, double v2, double x2, double v) {
  const double a = v2 > v1 ? kAAsc : kADesc;
  const double tau = v2 > v1 ? kTauAsc : kTauDesc;
  const double k = (x2 - x1) / (v2 - v1) / (1.0 + a * std::exp(-tau * (v2 - v1)));
  return k * (1.0 + a * std::exp(-tau * (v - v1))) * (v - v1) + x1;
}

MemoryModelUnderTest exponential_model() {
  MemoryModelUnderTest m;
  m.type = "hysteresis.memory_exponential";
  m.params = {{"a_ascending", kAAsc},
              {"tau_ascending", kTauAsc},
              {"a_descending", kADesc},
              {"tau_descending", kTauDesc},
              {"range", std::vector<double>{0.0, 100.0}},
              {"output_range", std::vector<double>{0.0, cubic_x_max()}}};
  m.lo = 0.0;
  m.hi = 100.0;
  m.x_lo = 0.0;
  m.x_hi = cubic_x_max();
  m.map = exponential_map;
  m.peak_turning_points = [](BlockHarness& h) {
    return dynamic_cast<MemoryExponential&>(h.block()).machine().peak_turning_points();
  };
  return m;
}

}  // namespace

TEST_CASE("memory_exponential: property tests") { check_memory_properties(exponential_model()); }

TEST_CASE("memory_exponential: agrees with a plain transcription of the definition") {
  // U(v; P1, r) = k_ref,r (1 + a_r e^{−τ_r (v − v1)})(v − v1) + x1, k_ref of the reference curve.
  const double x_max = cubic_x_max();
  check_against_reference(
      exponential_model(), [x_max](double v1, double x1, double dir, double, double v) {
        const double a = dir > 0 ? kAAsc : kADesc;
        const double tau = dir > 0 ? kTauAsc : kTauDesc;
        const double dv_ref = dir > 0 ? 100.0 : -100.0;
        const double k = (dir > 0 ? x_max : -x_max) / dv_ref / (1.0 + a * std::exp(-tau * dv_ref));
        return k * (1.0 + a * std::exp(-tau * (v - v1))) * (v - v1) + x1;
      });
}

TEST_CASE("memory_exponential: the major loop is 4.31 um wide at its widest") {
  const MemoryModelUnderTest m = exponential_model();
  double widest = 0.0;
  for (double v = 0; v <= 100; v += 0.05) widest = std::max(widest, m.upper(v) - m.lower(v));
  CHECK(std::abs(widest - 4.31) < 0.005);
  BlockHarness h = m.make();
  const std::vector<double> u = path({0, 100, 0}, 0.5);
  const std::vector<double> x = m.run(h, u);
  double worst = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    worst = std::max(worst, std::abs(x[k] - (k <= 200 ? m.lower(u[k]) : m.upper(u[k]))));
  }
  CHECK(worst < 1e-12);
}

TEST_CASE("memory_exponential: after a wipe-out the path is the stored broken curve") {
  // For the exponential mapping a fresh curve from the passed point toward the same target is
  // a different curve (no Theorem 2.16), so continuing on the stored curve matters.
  const double v8 = 80, v2 = 20, v6 = 60;
  const double x8 = exponential_map(0, 0, 100, cubic_x_max(), v8);
  const double x2 = exponential_map(v8, x8, 0, 0, v2);
  const double x6 = exponential_map(v2, x2, v8, x8, v6);
  double deviation = 0.0;
  for (double v = v6; v <= v8; v += 0.5) {
    deviation = std::max(deviation, std::abs(exponential_map(v6, x6, v8, x8, v) -
                                             exponential_map(v2, x2, v8, x8, v)));
  }
  CHECK(deviation > 1e-3);  // a restarted curve would be visibly off
  // The block follows the broken curve (20 → 80) after passing 60 (checked at 70 V).
  const MemoryModelUnderTest m = exponential_model();
  BlockHarness h = m.make();
  const std::vector<double> x = m.run(h, path({0, 80, 20, 60, 40, 70}, 1.0));
  CHECK(std::abs(x.back() - exponential_map(v2, x2, v8, x8, 70)) < 1e-12);
}

TEST_CASE("memory_exponential: open allocation, one unit, extrapolates past its last target") {
  const MemoryModelUnderTest m = exponential_model();
  BlockHarness h = m.make(1, "open");
  const std::vector<double> x = m.run(h, path({0, 80, 20, 60, 10}, 1.0));
  const double x8 = exponential_map(0, 0, 100, cubic_x_max(), 80);
  const double x2 = exponential_map(80, x8, 0, 0, 20);
  const double x6 = exponential_map(20, x2, 80, x8, 60);
  CHECK(std::abs(x.back() - exponential_map(60, x6, 20, x2, 10)) < 1e-12);
}

TEST_CASE("memory_exponential: parameter errors") {
  const auto make = [](const Values& v) {
    return BlockHarness("hysteresis.memory_exponential", v);
  };
  Values ok = exponential_model().params;
  CHECK_NOTHROW(make(ok));
  Values bad = ok;
  bad["a_ascending"] = -0.9;  // (1 − 0.9 e^{0.019Δ})Δ turns over inside 100 V
  CHECK_THROWS_AS(make(bad), ParameterError);
  bad = ok;
  bad["output_range"] = std::vector<double>{5.0, 5.0};
  CHECK_THROWS_AS(make(bad), ParameterError);
  bad = ok;
  bad.erase("tau_descending");
  CHECK_THROWS_AS(make(bad), ParameterError);
}
