// hysteresis.preisach: the discretised Preisach operator.
#include <doctest/doctest.h>

#include <random>

#include "framework/error.hpp"
#include "support/hysteresis_support.hpp"

using piezosim::ParameterError;
using piezosim::testing::BlockHarness;
using namespace piezosim::testing::hyst;

TEST_CASE("preisach: hand-computed relay sequence") {
  // Relays (α, β; μ): (1, 1; 1), (2, 1; 0.5), (2, 2; 2).
  Eigen::MatrixXd mu(2, 2);
  mu << 1.0, 0.0, 0.5, 2.0;
  BlockHarness h("hysteresis.preisach",
                 {{"thresholds", std::vector<double>{1, 2}}, {"weights", mu}});
  //   u : 0    1.5  2.5  1.5  0.5  1.0
  //   y : 0    1    3.5  1.5  0    1     (1.5 ≤ β = 2 switches (2, 2) off; 1.0 ≥ α = 1 on)
  const std::vector<double> y = drive(h, {0, 1.5, 2.5, 1.5, 0.5, 1.0});
  const std::vector<double> expected = {0, 1, 3.5, 1.5, 0, 1};
  for (std::size_t k = 0; k < y.size(); ++k) CHECK(y[k] == doctest::Approx(expected[k]));
}

TEST_CASE("preisach: a diagonal weight band equals the one-sided-play PI operator on the grid") {
  // Relays on the half-grid (k + ½)h with μ(i, i − d) = w_d h reproduce Σ w_d z_d, z_d the
  // one-sided play (η = 0) of threshold r_d = d h, at every input on the grid k h.
  const int n = 40;
  const double h = 0.5;
  const std::vector<double> w = {0.08, 0.03, 0.02, 0.015, 0.01, 0.008, 0.005, 0.004};
  std::vector<double> thresholds, r;
  for (int k = 0; k < n; ++k) thresholds.push_back((k + 0.5) * h);
  Eigen::MatrixXd mu = Eigen::MatrixXd::Zero(n, n);
  for (int d = 0; d < static_cast<int>(w.size()); ++d) {
    r.push_back(d * h);
    for (int i = d; i < n; ++i) mu(i, i - d) = w[static_cast<std::size_t>(d)] * h;
  }
  BlockHarness preisach("hysteresis.preisach", {{"thresholds", thresholds}, {"weights", mu}});
  BlockHarness pi("hysteresis.modified_pi",
                  {{"thresholds", r}, {"weights", w}, {"eta", std::vector<double>{0.0}}});
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> step(-6, 6);
  std::vector<double> u{0.0};
  int k = 0;
  for (int s = 0; s < 4000; ++s) {
    k = std::clamp(k + step(rng), 0, n);
    u.push_back(k * h);
  }
  CHECK(max_abs_diff(drive(preisach, u), drive(pi, u)) < 1e-12);
}

TEST_CASE("preisach: wiping-out, and output() is pure") {
  const int n = 30;
  std::vector<double> thresholds;
  thresholds.reserve(n);
  for (int k = 0; k < n; ++k) thresholds.push_back(k * 2.0 + 1.0);
  Eigen::MatrixXd mu = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) mu(i, j) = 0.01 * std::exp(-0.1 * (i - j)) * (1.0 + 0.02 * j);
  }
  const Values p = {{"thresholds", thresholds}, {"weights", mu}};
  BlockHarness a("hysteresis.preisach", p), b("hysteresis.preisach", p);
  const std::vector<double> ya = drive(a, path({0, 55, 10, 40, 20, 35, 25, 45, 5}, 0.25));
  const std::vector<double> yb = drive(b, path({0, 55, 10, 45, 5}, 0.25));
  CHECK(std::abs(ya.back() - yb.back()) < 1e-12);
  // Trial evaluations do not change the staircase.
  for (double trial : {60.0, 0.0, 30.0}) {
    a.set_input("u", trial);
    a.eval(1.0, false);
  }
  a.set_input("u", 20.0);
  a.hit(1.0);
  b.set_input("u", 20.0);
  b.hit(1.0);
  CHECK(a.out("y") == b.out("y"));
}

TEST_CASE("preisach: parameter errors") {
  Eigen::MatrixXd upper(2, 2);
  upper << 1.0, 0.3, 0.0, 1.0;
  CHECK_THROWS_AS(BlockHarness("hysteresis.preisach",
                               {{"thresholds", std::vector<double>{1, 2}}, {"weights", upper}}),
                  ParameterError);
  CHECK_THROWS_AS(
      BlockHarness("hysteresis.preisach", {{"thresholds", std::vector<double>{1, 2, 3}},
                                           {"weights", Eigen::MatrixXd::Identity(2, 2)}}),
      ParameterError);
  CHECK_THROWS_AS(
      BlockHarness("hysteresis.preisach", {{"thresholds", std::vector<double>{2, 1}},
                                           {"weights", Eigen::MatrixXd::Identity(2, 2)}}),
      ParameterError);
}

TEST_CASE("preisach: a 10^6 × 10^6 grid is refused before it is built, naming the limit") {
  // 10^6 thresholds would make 5·10^11 prefix sums (4 TB); the check comes before the weights
  // are even looked at, so a 1 × 1 matrix is enough here.
  std::vector<double> thresholds(1'000'000);
  for (std::size_t i = 0; i < thresholds.size(); ++i) thresholds[i] = static_cast<double>(i);
  const ParameterError e = piezosim::testing::parameter_error(
      "hysteresis.preisach",
      {{"thresholds", thresholds}, {"weights", Eigen::MatrixXd::Identity(1, 1)}});
  CHECK(e.parameter() == "thresholds");
  CHECK(e.message().find("a grid of 1000000 × 1000000 relays") != std::string::npos);
  CHECK(e.message().find("the limit of 4096 × 4096") != std::string::npos);
  // One past the limit is refused the same way (the limit is 4096 levels, not a round 10^k).
  thresholds.resize(4097);
  CHECK(piezosim::testing::parameter_error(
            "hysteresis.preisach",
            {{"thresholds", thresholds}, {"weights", Eigen::MatrixXd::Identity(1, 1)}})
            .message()
            .find("a grid of 4097 × 4097") != std::string::npos);
}
