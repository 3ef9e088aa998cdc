#include <doctest/doctest.h>

#include <vector>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
}  // namespace

TEST_CASE("math.dead_zone: zero inside, the excess over the nearer edge outside") {
  BlockHarness h("math.dead_zone", {{"lower", -1.0}, {"upper", 2.0}}, {6});
  h.set_input("u", V{-4.0, -1.0, 0.0, 2.0, 2.5, 10.0});
  h.eval(0.0);
  CHECK(h.output("y") == V{-3.0, 0.0, 0.0, 0.0, 0.5, 8.0});
}

TEST_CASE("math.dead_zone: lower above upper names `upper`") {
  CHECK(parameter_error("math.dead_zone", {{"lower", 1.0}, {"upper", 0.0}}).parameter() == "upper");
  CHECK(parameter_error("math.dead_zone", {{"lower", 1.0}, {"upper", 1.0}}).parameter() ==
        "<none>");
}
