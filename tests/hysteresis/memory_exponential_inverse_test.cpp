// hysteresis.memory_exponential_inverse: the inverse memory model, Eq. (2.25)–(2.28).
#include <doctest/doctest.h>

#include "blocks/hysteresis/memory_exponential_inverse.hpp"
#include "framework/error.hpp"
#include "hysteresis/memory_properties.hpp"

using piezosim::ParameterError;
using piezosim::blocks::MemoryExponentialInverse;
using piezosim::testing::BlockHarness;
using namespace piezosim::testing::hyst;

namespace {

// Inverse shaping parameters fitted (least squares, 0.1 V grid) to the inverse reference curves
// of the example direct model (a, τ = 0.37, −0.019 / 0.58, 0.0074 over 0–100 V, 0–14 µm);
// τ' in 1/µm. Fit residual: 0.20 V RMS ascending, 0.004 V descending.
constexpr double kAAscInv = 2.52, kTauAscInv = 0.1295, kADescInv = 1.54, kTauDescInv = -0.046;

double inverse_map(double x1, double v1, double x2, double v2, double x) {
  const double a = x2 > x1 ? kAAscInv : kADescInv;
  const double tau = x2 > x1 ? kTauAscInv : kTauDescInv;
  const double k = (v2 - v1) / (x2 - x1) / (1.0 + a * std::exp(-tau * (x2 - x1)));
  return k * (1.0 + a * std::exp(-tau * (x - x1))) * (x - x1) + v1;
}

MemoryModelUnderTest inverse_model() {
  MemoryModelUnderTest m;
  m.type = "hysteresis.memory_exponential_inverse";
  m.params = {{"a_ascending", kAAscInv},
              {"tau_ascending", kTauAscInv},
              {"a_descending", kADescInv},
              {"tau_descending", kTauDescInv},
              {"range", std::vector<double>{0.0, cubic_x_max()}},
              {"output_range", std::vector<double>{0.0, 100.0}}};
  m.in = "y";
  m.out = "u";
  m.lo = 0.0;
  m.hi = cubic_x_max();
  m.x_lo = 0.0;
  m.x_hi = 100.0;
  m.map = inverse_map;
  m.turning_points = [](BlockHarness& h) {
    return dynamic_cast<MemoryExponentialInverse&>(h.block()).machine().turning_points();
  };
  return m;
}

Values direct_params(double a_asc, double tau_asc, double a_desc, double tau_desc) {
  return {{"a_ascending", a_asc},
          {"tau_ascending", tau_asc},
          {"a_descending", a_desc},
          {"tau_descending", tau_desc},
          {"range", std::vector<double>{0.0, 100.0}},
          {"output_range", std::vector<double>{0.0, cubic_x_max()}}};
}

Values with_memory(Values v, std::optional<std::int64_t> units, const std::string& alloc) {
  if (units) v["memory_units"] = *units;
  v["allocation"] = alloc;
  return v;
}

std::vector<double> random_voltage(unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-6.0, 6.0);
  std::vector<double> v{0.0};
  for (int k = 0; k < n; ++k) v.push_back(std::clamp(v.back() + d(rng), 0.0, 100.0));
  return v;
}

}  // namespace

TEST_CASE("memory_exponential_inverse: property tests") { check_memory_properties(inverse_model()); }

TEST_CASE("memory_exponential_inverse: round trip with linear curves (a = a' = 0) is exact") {
  // With a = 0 both models map straight segments between the same turning points, and the
  // inverse model records, wipes and allocates exactly the points the direct one does.
  for (std::optional<std::int64_t> units :
       {std::optional<std::int64_t>{}, std::optional<std::int64_t>{1},
        std::optional<std::int64_t>{2}}) {
    for (const char* alloc : {"open", "closed"}) {
      CAPTURE(alloc);
      Values d = with_memory(direct_params(0, 0, 0, 0), units, alloc);
      Values i = with_memory(inverse_model().params, units, alloc);
      i["a_ascending"] = 0.0;
      i["a_descending"] = 0.0;
      BlockHarness direct("hysteresis.memory_exponential", d);
      BlockHarness inverse("hysteresis.memory_exponential_inverse", i);
      const std::vector<double> v = random_voltage(21, 3000);
      const std::vector<double> x = drive(direct, v);
      const std::vector<double> v_hat = drive(inverse, x, "y", "u");
      CHECK(max_abs_diff(v, v_hat) < 1e-9);
    }
  }
}

TEST_CASE("memory_exponential_inverse: round trip with the fitted a', tau'") {
  // Feedforward use: desired x_d → inverse → v → direct → x. The turning points of x_d are
  // those of v; the error is the shape misfit of the inverse curves only, and it vanishes at
  // the thresholds.
  BlockHarness inverse("hysteresis.memory_exponential_inverse", inverse_model().params);
  BlockHarness direct("hysteresis.memory_exponential",
                      direct_params(0.37, -0.019, 0.58, 0.0074));
  std::vector<double> xd;
  for (double f : path({0, 0.8, 0.3, 0.65, 0.45, 1.0, 0.0, 0.5}, 0.005)) {
    xd.push_back(f * cubic_x_max());
  }
  const std::vector<double> v = drive(inverse, xd, "y", "u");
  const std::vector<double> x = drive(direct, v);
  double worst = 0.0;
  for (std::size_t k = 0; k < xd.size(); ++k) worst = std::max(worst, std::abs(x[k] - xd[k]));
  CHECK(worst < 0.15);  // µm, about 1 % of the 14 µm stroke (the linear gain leaves 2.2 µm)
  CHECK(std::abs(v[path({0, 0.8, 0.3, 0.65, 0.45, 1.0}, 0.005).size() - 1] - 100.0) < 1e-12);
}

TEST_CASE("memory_exponential_inverse: the paper's a', tau' are monotone only over ~1 um") {
  // −0.46, −0.20 (ascending) and −0.68, 0.18 (descending): the descending shape stops rising
  // at a displacement span of about 1.1 µm, so over a 14 µm range they are rejected.
  Values p = inverse_model().params;
  p["a_ascending"] = -0.46;
  p["tau_ascending"] = -0.20;
  p["a_descending"] = -0.68;
  p["tau_descending"] = 0.18;
  CHECK_THROWS_AS(BlockHarness("hysteresis.memory_exponential_inverse", p), ParameterError);
  p["range"] = std::vector<double>{0.0, 1.0};
  CHECK_NOTHROW(BlockHarness("hysteresis.memory_exponential_inverse", p));
}
