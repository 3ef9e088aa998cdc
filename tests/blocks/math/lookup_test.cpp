#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "support/block_harness.hpp"

namespace {
using piezosim::ParamValue;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;

std::map<std::string, ParamValue> table(const std::string& interpolation,
                                        const std::string& extrapolation = "clip") {
  return {{"x", V{0.0, 1.0, 3.0}},
          {"y", V{10.0, 20.0, 0.0}},
          {"interpolation", interpolation},
          {"extrapolation", extrapolation}};
}

double look_up(BlockHarness& h, double u) {
  h.set_input("u", u);
  h.eval(0.0);
  return h.out("y");
}
}  // namespace

TEST_CASE("math.lookup: linear interpolation, clipped at the ends") {
  BlockHarness h("math.lookup", table("linear"));
  CHECK(look_up(h, 0.0) == 10.0);
  CHECK(look_up(h, 0.25) == 12.5);  // 10 + 0.25·10
  CHECK(look_up(h, 1.0) == 20.0);
  CHECK(look_up(h, 2.5) == 5.0);  // 20 + 1.5·(−10)
  CHECK(look_up(h, 3.0) == 0.0);
  CHECK(look_up(h, -7.0) == 10.0);
  CHECK(look_up(h, 9.0) == 0.0);
}

TEST_CASE("math.lookup: linear extrapolation continues the end segments") {
  BlockHarness h("math.lookup", table("linear", "linear"));
  CHECK(look_up(h, -1.0) == 0.0);   // 10 − 1·10
  CHECK(look_up(h, 5.0) == -20.0);  // 0 + 2·(−10)
  CHECK(look_up(h, 2.0) == 10.0);
}

TEST_CASE("math.lookup: hold takes the breakpoint at or left of u") {
  BlockHarness h("math.lookup", table("hold"));
  CHECK(look_up(h, 0.0) == 10.0);
  CHECK(look_up(h, 0.999) == 10.0);
  CHECK(look_up(h, 1.0) == 20.0);
  CHECK(look_up(h, 2.999) == 20.0);
  CHECK(look_up(h, 3.0) == 0.0);
  CHECK(look_up(h, -1.0) == 10.0);
  CHECK(look_up(h, 4.0) == 0.0);
}

TEST_CASE("math.lookup: nearest takes the closer breakpoint, a tie the right one") {
  BlockHarness h("math.lookup", table("nearest"));
  CHECK(look_up(h, 0.49) == 10.0);
  CHECK(look_up(h, 0.5) == 20.0);
  CHECK(look_up(h, 1.99) == 20.0);
  CHECK(look_up(h, 2.0) == 0.0);
  CHECK(look_up(h, -1.0) == 10.0);
  CHECK(look_up(h, 4.0) == 0.0);
}

TEST_CASE("math.lookup: each entry of a wide input is looked up") {
  BlockHarness h("math.lookup", table("linear"), {3});
  h.set_input("u", V{0.5, 2.0, 10.0});
  h.eval(0.0);
  CHECK(h.output("y") == V{15.0, 10.0, 0.0});
}

TEST_CASE("math.lookup: bad tables name the parameter at fault") {
  CHECK(parameter_error("math.lookup", {{"x", V{0.0, 1.0, 1.0}}, {"y", V{0.0, 1.0, 2.0}}})
            .parameter() == "x");
  CHECK(parameter_error("math.lookup", {{"x", V{1.0, 0.0}}, {"y", V{0.0, 1.0}}}).parameter() ==
        "x");
  CHECK(parameter_error("math.lookup", {{"x", V{0.0}}, {"y", V{0.0}}}).parameter() == "x");
  CHECK(parameter_error("math.lookup", {{"x", V{0.0, 1.0}}, {"y", V{0.0, 1.0, 2.0}}}).parameter() ==
        "y");
  CHECK(parameter_error("math.lookup", table("hold", "linear")).parameter() == "extrapolation");
  CHECK(parameter_error("math.lookup", table("linear", "linear")).parameter() == "<none>");
}
