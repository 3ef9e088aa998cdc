// PI identification core: Lawson–Hanson NNLS, weight fits and the η search, on synthetic data
// produced by the direct operator.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "blocks/hysteresis/pi_identification.hpp"
#include "support/hysteresis_support.hpp"

using namespace piezosim::hysteresis;
using piezosim::testing::BlockHarness;
using namespace piezosim::testing::hyst;

namespace {

/// A Fig. 2.5-like identification input over 0–60 V: reversals of decreasing, then
/// increasing amplitude around several centres, so that every threshold is excited.
std::vector<double> identification_input() {
  std::vector<double> knots = {0, 60};
  for (int k = 1; k <= 12; ++k) {
    knots.push_back(2.5 * k);
    knots.push_back(60 - 2.5 * k);
  }
  for (double c : {15.0, 30.0, 45.0}) {
    for (double a : {1.0, 2.5, 4.0, 7.0, 11.0}) {
      knots.push_back(std::clamp(c - a, 0.0, 60.0));
      knots.push_back(std::clamp(c + a, 0.0, 60.0));
    }
  }
  knots.push_back(0);
  return path(knots, 0.25);
}

std::vector<double> simulate(const Values& params, const std::vector<double>& u) {
  BlockHarness h("hysteresis.modified_pi", params);
  return drive(h, u);
}

void check_kkt(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, const NnlsResult& r) {
  REQUIRE(r.converged);
  const Eigen::VectorXd w = a.transpose() * (b - a * r.x);
  const double scale = a.cwiseAbs().colwise().sum().maxCoeff() * b.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < r.x.size(); ++i) {
    CHECK(r.x[i] >= 0.0);
    if (r.x[i] > 0.0) {
      CHECK(std::abs(w[i]) < 1e-10 * scale);
    } else {
      CHECK(w[i] < 1e-10 * scale);
    }
  }
}

}  // namespace

TEST_CASE("nnls: a small problem with an active constraint") {
  Eigen::MatrixXd a(3, 2);
  a << 1, 0, 0, 1, 1, 1;
  Eigen::VectorXd b(3);
  b << 1, -1, 0;
  const NnlsResult r = nnls(a, b);
  CHECK(r.converged);
  CHECK(r.x[0] == doctest::Approx(0.5));
  CHECK(r.x[1] == 0.0);
  CHECK(r.residual_norm == doctest::Approx(std::sqrt(1.5)));
  const NnlsResult rn = nnls_normal(a.transpose() * a, a.transpose() * b, b.squaredNorm());
  CHECK(rn.x[0] == doctest::Approx(0.5));
  CHECK(rn.x[1] == 0.0);
}

TEST_CASE("nnls: KKT conditions on random problems, equals least squares when positive") {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int m = 30 + trial, n = 4 + trial % 9;
    Eigen::MatrixXd a(m, n);
    Eigen::VectorXd b(m);
    for (int i = 0; i < m; ++i) {
      b[i] = g(rng);
      for (int j = 0; j < n; ++j) a(i, j) = g(rng);
    }
    check_kkt(a, b, nnls(a, b));
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(50, 6);
  Eigen::VectorXd x_true(6);
  x_true << 0.5, 1.0, 2.0, 0.1, 3.0, 0.7;
  const Eigen::VectorXd b = a * x_true;
  CHECK((nnls(a, b).x - x_true).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("pi identification: recovers Table 2.1 weights to 1e-8 from noise-free data") {
  const std::vector<double> u = identification_input();
  SUBCASE("modified operator, eta known") {
    const std::vector<double> y = simulate(table21_values(), u);
    const PiFit fit = fit_pi_weights(u, y, kTable21Thresholds, kTable21Eta);
    REQUIRE(fit.weights.size() == 26);
    for (std::size_t i = 0; i < 26; ++i)
      CHECK(std::abs(fit.weights[i] - kTable21Weights[i]) < 1e-8);
    CHECK(fit.errors.max_abs < 1e-9);
  }
  SUBCASE("classical operator") {
    Values p = table21_values();
    p["eta"] = std::vector<double>{1.0};
    const std::vector<double> y = simulate(p, u);
    const PiFit fit = fit_pi_weights(u, y, kTable21Thresholds, std::vector<double>(26, 1.0));
    for (std::size_t i = 0; i < 26; ++i)
      CHECK(std::abs(fit.weights[i] - kTable21Weights[i]) < 1e-8);
  }
  SUBCASE("zero weights stay zero (the non-negativity is active)") {
    std::vector<double> w = kTable21Weights;
    for (std::size_t i : {3u, 8u, 17u}) w[i] = 0.0;
    Values p = table21_values();
    p["weights"] = w;
    const std::vector<double> y = simulate(p, u);
    const PiFit fit = fit_pi_weights(u, y, kTable21Thresholds, kTable21Eta);
    for (std::size_t i = 0; i < 26; ++i) CHECK(std::abs(fit.weights[i] - w[i]) < 1e-8);
  }
}

TEST_CASE("pi identification: the offset is fitted free of sign") {
  const std::vector<double> u = identification_input();
  std::vector<double> y = simulate(table21_values(), u);
  for (double& v : y) v -= 0.75;
  const PiFit fit = fit_pi_weights(u, y, kTable21Thresholds, kTable21Eta, /*fit_offset=*/true);
  CHECK(fit.offset == doctest::Approx(-0.75).epsilon(1e-9));
  for (std::size_t i = 0; i < 26; ++i) CHECK(std::abs(fit.weights[i] - kTable21Weights[i]) < 1e-8);
}

TEST_CASE("pi identification: common eta recovered by the outer search") {
  const std::vector<double> u = identification_input();
  Values p = table21_values();
  p["eta"] = std::vector<double>{0.6};
  const std::vector<double> y = simulate(p, u);
  const PiFit fit = fit_modified_pi(u, y, kTable21Thresholds, EtaSearch::kCommon);
  CHECK(std::abs(fit.eta[5] - 0.6) < 1e-6);
  CHECK(fit.eta[0] == 1.0);  // r_0 = 0: η has no effect
  for (std::size_t i = 0; i < 26; ++i) CHECK(std::abs(fit.weights[i] - kTable21Weights[i]) < 1e-6);
}

TEST_CASE("pi identification: per-operator eta by coordinate descent") {
  const std::vector<double> r = {0, 2, 5, 10, 20};
  const std::vector<double> w = {0.08, 0.02, 0.015, 0.01, 0.02};
  const std::vector<double> eta = {1.0, 0.4, 1.6, 0.8, 0.3};
  const std::vector<double> u = identification_input();
  const std::vector<double> y = simulate({{"thresholds", r}, {"weights", w}, {"eta", eta}}, u);
  const PiFit common = fit_modified_pi(u, y, r, EtaSearch::kCommon);
  const PiFit per = fit_modified_pi(u, y, r, EtaSearch::kPerOperator);
  double eta_error = 0.0;
  double weight_error = 0.0;
  for (std::size_t i = 1; i < r.size(); ++i)
    eta_error = std::max(eta_error, std::abs(per.eta[i] - eta[i]));
  for (std::size_t i = 0; i < r.size(); ++i) {
    weight_error = std::max(weight_error, std::abs(per.weights[i] - w[i]));
  }
  MESSAGE("per-operator eta: max |eta error| " << eta_error << ", max |w error| " << weight_error
                                               << ", RMS " << per.errors.rms << " (common "
                                               << common.errors.rms << ")");
  CHECK(per.errors.rms < 1e-3 * common.errors.rms);
  for (std::size_t i = 1; i < r.size(); ++i) CHECK(std::abs(per.eta[i] - eta[i]) < 1e-4);
  for (std::size_t i = 0; i < r.size(); ++i) CHECK(std::abs(per.weights[i] - w[i]) < 1e-6);
}

TEST_CASE("pi identification: the modified operator beats the classical one on asymmetric data") {
  // The paper's comparison (Fig. 2.6): data from Table 2.1's modified operator, fitted by the
  // classical operator with an offset against the modified one with a common η.
  const std::vector<double> u = identification_input();
  const std::vector<double> y = simulate(table21_values(), u);
  const PiFit classical =
      fit_pi_weights(u, y, kTable21Thresholds, std::vector<double>(26, 1.0), true);
  EtaSearchOptions options;
  options.fit_offset = true;
  const PiFit modified = fit_modified_pi(u, y, kTable21Thresholds, EtaSearch::kCommon, options);
  CHECK(modified.errors.max_percent < classical.errors.max_percent);
  CHECK(modified.errors.mean_abs < classical.errors.mean_abs);
}

TEST_CASE("reference curves of memory_polynomial from a major loop") {
  const std::vector<double> u = path({0, 100, 0}, 0.5);
  std::vector<double> y;
  for (std::size_t k = 0; k < u.size(); ++k)
    y.push_back(k <= 200 ? cubic_fa(u[k]) : cubic_fd(u[k]));
  const ReferenceCurveFit fit = fit_reference_curves(u, y, 3);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(std::abs(fit.ascending[i] - kCubicAscending[i]) < 1e-9);
    CHECK(std::abs(fit.descending[i] - kCubicDescending[i]) < 1e-9);
  }
  CHECK(fit.rms_ascending < 1e-10);
}
