// hysteresis.memory_exponential_inverse: the inverse memory model, Eq. (2.25)–(2.28).
#include <doctest/doctest.h>

#include <utility>

#include "blocks/hysteresis/memory_exponential.hpp"
#include "blocks/hysteresis/memory_exponential_inverse.hpp"
#include "framework/error.hpp"
#include "support/memory_properties.hpp"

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
  std::swap(m.in, m.out);  // the inverse reads y and gives u
  m.lo = 0.0;
  m.hi = cubic_x_max();
  m.x_lo = 0.0;
  m.x_hi = 100.0;
  m.map = inverse_map;
  m.peak_turning_points = [](BlockHarness& h) {
    return dynamic_cast<MemoryExponentialInverse&>(h.block()).machine().peak_turning_points();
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

TEST_CASE("memory_exponential_inverse: property tests") {
  MemoryModelUnderTest m = inverse_model();
  // The fitted inverse shape is concave ascending / convex descending in the (x, v) plane, and
  // closed allocation with one or two units can leave the band (see the test below); with
  // enough units for these inputs it does not.
  m.closed_band_units = {3};
  check_memory_properties(m);
}

TEST_CASE("memory_exponential_inverse: agrees with a plain transcription of the definition") {
  const double x_max = cubic_x_max();
  check_against_reference(
      inverse_model(), [x_max](double x1, double v1, double dir, double, double x) {
        const double a = dir > 0 ? kAAscInv : kADescInv;
        const double tau = dir > 0 ? kTauAscInv : kTauDescInv;
        const double dx_ref = dir > 0 ? x_max : -x_max;
        const double k = (dir > 0 ? 100.0 : -100.0) / dx_ref / (1.0 + a * std::exp(-tau * dx_ref));
        return k * (1.0 + a * std::exp(-tau * (x - x1))) * (x - x1) + v1;
      });
}

TEST_CASE("memory_exponential_inverse: closed allocation is not band-bounded for every shape") {
  // The band proof holds for the linear mapping only: an exponential curve from a refused
  // turning point toward an older target is not an affine image of a reference curve.
  const MemoryModelUnderTest m = inverse_model();
  double excess = 0.0;
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    BlockHarness h = m.make(1, "closed");
    const std::vector<double> x = random_input(m, seed, 3000);
    const std::vector<double> v = m.run(h, x);
    for (std::size_t k = 0; k < x.size(); ++k) {
      // In the (x, v) plane the ascending reference is the upper boundary.
      excess = std::max({excess, m.upper(x[k]) - v[k], v[k] - m.lower(x[k])});
    }
  }
  CHECK(excess > 1e-3);  // V: it does leave the band ...
  CHECK(excess < 3.0);   // ... by a little (of 100 V)
}

TEST_CASE("memory_exponential_inverse: round trip in feedforward (x_d -> inverse -> direct)") {
  // The inverse records, wipes and allocates the turning points of x_d at the same instants as
  // the direct model sees them in v, so the two memories stay in step; the remaining error is
  // the shape misfit of the inverse curves, and it vanishes at the threshold points.
  for (std::optional<std::int64_t> units :
       {std::optional<std::int64_t>{}, std::optional<std::int64_t>{4}}) {
    double worst = 0.0, sum_sq = 0.0;
    int samples = 0;
    bool in_step = true;
    for (unsigned seed : {1u, 2u, 3u}) {
      BlockHarness inverse("hysteresis.memory_exponential_inverse",
                           with_memory(inverse_model().params, units, "closed"));
      BlockHarness direct("hysteresis.memory_exponential",
                          direct_params(0.37, -0.019, 0.58, 0.0074));
      const auto& mi = dynamic_cast<MemoryExponentialInverse&>(inverse.block()).machine();
      const auto& md = dynamic_cast<piezosim::blocks::MemoryExponential&>(direct.block()).machine();
      const std::vector<double> xd = random_input(inverse_model(), seed, 2000);
      for (std::size_t k = 0; k < xd.size(); ++k) {
        inverse.set_input("y", xd[k]);
        inverse.hit(static_cast<double>(k));
        direct.set_input("u", inverse.out("u"));
        direct.hit(static_cast<double>(k));
        const double e = direct.out("y") - xd[k];
        worst = std::max(worst, std::abs(e));
        sum_sq += e * e;
        ++samples;
        if (!units) in_step = in_step && mi.turning_points() == md.turning_points();
      }
    }
    CAPTURE(units.value_or(0));
    CHECK(worst < 0.4);                        // µm, of a 14 µm stroke
    CHECK(std::sqrt(sum_sq / samples) < 0.1);  // µm
    CHECK(in_step);
  }
  // Exact at the thresholds: x_d = x_max needs v = v_max.
  BlockHarness inverse("hysteresis.memory_exponential_inverse", inverse_model().params);
  const std::vector<double> v = drive(inverse, path({0, 5, 2, cubic_x_max(), 3, 0}, 0.1), "y", "u");
  const std::size_t top = path({0, 5, 2, cubic_x_max()}, 0.1).size() - 1;
  CHECK(v[top] == 100.0);
  CHECK(v.back() == 0.0);
}

TEST_CASE("memory_exponential_inverse: round trip the other way (v -> direct -> inverse)") {
  BlockHarness direct("hysteresis.memory_exponential", direct_params(0.37, -0.019, 0.58, 0.0074));
  BlockHarness inverse("hysteresis.memory_exponential_inverse", inverse_model().params);
  const std::vector<double> v = random_voltage(21, 3000);
  const std::vector<double> x = drive(direct, v);
  const std::vector<double> v_hat = drive(inverse, x, "y", "u");
  double sum_sq = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) sum_sq += (v_hat[k] - v[k]) * (v_hat[k] - v[k]);
  CHECK(max_abs_diff(v, v_hat) < 3.0);                             // V, of 100 V
  CHECK(std::sqrt(sum_sq / static_cast<double>(v.size())) < 1.0);  // V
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
