// scenarios/ch2_pi_inverse_table.toml: Table 2.1 → Table 2.2 (Eq. (2.5)), the direct operator on
// the 0 → 60 → 0 V triangle, and inverse∘direct with the analytic and the exact inverse.
// Reference values copied from the project's reference computation (VALUES.md) and the
// dissertation's Tables 2.1–2.2.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <string>

#include "support/scenario_support.hpp"

using namespace piezosim::testing;
using namespace piezosim::testing::scen;

namespace {

// Table 2.1 as printed.
constexpr std::array<double, 26> kW = {0.0824, 0.0178, 0.0071, 0.0048, 0.0041, 0.0025, 0.0012,
                                       0.0022, 0.0010, 0.0007, 0.0011, 0.0003, 0.0033, 0.0018,
                                       0.0011, 0.0009, 0.0031, 0.0023, 0.0038, 0.0012, 0.0043,
                                       0.0101, 0.0009, 0.0006, 0.0004, 0.0079};
constexpr std::array<double, 26> kR = {0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 12, 14,
                                       16, 18, 20, 22, 24, 26, 28, 30, 35, 40, 45, 50, 55};
// Eq. (2.5) applied to Table 2.1 (VALUES.md, full precision to 6 decimals).
constexpr std::array<double, 26> kWPrime = {
    12.135922, -2.155882, -0.660375, -0.399058, -0.314755, -0.181252, -0.084316,
    -0.150275, -0.066531, -0.045932, -0.071139, -0.019185, -0.205119, -0.107504,
    -0.064247, -0.051771, -0.173055, -0.123360, -0.195026, -0.059429, -0.204987,
    -0.437349, -0.036258, -0.023944, -0.015862, -0.297696};
constexpr std::array<double, 26> kRPrime = {
    0.000000, 0.082400, 0.182600, 0.289900, 0.402000, 0.518200, 0.636900, 0.756800, 0.878900,
    1.002000, 1.125800, 1.375600, 1.626000, 1.883000, 2.143600, 2.406400, 2.671000, 2.941800,
    3.217200, 3.500200, 3.785600, 4.520600, 5.306100, 6.096100, 6.889100, 7.684100};
// Table 2.2 as printed (weights to 2 decimals, thresholds to 3).
constexpr std::array<double, 26> kWPrinted = {
    12.13, -2.16, -0.66, -0.39, -0.31, -0.18, -0.09, -0.15, -0.07, -0.05, -0.07, -0.02, -0.21,
    -0.11, -0.06, -0.05, -0.17, -0.12, -0.19, -0.06, -0.20, -0.43, -0.04, -0.02, -0.02, -0.29};
constexpr std::array<double, 26> kRPrinted = {
    0.0,   0.082, 0.183, 0.290, 0.402, 0.518, 0.637, 0.757, 0.880, 1.003, 1.127, 1.378, 1.629,
    1.887, 2.148, 2.412, 2.678, 2.950, 3.226, 3.510, 3.796, 4.534, 5.322, 6.114, 6.909, 7.706};

/// Eq. (2.5) written out here, independently of the block: w'_0 = 1/w_0,
/// w'_i = −w_i / (W_i W_{i−1}), r'_i = Σ_{j≤i} w_j (r_i − r_j).
void eq_2_5(const std::array<double, 26>& w, std::array<double, 26>& wp,
            std::array<double, 26>& rp) {
  double partial = 0.0;
  for (std::size_t i = 0; i < 26; ++i) {
    const double prev = partial;
    partial += w[i];
    wp[i] = i == 0 ? 1.0 / w[0] : -w[i] / (partial * prev);
    rp[i] = 0.0;
    for (std::size_t j = 0; j <= i; ++j) rp[i] += w[j] * (kR[i] - kR[j]);
  }
}

}  // namespace

TEST_CASE("scenario ch2_pi_inverse_table: Eq. (2.5) parameters, Table 2.2, the triangle") {
  const ScenarioRun run("ch2_pi_inverse_table");

  SUBCASE("w'_i and r'_i match Eq. (2.5) applied to Table 2.1 (1e-6)") {
    for (std::size_t i = 0; i < 26; ++i) {
      CAPTURE(i);
      CHECK(std::abs(run.metric("inv_analytic", "w_prime_" + std::to_string(i)) - kWPrime[i]) <
            1e-6);
      CHECK(std::abs(run.metric("inv_analytic", "r_prime_" + std::to_string(i)) - kRPrime[i]) <
            1e-6);
    }
    CHECK(run.metric("inv_analytic", "w_prime_0") == doctest::Approx(1.0 / 0.0824).epsilon(1e-12));
  }

  SUBCASE("Table 2.2 agrees to its printed precision, given Table 2.1's rounding") {
    // The printed Table 2.2 was computed from unrounded weights: each entry may differ from
    // Eq. (2.5) on the rounded Table 2.1 by the first-order effect of ±5e-5 on every w_j, plus
    // half a unit of its own last printed digit. That bound is computed here by finite
    // differences; it stays well below the entries themselves (at most 0.047 V, on r'_25).
    std::array<double, 26> wp{}, rp{};
    eq_2_5(kW, wp, rp);
    std::array<double, 26> bound_w{}, bound_r{};
    for (std::size_t j = 0; j < 26; ++j) {
      std::array<double, 26> w = kW, wp2{}, rp2{};
      const double h = 1e-7;
      w[j] += h;
      eq_2_5(w, wp2, rp2);
      for (std::size_t i = 0; i < 26; ++i) {
        bound_w[i] += std::abs(wp2[i] - wp[i]) / h * 5e-5;
        bound_r[i] += std::abs(rp2[i] - rp[i]) / h * 5e-5;
      }
    }
    for (std::size_t i = 0; i < 26; ++i) {
      CAPTURE(i);
      const double w_block = run.metric("inv_analytic", "w_prime_" + std::to_string(i));
      const double r_block = run.metric("inv_analytic", "r_prime_" + std::to_string(i));
      CHECK(std::abs(w_block - kWPrinted[i]) <= bound_w[i] + 0.005);
      CHECK(std::abs(r_block - kRPrinted[i]) <= bound_r[i] + 0.0005);
      CHECK(bound_r[i] < 0.05);  // the tolerance stays meaningful
    }
    // Table 2.2 used verbatim is not the block's inverse (ERRATA 5): r'_25 differs by 0.022 V.
    CHECK(std::abs(run.metric("inv_analytic", "r_prime_25") - 7.706) > 0.02);
  }

  const std::vector<double> t = run.time();
  REQUIRE(t.size() == 121);
  for (std::size_t k = 0; k < t.size(); ++k) REQUIRE(t[k] == static_cast<double>(k));
  const std::vector<double> u = run.signal("u");
  const std::vector<double> y = run.signal("direct");

  SUBCASE("the direct operator on 0 -> 60 -> 0 V (VALUES.md)") {
    const std::array<double, 6> rising = {1.1258, 2.4064, 3.7856, 5.3061, 6.8891, 8.5186};
    const std::array<double, 6> falling = {7.51377, 6.31824, 4.98400, 3.55141, 1.98647, 0.41007};
    for (std::size_t i = 0; i < 6; ++i) {
      CAPTURE(i);
      CHECK(u[10 * (i + 1)] == doctest::Approx(10.0 * static_cast<double>(i + 1)));
      CHECK(std::abs(y[10 * (i + 1)] - rising[i]) < 5e-5);        // 10, 20, … 60 V rising
      CHECK(std::abs(y[60 + 10 * (i + 1)] - falling[i]) < 5e-6);  // 50, 40, … 0 V falling
    }
    CHECK(std::abs((y[90] - y[30]) - 1.1984) < 5e-5);  // loop width at 30 V
    CHECK(std::abs((y[60] - y[59]) - 0.1669) < 1e-9);  // Σ w_i: every play moves above 55 V
  }

  SUBCASE("inverse∘direct: analytic exact rising, 0.2690 V falling; exact is the identity") {
    CHECK(run.metric("err_analytic_rise", "max_abs_error") < 1e-12);
    CHECK(std::abs(run.metric("err_analytic_fall", "max_abs_error") - 0.2690) < 5e-5);
    CHECK(std::abs(run.metric("err_analytic", "rms_error") - 0.1200) < 5e-5);
    const std::vector<double> u_hat = run.signal("inv_analytic", "u");
    CHECK(std::abs(u_hat[120] - (-0.2690)) < 5e-5);  // the residual at 0 V
    CHECK(run.metric("err_exact", "max_abs_error") < 1e-9);
    const std::vector<double> u_exact = run.signal("inv_exact", "u");
    CHECK(max_diff(t, u, u_exact) < 1e-9);
  }
}
