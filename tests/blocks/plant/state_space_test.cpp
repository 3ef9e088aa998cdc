#include <doctest/doctest.h>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
using Eigen::MatrixXd;

MatrixXd mat(int r, int c, std::initializer_list<double> v) {
  MatrixXd m(r, c);
  auto it = v.begin();
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = *it++;
  return m;
}
}  // namespace

TEST_CASE("plant.state_space: dx/dt = A x + B u and y = C x + D u") {
  const MatrixXd a = mat(2, 2, {0, 1, -4, -0.5});
  const MatrixXd b = mat(2, 2, {1, 0, 2, 3});
  const MatrixXd c = mat(3, 2, {1, 0, 0, 1, 1, 1});
  const MatrixXd d = mat(3, 2, {0, 0, 0.5, 0, 0, -1});
  BlockHarness h("plant.state_space",
                 {{"A", a}, {"B", b}, {"C", c}, {"D", d}, {"x0", V{1.0, -2.0}}});
  CHECK(h.block().inputs()[0].width == 2);
  CHECK(h.block().outputs()[0].width == 3);
  CHECK(h.block().inputs()[0].feedthrough);
  CHECK(h.state() == V{1.0, -2.0});

  h.state() = V{0.5, 2.0};
  h.set_input("u", V{3.0, -1.0});
  // A x = (2, −2 − 1) = (2, −3); B u = (3, 6 − 3) = (3, 3)
  CHECK(h.derivatives(0.0) == V{5.0, 0.0});
  h.eval(0.0);
  // C x = (0.5, 2, 2.5); D u = (0, 1.5, 1)
  CHECK(h.output("y") == V{0.5, 3.5, 3.5});
}

TEST_CASE("plant.state_space: without D there is no feedthrough, a row B is read as a column") {
  BlockHarness h("plant.state_space",
                 {{"A", mat(2, 2, {0, 1, -1, 0})}, {"B", V{0.0, 1.0}}, {"C", V{1.0, 0.0}}});
  CHECK_FALSE(h.block().inputs()[0].feedthrough);
  CHECK(h.block().inputs()[0].width == 1);
  h.state() = V{2.0, 3.0};
  h.set_input("u", 5.0);
  CHECK(h.derivatives(0.0) == V{3.0, 3.0});
  h.eval(0.0);
  CHECK(h.out("y") == 2.0);
  // D = 0 written as a scalar also means no feedthrough.
  BlockHarness z("plant.state_space", {{"A", -1.0}, {"B", 1.0}, {"C", 1.0}, {"D", 0.0}});
  CHECK_FALSE(z.block().inputs()[0].feedthrough);
}

TEST_CASE("plant.state_space: wrong dimensions name the matrix and the sizes") {
  const MatrixXd a = mat(2, 2, {0, 1, -1, 0});
  auto e = parameter_error("plant.state_space",
                           {{"A", mat(2, 3, {1, 2, 3, 4, 5, 6})}, {"B", 1.0}, {"C", 1.0}});
  CHECK(e.parameter() == "A");
  CHECK(e.message().find("2×3") != std::string::npos);
  e = parameter_error("plant.state_space",
                      {{"A", a}, {"B", mat(3, 1, {1, 2, 3})}, {"C", V{1.0, 0.0}}});
  CHECK(e.parameter() == "B");
  CHECK(e.message().find("3×1") != std::string::npos);
  e = parameter_error("plant.state_space", {{"A", a}, {"B", V{0.0, 1.0}}, {"C", V{1.0, 0.0, 0.0}}});
  CHECK(e.parameter() == "C");
  e = parameter_error("plant.state_space",
                      {{"A", a}, {"B", V{0.0, 1.0}}, {"C", V{1.0, 0.0}}, {"D", V{1.0, 2.0}}});
  CHECK(e.parameter() == "D");
  CHECK(e.message().find("1×1") != std::string::npos);
  e = parameter_error("plant.state_space",
                      {{"A", a}, {"B", V{0.0, 1.0}}, {"C", V{1.0, 0.0}}, {"x0", V{1.0}}});
  CHECK(e.parameter() == "x0");
}
