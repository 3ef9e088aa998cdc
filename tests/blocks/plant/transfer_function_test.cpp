#include <doctest/doctest.h>

#include <complex>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
using Complex = std::complex<double>;

// The realisation (A, B, C, D) probed through the block's own calls: A's columns and C from
// unit states with u = 0, B and D from u = 1 at x = 0.
struct Realisation {
  Eigen::MatrixXd a, b, c, d;
};
Realisation probe(BlockHarness& h) {
  const int n = h.block().continuous_state_size();
  Realisation r{Eigen::MatrixXd(n, n), Eigen::MatrixXd(n, 1), Eigen::MatrixXd(1, n),
                Eigen::MatrixXd(1, 1)};
  for (int i = 0; i <= n; ++i) {
    std::fill(h.state().begin(), h.state().end(), 0.0);
    if (i < n) h.state()[i] = 1.0;
    h.set_input("u", i < n ? 0.0 : 1.0);
    const V dx = h.derivatives(0.0);
    h.eval(0.0);
    for (int j = 0; j < n; ++j) (i < n ? r.a(j, i) : r.b(j, 0)) = dx[j];
    (i < n ? r.c(0, i) : r.d(0, 0)) = h.out("y");
  }
  return r;
}
Complex polyval(const V& p, Complex s) {
  Complex v = 0.0;
  for (double c : p) v = v * s + c;
  return v;
}
Complex response(const Realisation& r, Complex s) {
  const long n = r.a.rows();
  const Eigen::MatrixXcd m = s * Eigen::MatrixXcd::Identity(n, n) - r.a.cast<Complex>();
  return (r.c.cast<Complex>() * m.partialPivLu().solve(r.b.cast<Complex>()))(0, 0) + r.d(0, 0);
}
}  // namespace

TEST_CASE("plant.transfer_function: the realisation reproduces num/den, DC gain num(0)/den(0)") {
  const V num{2.0, 3.0, 7.0};
  const V den{2.0, 1.0, 4.0, 8.0};  // strictly proper, den not monic
  BlockHarness h("plant.transfer_function", {{"num", num}, {"den", den}});
  CHECK(h.block().continuous_state_size() == 3);
  CHECK_FALSE(h.block().inputs()[0].feedthrough);
  const Realisation r = probe(h);
  CHECK(r.d(0, 0) == 0.0);
  const double dc = (-r.c * r.a.inverse() * r.b)(0, 0);
  CHECK(dc == doctest::Approx(7.0 / 8.0).epsilon(1e-14));
  for (Complex s : {Complex(0, 1), Complex(0.5, 3.0), Complex(-2.0, 10.0), Complex(0, 100.0)}) {
    const Complex expected = polyval(num, s) / polyval(den, s);
    CHECK(std::abs(response(r, s) - expected) <= 1e-12 * std::abs(expected));
  }
}

TEST_CASE("plant.transfer_function: equal degrees give feedthrough D = num[0]/den[0]") {
  const V num{3.0, 1.0, 2.0};
  const V den{1.0, 5.0, 6.0};
  BlockHarness h("plant.transfer_function", {{"num", num}, {"den", den}});
  CHECK(h.block().inputs()[0].feedthrough);
  const Realisation r = probe(h);
  CHECK(r.d(0, 0) == 3.0);
  for (Complex s : {Complex(0, 0), Complex(0, 2.0), Complex(1.0, -1.0)}) {
    const Complex expected = polyval(num, s) / polyval(den, s);
    CHECK(std::abs(response(r, s) - expected) <= 1e-12 * std::abs(expected));
  }
  // Leading zeros of num do not count: 0·s + 1 over s + 1 is strictly proper.
  BlockHarness lag("plant.transfer_function", {{"num", V{0.0, 1.0}}, {"den", V{1.0, 1.0}}});
  CHECK_FALSE(lag.block().inputs()[0].feedthrough);
  // A pure gain has no state.
  BlockHarness gain("plant.transfer_function", {{"num", V{6.0}}, {"den", V{2.0}}});
  CHECK(gain.block().continuous_state_size() == 0);
  gain.set_input("u", 2.0);
  gain.eval(0.0);
  CHECK(gain.out("y") == 6.0);
}

TEST_CASE("plant.transfer_function: improper or degenerate polynomials are errors") {
  CHECK(
      parameter_error("plant.transfer_function", {{"num", V{1.0, 0.0, 0.0}}, {"den", V{1.0, 1.0}}})
          .parameter() == "num");
  CHECK(parameter_error("plant.transfer_function", {{"num", V{1.0}}, {"den", V{0.0, 1.0}}})
            .parameter() == "den");
  CHECK(parameter_error("plant.transfer_function", {{"num", V{1.0}}, {"den", V{}}}).parameter() ==
        "den");
}
