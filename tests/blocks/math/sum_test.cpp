#include <doctest/doctest.h>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
}  // namespace

TEST_CASE("math.sum: one input per sign, elementwise signed sum") {
  BlockHarness h("math.sum", {{"signs", std::string("+-+")}}, {2, 2, 2});
  REQUIRE(h.block().inputs().size() == 3);
  CHECK(h.block().inputs()[2].name == "u3");
  CHECK(h.block().outputs()[0].width == 2);
  h.set_input("u1", V{1.0, 2.0});
  h.set_input("u2", V{10.0, 20.0});
  h.set_input("u3", V{100.0, 200.0});
  h.eval(0.0);
  CHECK(h.output("y") == V{91.0, 182.0});

  BlockHarness neg("math.sum", {{"signs", std::string("-")}});
  neg.set_input("u1", 3.0);
  neg.eval(0.0);
  CHECK(neg.out("y") == -3.0);
}

TEST_CASE("math.sum: the default is u1 + u2") {
  BlockHarness h("math.sum", {});
  h.set_input("u1", 1.5);
  h.set_input("u2", 2.0);
  h.eval(0.0);
  CHECK(h.out("y") == 3.5);
}

TEST_CASE("math.sum: bad signs and unequal widths are errors naming `signs`") {
  CHECK(parameter_error("math.sum", {{"signs", std::string("+*")}}).parameter() == "signs");
  CHECK(parameter_error("math.sum", {{"signs", std::string("")}}).parameter() == "signs");
  const auto e = parameter_error("math.sum", {{"signs", std::string("++")}}, {2, 3});
  CHECK(e.parameter() == "signs");
  CHECK(e.message().find("u2 has 3") != std::string::npos);
}
