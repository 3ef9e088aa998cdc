#include <doctest/doctest.h>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using V = std::vector<double>;
}  // namespace

TEST_CASE("math.gain: a number scales elementwise with the width of u") {
  BlockHarness h("math.gain", {{"gain", -2.5}}, {3});
  h.set_input("u", V{1.0, -2.0, 4.0});
  h.eval(0.0);
  CHECK(h.output("y") == V{-2.5, 5.0, -10.0});
  CHECK(h.block().inputs()[0].feedthrough);
}

TEST_CASE("math.gain: an m×n matrix multiplies, u width n and y width m") {
  const Eigen::MatrixXd g{{1.0, 2.0, 3.0}, {-1.0, 0.0, 0.5}};
  BlockHarness h("math.gain", {{"gain", g}});
  CHECK(h.block().inputs()[0].width == 3);
  CHECK(h.block().outputs()[0].width == 2);
  h.set_input("u", V{1.0, 10.0, 100.0});
  h.eval(0.0);
  CHECK(h.output("y") == V{321.0, 49.0});
}
