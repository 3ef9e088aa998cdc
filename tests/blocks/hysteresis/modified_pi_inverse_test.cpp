// hysteresis.modified_pi_inverse: Eq. (2.5) (analytic) and the exact numerical inverse, against
// Table 2.1 → Table 2.2 reference values (ERRATA 3–5).
#include <doctest/doctest.h>

#include <random>

#include "blocks/hysteresis/play_operator.hpp"
#include "framework/error.hpp"
#include "support/hysteresis_support.hpp"

using piezosim::ParameterError;
using piezosim::testing::BlockHarness;
using namespace piezosim::testing::hyst;

namespace {

// Reference values: Eq. (2.5) applied to Table 2.1, full precision (6 decimals).
const double kWPrime[] = {12.135922, -2.155882, -0.660375, -0.399058, -0.314755, -0.181252,
                          -0.084316, -0.150275, -0.066531, -0.045932, -0.071139, -0.019185,
                          -0.205119, -0.107504, -0.064247, -0.051771, -0.173055, -0.123360,
                          -0.195026, -0.059429, -0.204987, -0.437349, -0.036258, -0.023944,
                          -0.015862, -0.297696};
const double kRPrime[] = {0.000000, 0.082400, 0.182600, 0.289900, 0.402000, 0.518200, 0.636900,
                          0.756800, 0.878900, 1.002000, 1.125800, 1.375600, 1.626000, 1.883000,
                          2.143600, 2.406400, 2.671000, 2.941800, 3.217200, 3.500200, 3.785600,
                          4.520600, 5.306100, 6.096100, 6.889100, 7.684100};

Values with_method(Values v, const std::string& method) {
  v["method"] = method;
  return v;
}

struct RoundTrip {
  std::vector<double> u, y, u_hat;
};

/// u → direct modified PI → y → inverse block → û.
RoundTrip round_trip(const Values& direct, const std::string& method,
                     const std::vector<double>& u) {
  BlockHarness d("hysteresis.modified_pi", direct);
  BlockHarness inv("hysteresis.modified_pi_inverse", with_method(direct, method));
  RoundTrip rt;
  rt.u = u;
  rt.y = drive(d, u);
  rt.u_hat = drive(inv, rt.y, "y", "u");
  return rt;
}

class Sink : public piezosim::MetricSink {
 public:
  void metric(const std::string&, const std::string& name, double value,
              const std::string&) override {
    values[name] = value;
  }
  std::map<std::string, double> values;
};

}  // namespace

TEST_CASE("modified_pi_inverse: Table 2.1 -> w'_i, r'_i of Eq. (2.5)") {
  const auto inv = piezosim::hysteresis::pi_inverse_parameters(kTable21Thresholds, kTable21Weights);
  REQUIRE(inv.weights.size() == 26);
  for (int i = 0; i < 26; ++i) {
    CHECK(std::abs(inv.weights[i] - kWPrime[i]) < 1e-6);
    CHECK(std::abs(inv.thresholds[i] - kRPrime[i]) < 1e-6);
  }
  // The block computes the same and reports them as metrics.
  BlockHarness h("hysteresis.modified_pi_inverse", with_method(table21_values(), "analytic"));
  Sink sink;
  h.block().report(sink);
  CHECK(std::abs(sink.values.at("w_prime_0") - kWPrime[0]) < 1e-6);
  CHECK(std::abs(sink.values.at("r_prime_25") - kRPrime[25]) < 1e-6);
  CHECK(sink.values.size() == 52);
}

TEST_CASE("modified_pi_inverse: analytic inverse on the 0 -> 60 -> 0 V triangle") {
  const RoundTrip rt = round_trip(table21_values(), "analytic", path({0, 60, 0}, 1.0));
  double rising = 0.0;
  double falling = 0.0;
  double sum_sq = 0.0;
  for (std::size_t k = 0; k < rt.u.size(); ++k) {
    const double e = rt.u_hat[k] - rt.u[k];
    sum_sq += e * e;
    if (k <= 60) {
      rising = std::max(rising, std::abs(e));
    } else {
      falling = std::max(falling, std::abs(e));
    }
  }
  CHECK(rising < 1e-12);                     // exact on the ascending branch
  CHECK(std::abs(falling - 0.2690) < 5e-4);  // ERRATA 3: 0.269 V
  CHECK(std::abs((rt.u_hat.back() - rt.u.back()) + 0.2690) < 5e-4);  // −0.269 V at the end
  const double rms = std::sqrt(sum_sq / static_cast<double>(rt.u.size()));
  CHECK(std::abs(rms - 0.1200) < 5e-3);
}

TEST_CASE("modified_pi_inverse: eta' = 1 instead of eta leaves 3.655 V") {
  // The inverse operator with the classical play (η' = 1), built directly from Eq. (2.5).
  const auto inv = piezosim::hysteresis::pi_inverse_parameters(kTable21Thresholds, kTable21Weights);
  piezosim::hysteresis::PlayBank classical_inverse(inv.thresholds, std::vector<double>(26, 1.0),
                                                   inv.weights, std::vector<double>(26, 0.0));
  BlockHarness d("hysteresis.modified_pi", table21_values());
  const std::vector<double> u = path({0, 60, 0}, 1.0);
  const std::vector<double> y = drive(d, u);
  double worst = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double u_hat = classical_inverse.output(y[k]);
    classical_inverse.commit(y[k]);
    worst = std::max(worst, std::abs(u_hat - u[k]));
  }
  CHECK(std::abs(worst - 3.655) < 5e-3);
}

TEST_CASE("modified_pi_inverse: exact inverse is the identity to 1e-9") {
  SUBCASE("triangle") {
    const RoundTrip rt = round_trip(table21_values(), "exact", path({0, 60, 0}, 1.0));
    CHECK(max_abs_diff(rt.u, rt.u_hat) < 1e-9);
  }
  SUBCASE("random multi-loop input, Table 2.1") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> d(-4.0, 4.0);
    std::vector<double> u{0.0};
    for (int k = 0; k < 5000; ++k) u.push_back(std::clamp(u.back() + d(rng), 0.0, 60.0));
    const RoundTrip rt = round_trip(table21_values(), "exact", u);
    CHECK(max_abs_diff(rt.u, rt.u_hat) < 1e-9);
  }
  SUBCASE("inputs below zero and beyond the last threshold") {
    const RoundTrip rt = round_trip(table21_values(), "exact", path({0, 80, -20, 70, -5}, 0.7));
    CHECK(max_abs_diff(rt.u, rt.u_hat) < 1e-9);
  }
}

TEST_CASE("modified_pi_inverse: analytic inverse is exact for a uniform eta") {
  Values direct = table21_values();
  for (double eta : {1.0, 0.4, 2.0}) {
    direct["eta"] = std::vector<double>{eta};
    const RoundTrip rt =
        round_trip(direct, "analytic", path({0, 60, 10, 45, 25, 55, 0, 30, 20}, 0.5));
    CHECK(max_abs_diff(rt.u, rt.u_hat) < 1e-10);
  }
}

TEST_CASE("modified_pi_inverse: non-zero initial states (Eq. (2.5) z'_0, ERRATA 4)") {
  // A reachable state: the classical operator after 0 → 40 → 15.
  const std::vector<double> r = {0, 2, 5, 9, 14};
  const std::vector<double> w = {0.3, 0.1, 0.08, 0.05, 0.04};
  piezosim::hysteresis::PlayBank bank(r, std::vector<double>(5, 1.0), w,
                                      std::vector<double>(5, 0.0));
  for (double x : {0.0, 40.0, 15.0}) bank.commit(x);
  const std::vector<double> z0 = bank.states();
  const Values direct = {
      {"thresholds", r}, {"weights", w}, {"eta", std::vector<double>{1.0}}, {"initial_states", z0}};
  for (const char* method : {"analytic", "exact"}) {
    CAPTURE(method);
    const RoundTrip rt = round_trip(direct, method, path({15, 30, 5, 45, 0}, 0.5));
    CHECK(max_abs_diff(rt.u, rt.u_hat) < 1e-10);
  }
}

TEST_CASE("modified_pi_inverse: output() is pure") {
  BlockHarness inv("hysteresis.modified_pi_inverse", with_method(table21_values(), "exact"));
  drive(inv, {0.0, 5.0}, "y", "u");
  for (double trial : {8.0, 1.0, 3.0}) {
    inv.set_input("y", trial);
    inv.eval(2.0, false);
  }
  inv.set_input("y", 3.0);
  inv.hit(2.0);
  BlockHarness ref("hysteresis.modified_pi_inverse", with_method(table21_values(), "exact"));
  CHECK(drive(ref, {0.0, 5.0, 3.0}, "y", "u").back() == inv.out("u"));
}

TEST_CASE("modified_pi_inverse: output() twice or not at all before commit changes nothing") {
  const std::vector<double> y = path({0, 6, 1, 4, 2, 7, 0}, 0.25);
  for (const char* method : {"analytic", "exact"}) {
    CAPTURE(method);
    BlockHarness plain("hysteresis.modified_pi_inverse", with_method(table21_values(), method));
    const std::vector<double> reference = drive(plain, y, "y", "u");
    BlockHarness twice("hysteresis.modified_pi_inverse", with_method(table21_values(), method));
    BlockHarness never("hysteresis.modified_pi_inverse", with_method(table21_values(), method));
    for (std::size_t k = 0; k < y.size(); ++k) {
      const double t = static_cast<double>(k);
      twice.set_input("y", y[k]);
      twice.eval(t);
      twice.hit(t);
      CHECK(twice.out("u") == reference[k]);
      never.set_input("y", y[k]);
      if (k % 5 == 0) {
        never.hit(t);
        CHECK(never.out("u") == reference[k]);
      } else {
        never.block().commit(never.context(t));
      }
    }
  }
}

TEST_CASE("modified_pi_inverse: parameter errors") {
  const auto make = [](std::vector<double> r, std::vector<double> w, const char* method) {
    return BlockHarness("hysteresis.modified_pi_inverse", {{"thresholds", r},
                                                           {"weights", w},
                                                           {"eta", std::vector<double>{1.0}},
                                                           {"method", std::string(method)}});
  };
  CHECK_THROWS_AS(make({1, 2}, {1, 1}, "analytic"), ParameterError);        // r_0 ≠ 0
  CHECK_THROWS_AS(make({0, 2, 1}, {1, 1, 1}, "analytic"), ParameterError);  // not sorted
  CHECK_THROWS_AS(make({0, 2}, {0, 1}, "exact"), ParameterError);           // w_0 = 0
  CHECK_THROWS_AS(make({0, 2}, {1, -0.5}, "exact"), ParameterError);        // not monotone
  CHECK_THROWS_AS(make({0, 2}, {1, -1.5}, "analytic"), ParameterError);     // W_1 < 0
  CHECK_NOTHROW(make({0, 2}, {1, -0.5}, "analytic"));
}

TEST_CASE("modified_pi_inverse: corrected descending factors eta'_i = D_i / r'_i - 1") {
  // Exact for every history when d_i = (1 + η_i) r_i increases; η' = η for a uniform η.
  const std::vector<double> r = {0, 1, 2, 4, 7, 11, 16, 22, 30, 40};
  const std::vector<double> w = {0.08, 0.02, 0.01, 0.015, 0.01, 0.008, 0.006, 0.01, 0.004, 0.006};
  const std::vector<double> eta = {0.35, 1.5, 1.1, 0.9, 0.8, 0.7, 0.65, 0.6, 0.5, 0.45};
  const auto inv = piezosim::hysteresis::pi_inverse_parameters(r, w);
  const auto run = [&](const std::vector<double>& eta_prime, const std::vector<double>& u) {
    piezosim::hysteresis::PlayBank direct(r, eta, w, std::vector<double>(r.size(), 0.0));
    piezosim::hysteresis::PlayBank inverse(inv.thresholds, eta_prime, inv.weights,
                                           std::vector<double>(r.size(), 0.0));
    double worst = 0.0;
    for (double x : u) {
      const double y = direct.output(x);
      direct.commit(x);
      worst = std::max(worst, std::abs(inverse.output(y) - x));
      inverse.commit(y);
    }
    return worst;
  };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-5.0, 5.0);
  std::vector<double> u{0.0};
  for (int k = 0; k < 5000; ++k) u.push_back(std::clamp(u.back() + d(rng), 0.0, 60.0));
  CHECK(run(piezosim::hysteresis::pi_inverse_descending_factors(r, w, eta), u) < 1e-10);
  CHECK(run(eta, u) > 0.1);  // the paper's η' = η
  const auto uniform =
      piezosim::hysteresis::pi_inverse_descending_factors(r, w, std::vector<double>(r.size(), 0.7));
  for (std::size_t i = 1; i < r.size(); ++i) CHECK(uniform[i] == doctest::Approx(0.7));
  // Table 2.1 (d_i not monotone): not exact, but 0.0076 V instead of 0.269 V on the triangle.
  const auto t21 = piezosim::hysteresis::pi_inverse_descending_factors(
      kTable21Thresholds, kTable21Weights, kTable21Eta);
  const auto inv21 =
      piezosim::hysteresis::pi_inverse_parameters(kTable21Thresholds, kTable21Weights);
  piezosim::hysteresis::PlayBank direct(kTable21Thresholds, kTable21Eta, kTable21Weights,
                                        std::vector<double>(26, 0.0));
  piezosim::hysteresis::PlayBank inverse(inv21.thresholds, t21, inv21.weights,
                                         std::vector<double>(26, 0.0));
  double worst = 0.0;
  for (double x : path({0, 60, 0}, 1.0)) {
    const double y = direct.output(x);
    direct.commit(x);
    worst = std::max(worst, std::abs(inverse.output(y) - x));
    inverse.commit(y);
  }
  CHECK(std::abs(worst - 0.0076) < 5e-4);
}
