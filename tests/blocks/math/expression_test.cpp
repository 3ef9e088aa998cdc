#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "framework/diagram.hpp"
#include "framework/error.hpp"
#include "framework/scenario.hpp"
#include "support/allocation_counter.hpp"
#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
}  // namespace

TEST_CASE("math.expression: the issue's formula over three inputs") {
  BlockHarness h("math.expression", {{"expression", std::string("u1*sin(u2) + 0.5*u3^2")}});
  REQUIRE(h.block().inputs().size() == 3);
  CHECK(h.block().inputs()[2].name == "u3");
  for (double a : {0.0, 1.5, -2.0}) {
    h.set_input("u1", a);
    h.set_input("u2", 0.25 * a + 0.1);
    h.set_input("u3", 3.0 - a);
    h.eval(0.0);
    CHECK(
        h.out("y") ==
        doctest::Approx(a * std::sin(0.25 * a + 0.1) + 0.5 * (3.0 - a) * (3.0 - a)).epsilon(1e-15));
  }
}

TEST_CASE("math.expression: n is the highest input named, a constant has no inputs") {
  BlockHarness h("math.expression", {{"expression", std::string("2*u4")}});
  CHECK(h.block().inputs().size() == 4);
  h.set_input("u4", 1.25);
  h.eval(0.0);
  CHECK(h.out("y") == 2.5);
  BlockHarness c("math.expression", {{"expression", std::string("2^0.5 + 1")}});
  CHECK(c.block().inputs().empty());
  c.eval(0.0);
  CHECK(c.out("y") == doctest::Approx(std::sqrt(2.0) + 1).epsilon(1e-15));
}

TEST_CASE("math.expression: errors name `expression` and the column") {
  const auto syntax =
      parameter_error("math.expression", {{"expression", std::string("u1 * (u2 +")}});
  CHECK(syntax.parameter() == "expression");
  CHECK(syntax.message().find("column") != std::string::npos);
  const auto unknown = parameter_error("math.expression", {{"expression", std::string("u1 + x")}});
  CHECK(unknown.parameter() == "expression");
  CHECK(unknown.message().find("`x`") != std::string::npos);
  CHECK(parameter_error("math.expression", {{"expression", std::string("u0 + 1")}}).parameter() ==
        "expression");
}

TEST_CASE("math.expression: output() allocates nothing") {
  BlockHarness h("math.expression", {{"expression", std::string("u1*sin(u2) + 0.5*u3^2")}});
  h.set_input("u1", 1.0);
  h.set_input("u2", 0.5);
  h.eval(0.0);
  const piezosim::testing::AllocationCounter counter;  // set_input allocates: not in here
  for (int k = 0; k < 100; ++k) h.eval(0.0);
  CHECK(counter.count() == 0);
  CHECK(h.out("y") == doctest::Approx(std::sin(0.5)).epsilon(1e-15));
}

TEST_CASE("math.expression: a syntax error is located at its TOML line and column") {
  try {
    const piezosim::Scenario s = piezosim::parse_scenario(
        "[simulation]\nt_end = 1.0\n[[block]]\nname = \"f\"\ntype = \"math.expression\"\n"
        "expression = \"u1 * (u2 +\"\n",
        "test.toml");
    (void)piezosim::Diagram::build(s);
    FAIL("no error");
  } catch (const piezosim::Error& e) {
    const std::string what = e.what();
    CAPTURE(what);
    CHECK(what.find("test.toml:6") != std::string::npos);
    CHECK(what.find("Unexpected end of expression at column 11 of \"u1 * (u2 +\"") !=
          std::string::npos);
  }
}
