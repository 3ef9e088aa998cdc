#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
}  // namespace

TEST_CASE("control.discrete_transfer_function: first order, y_k = a·y_{k−1} + b·u_k") {
  // num = [2b], den = [2, −2a] (normalised by den[0] = 2): impulse b·a^k, step b(1 − a^{k+1})/(1 −
  // a).
  const double a = 0.75;
  const double b = 0.5;
  BlockHarness h("control.discrete_transfer_function",
                 {{"num", V{2 * b}}, {"den", V{2.0, -2 * a}}, {"period", 1e-3}});
  for (int k = 0; k < 40; ++k) {
    h.set_input("u", k == 0 ? 1.0 : 0.0);
    h.hit(1e-3 * k);
    CHECK(h.out("y") == doctest::Approx(b * std::pow(a, k)).epsilon(1e-14));
  }
  h.initialize();
  for (int k = 0; k < 40; ++k) {
    h.set_input("u", 1.0);
    h.hit(1e-3 * k);
    CHECK(h.out("y") == doctest::Approx(b * (1 - std::pow(a, k + 1)) / (1 - a)).epsilon(1e-14));
  }
}

TEST_CASE("control.discrete_transfer_function: a pure delay has no feedthrough") {
  // H = z⁻²: y_k = u_{k−2}.
  BlockHarness h("control.discrete_transfer_function",
                 {{"num", V{0.0, 0.0, 1.0}}, {"den", V{1.0}}, {"period", 1.0}});
  CHECK_FALSE(h.block().inputs()[0].feedthrough);
  const V u{3.0, 5.0, 7.0, 11.0, 13.0};
  const V y{0.0, 0.0, 3.0, 5.0, 7.0};
  for (std::size_t k = 0; k < u.size(); ++k) {
    h.set_input("u", u[k]);
    h.hit(static_cast<double>(k));
    CHECK(h.out("y") == y[k]);
  }
  BlockHarness direct("control.discrete_transfer_function",
                      {{"num", V{1.0}}, {"den", V{1.0}}, {"period", 1.0}});
  CHECK(direct.block().inputs()[0].feedthrough);
}

TEST_CASE("control.discrete_transfer_function: second order against its recursion") {
  // y_k = 0.2 u_k + 0.1 u_{k−1} + 1.2 y_{k−1} − 0.5 y_{k−2}, on u_k = sin(k).
  BlockHarness h("control.discrete_transfer_function",
                 {{"num", V{0.2, 0.1}}, {"den", V{1.0, -1.2, 0.5}}, {"period", 1.0}});
  double y1 = 0, y2 = 0, u1 = 0;
  for (int k = 0; k < 200; ++k) {
    const double u = std::sin(k);
    h.set_input("u", u);
    h.hit(k);
    const double y = 0.2 * u + 0.1 * u1 + 1.2 * y1 - 0.5 * y2;
    CHECK(h.out("y") == doctest::Approx(y).epsilon(1e-12));
    y2 = y1;
    y1 = y;
    u1 = u;
  }
}

TEST_CASE("control.discrete_transfer_function: den[0] = 0 names `den`") {
  CHECK(parameter_error("control.discrete_transfer_function",
                        {{"num", V{1.0}}, {"den", V{0.0, 1.0}}, {"period", 1.0}})
            .parameter() == "den");
}
