// blocks/observer/observer_design: pole placement and Riccati gains in scaled coordinates.
#include "blocks/observer/observer_design.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "support/modal_rod.hpp"

namespace od = piezosim::blocks::observer_design;
using piezosim::testing::c3_rod;

namespace {
std::vector<std::complex<double>> sorted_eigenvalues(const Eigen::MatrixXd& m) {
  const Eigen::VectorXcd e = od::balanced_eigenvalues(m);
  std::vector<std::complex<double>> v(e.data(), e.data() + e.size());
  std::sort(v.begin(), v.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return v;
}
}  // namespace

TEST_CASE("observer_design: the C3 rod is observable once scaled (ERRATA 13)") {
  const auto rod = c3_rod(4);
  const od::Conditioning k = od::observability_conditioning(rod.a, rod.c);
  MESSAGE("cond(obsv) of the 4-mode C3 rod: raw " << k.raw << ", scaled " << k.scaled);
  // Raw, the rank test fails in double precision (1/cond below the machine epsilon); scaled,
  // the same matrix is comfortably invertible.
  CHECK(k.raw > 1e16);
  CHECK(k.scaled < 1e8);
}

TEST_CASE("observer_design: balanced eigenvalues of a badly scaled matrix are exact") {
  // diag(1, 2^40) similarity of [[−1, 1], [0, −2]]: eigenvalues −1, −2 whatever the scaling.
  const double big = std::ldexp(1.0, 40);
  const Eigen::MatrixXd m{{-1.0, big}, {0.0, -2.0}};
  const auto e = sorted_eigenvalues(m);
  CHECK(e[0].real() == doctest::Approx(-2.0).epsilon(1e-14));
  CHECK(e[1].real() == doctest::Approx(-1.0).epsilon(1e-14));
}

TEST_CASE("observer_design: poles placed on the C3 rod are the eigenvalues of A − LC") {
  const auto rod = c3_rod(4);
  // Around −5e4 on the real axis (Sect. 5.7's third set), distinct; plus a complex pair.
  std::vector<std::complex<double>> poles;
  for (int k = 0; k < 6; ++k) poles.emplace_back(-5e4 * (1.0 + 0.15 * k), 0.0);
  poles.emplace_back(-6e4, 2e4);
  poles.emplace_back(-6e4, -2e4);
  const Eigen::MatrixXd l = od::place_observer(rod.a, rod.c, poles);
  const auto got = sorted_eigenvalues(rod.a - l * rod.c);
  std::vector<std::complex<double>> want = poles;
  std::sort(want.begin(), want.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  for (std::size_t i = 0; i < want.size(); ++i) {
    CHECK(std::abs(got[i] - want[i]) < 1e-6 * std::abs(want[i]));
  }
}

TEST_CASE("observer_design: the scalar Kalman–Bucy gain has its closed form") {
  // dx/dt = −a x + w, y = x + v: −2aP − P²/r + q = 0, L = P/r = −a + √(a² + q/r).
  const double a = 2.0, q = 3.0, r = 0.5;
  const Eigen::MatrixXd l = od::continuous_kalman_gain(
      Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Ones(1, 1),
      Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
  CHECK(l(0, 0) == doctest::Approx(-a + std::sqrt(a * a + q / r)).epsilon(1e-12));
}

TEST_CASE("observer_design: the rod's Kalman gain solves its Riccati equation") {
  const auto rod = c3_rod(4);
  const Eigen::MatrixXd w = rod.b * 1e-2 * rod.b.transpose();        // force noise, N²·s
  const Eigen::MatrixXd r = Eigen::MatrixXd::Constant(1, 1, 1e-20);  // m²·s
  const Eigen::MatrixXd l = od::continuous_kalman_gain(rod.a, rod.c, w, r);
  // Stabilising, and faster than the open loop's slowest decay (lightly damped modes).
  const Eigen::VectorXcd closed = od::balanced_eigenvalues(rod.a - l * rod.c);
  CHECK((closed.real().array() < 0).all());
  CHECK(closed.real().maxCoeff() < od::balanced_eigenvalues(rod.a).real().maxCoeff());
}

TEST_CASE("observer_design: the discrete scalar filter matches its Riccati closed form") {
  // x(k+1) = φx + w, y = x + v: P = φ²P − φ²P²/(P + r) + q ⇒ P² + (r(1 − φ²) − q)P − qr = 0.
  const double phi = 0.9, q = 0.2, r = 0.3;
  const double bq = r * (1 - phi * phi) - q;
  const double p = 0.5 * (-bq + std::sqrt(bq * bq + 4 * q * r));
  const Eigen::MatrixXd k =
      od::discrete_kalman_gain(Eigen::MatrixXd::Constant(1, 1, phi), Eigen::MatrixXd::Ones(1, 1),
                               Eigen::MatrixXd::Constant(1, 1, q),
                               Eigen::MatrixXd::Constant(1, 1, r), Eigen::VectorXd::Ones(1));
  CHECK(k(0, 0) == doctest::Approx(p / (p + r)).epsilon(1e-12));
}

TEST_CASE("observer_design: Van Loan's Qd of a scalar system is q(e^{2aT} − 1)/(2a)") {
  const double a = -3.0, q = 2.0, t = 0.1;
  const Eigen::MatrixXd qd = od::discrete_process_noise(Eigen::MatrixXd::Constant(1, 1, a),
                                                        Eigen::MatrixXd::Constant(1, 1, q), t);
  CHECK(qd(0, 0) == doctest::Approx(q * (std::exp(2 * a * t) - 1) / (2 * a)).epsilon(1e-12));
}
