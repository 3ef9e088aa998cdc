// hysteresis.modified_pi: Eq. (2.3)–(2.4) with ERRATA 1–2, against Table 2.1 reference values.
#include <doctest/doctest.h>

#include <random>

#include "framework/error.hpp"
#include "support/hysteresis_support.hpp"

using piezosim::ParameterError;
using piezosim::testing::BlockHarness;
using namespace piezosim::testing::hyst;

namespace {
std::vector<double> random_walk(unsigned seed, int n, double lo, double hi, double step) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-step, step);
  std::vector<double> v{0.5 * (lo + hi)};
  for (int k = 1; k < n; ++k) v.push_back(std::clamp(v.back() + d(rng), lo, hi));
  return v;
}
}  // namespace

TEST_CASE("modified_pi: eta = 1 equals the classical operator") {
  const std::vector<double> r = {0, 0.5, 1.5, 3, 7};
  const std::vector<double> w = {0.3, 0.2, 0.15, 0.1, 0.05};
  BlockHarness classical("hysteresis.prandtl_ishlinskii", {{"thresholds", r}, {"weights", w}});
  BlockHarness modified("hysteresis.modified_pi",
                        {{"thresholds", r}, {"weights", w}, {"eta", std::vector<double>{1.0}}});
  const std::vector<double> u = random_walk(7, 2000, -10, 10, 1.5);
  const std::vector<double> a = drive(classical, u);
  const std::vector<double> b = drive(modified, u);
  CHECK(max_abs_diff(a, b) == 0.0);
}

TEST_CASE("modified_pi: eta = 0 is the one-sided play max(x - r, min(x, z)) (ERRATA 2)") {
  const std::vector<double> r = {0, 1, 2.5, 6};
  const std::vector<double> w = {0.4, 0.3, 0.2, 0.1};
  BlockHarness h("hysteresis.modified_pi",
                 {{"thresholds", r}, {"weights", w}, {"eta", std::vector<double>{0.0}}});
  const std::vector<double> u = random_walk(11, 1000, 0, 20, 2.0);
  const std::vector<double> y = drive(h, u);
  std::vector<double> z(r.size(), 0.0);
  double worst = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    double expected = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      z[i] = std::max(u[k] - r[i], std::min(u[k], z[i]));
      expected += w[i] * z[i];
    }
    worst = std::max(worst, std::abs(expected - y[k]));
  }
  CHECK(worst == 0.0);
  // ... and not the classical operator: 0 → 10 → 9 holds the classical play but not this one.
  BlockHarness one("hysteresis.modified_pi", {{"thresholds", std::vector<double>{2}},
                                              {"weights", std::vector<double>{1}},
                                              {"eta", std::vector<double>{0}}});
  const std::vector<double> y1 = drive(one, {0, 10, 9});
  CHECK(y1[1] == doctest::Approx(8));
  CHECK(y1[2] == doctest::Approx(8));  // min(9, 8) = 8: still inside [x − r, x]
  const std::vector<double> y2 = drive(one, {7});
  CHECK(y2[0] == doctest::Approx(7));  // the one-sided play follows x down at once
}

TEST_CASE("modified_pi: Table 2.1 on the 0 -> 60 -> 0 V triangle (reference values)") {
  BlockHarness h("hysteresis.modified_pi", table21_values());
  const std::vector<double> u = path({0, 60, 0}, 1.0);
  const std::vector<double> y = drive(h, u);
  // Reference values (zero initial state), rising 10..60 V, then falling 50..0 V.
  const double rising[] = {1.1258, 2.4064, 3.7856, 5.3061, 6.8891, 8.5186};
  const double falling[] = {7.51377, 6.31824, 4.98400, 3.55141, 1.98647, 0.41007};
  for (std::size_t k = 0; k < 6; ++k) {
    CHECK(std::abs(y[10 * (k + 1)] - rising[k]) < 6e-5);        // printed to 4 decimals
    CHECK(std::abs(y[60 + 10 * (k + 1)] - falling[k]) < 6e-6);  // printed to 5 decimals
  }
  // The rising values are exactly r'_i = Σ_{j≤i} w_j (r_i − r_j) (thresholds 10, 20, 30 …).
  CHECK(std::abs(y[10] - 1.1258) < 1e-12);
  CHECK(std::abs(y[30] - 3.7856) < 1e-12);
  double sum_w = 0.0;
  for (double w : kTable21Weights) sum_w += w;
  CHECK(sum_w == doctest::Approx(0.1669));
  CHECK(std::abs((y[90] - y[30]) - 1.1984) < 6e-5);  // loop width at 30 V
}

TEST_CASE("modified_pi: rate independence (the same path at two speeds)") {
  BlockHarness fine("hysteresis.modified_pi", table21_values());
  BlockHarness coarse("hysteresis.modified_pi", table21_values());
  const std::vector<double> knots = {0, 45, 12, 38, 20, 60, 5, 30};
  const std::vector<double> uf = path(knots, 0.05);
  const std::vector<double> uc = path(knots, 1.0);
  const std::vector<double> yf = drive(fine, uf);
  const std::vector<double> yc = drive(coarse, uc);
  // Every coarse sample is also a fine sample (a multiple of 1 V on the same segment).
  std::size_t j = 0;
  double worst = 0.0;
  for (std::size_t k = 0; k < uc.size(); ++k) {
    while (j < uf.size() && std::abs(uf[j] - uc[k]) > 1e-9) ++j;
    REQUIRE(j < uf.size());
    worst = std::max(worst, std::abs(yf[j] - yc[k]));
  }
  CHECK(worst < 1e-12);
}

TEST_CASE("modified_pi: common eta broadcast and parameter errors") {
  BlockHarness a("hysteresis.modified_pi", {{"thresholds", std::vector<double>{0, 2}},
                                            {"weights", std::vector<double>{1, 1}},
                                            {"eta", std::vector<double>{0.5}}});
  BlockHarness b("hysteresis.modified_pi", {{"thresholds", std::vector<double>{0, 2}},
                                            {"weights", std::vector<double>{1, 1}},
                                            {"eta", std::vector<double>{0.5, 0.5}}});
  const std::vector<double> u = {0, 5, 1, 4, 0};
  CHECK(max_abs_diff(drive(a, u), drive(b, u)) == 0.0);
  CHECK_THROWS_AS(
      BlockHarness("hysteresis.modified_pi", {{"thresholds", std::vector<double>{0, 2, 3}},
                                              {"weights", std::vector<double>{1, 1, 1}},
                                              {"eta", std::vector<double>{0.5, 0.5}}}),
      ParameterError);
  CHECK_THROWS_AS(BlockHarness("hysteresis.modified_pi", {{"thresholds", std::vector<double>{0, 2}},
                                                          {"weights", std::vector<double>{1, 1}},
                                                          {"eta", std::vector<double>{-0.5}}}),
                  ParameterError);
}
