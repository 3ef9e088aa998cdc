#include <doctest/doctest.h>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
}  // namespace

TEST_CASE("math.saturation: clips each entry to [lower, upper]") {
  BlockHarness h("math.saturation", {{"lower", -1.0}, {"upper", 2.0}}, {4});
  h.set_input("u", V{-5.0, -1.0, 0.5, 7.0});
  h.eval(0.0);
  CHECK(h.output("y") == V{-1.0, -1.0, 0.5, 2.0});

  BlockHarness one_sided("math.saturation", {{"upper", 0.0}});
  one_sided.set_input("u", -1e300);
  one_sided.eval(0.0);
  CHECK(one_sided.out("y") == -1e300);
}

TEST_CASE("math.saturation: lower above upper names `upper`") {
  CHECK(parameter_error("math.saturation", {{"lower", 1.0}, {"upper", 0.0}}).parameter() ==
        "upper");
}
