#include <doctest/doctest.h>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
}  // namespace

TEST_CASE("math.product: ops multiply and divide elementwise") {
  BlockHarness h("math.product", {{"ops", std::string("**/")}}, {2, 2, 2});
  h.set_input("u1", V{2.0, 3.0});
  h.set_input("u2", V{5.0, -1.0});
  h.set_input("u3", V{4.0, 0.5});
  h.eval(0.0);
  CHECK(h.output("y") == V{2.5, -6.0});

  BlockHarness inv("math.product", {{"ops", std::string("/")}});
  inv.set_input("u1", 4.0);
  inv.eval(0.0);
  CHECK(inv.out("y") == 0.25);
}

TEST_CASE("math.product: bad ops and unequal widths are errors naming `ops`") {
  CHECK(parameter_error("math.product", {{"ops", std::string("*+")}}).parameter() == "ops");
  CHECK(parameter_error("math.product", {}, {1, 2}).parameter() == "ops");
}
