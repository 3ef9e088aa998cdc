#include <doctest/doctest.h>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
}  // namespace

TEST_CASE("math.mux: concatenates inferred-width inputs in order") {
  BlockHarness h("math.mux", {{"inputs", std::int64_t{3}}}, {1, 2, 1});
  CHECK(h.block().outputs()[0].width == 4);
  h.set_input("u1", V{1.0});
  h.set_input("u2", V{2.0, 3.0});
  h.set_input("u3", V{4.0});
  h.eval(0.0);
  CHECK(h.output("y") == V{1.0, 2.0, 3.0, 4.0});
}

TEST_CASE("math.mux: widths fix the input widths") {
  BlockHarness h("math.mux", {{"widths", V{2.0, 1.0}}});
  CHECK(h.block().inputs().size() == 2);
  CHECK(h.block().inputs()[0].width == 2);
  CHECK(h.block().outputs()[0].width == 3);
  h.set_input("u1", V{5.0, 6.0});
  h.set_input("u2", V{7.0});
  h.eval(0.0);
  CHECK(h.output("y") == V{5.0, 6.0, 7.0});
  CHECK(parameter_error("math.mux", {{"widths", V{1.5}}}).parameter() == "widths");
}

TEST_CASE("math.mux: a mux of 10^6 inputs is refused before any port is declared") {
  const auto e = parameter_error("math.mux", {{"inputs", std::int64_t{1'000'000}}});
  CHECK(e.parameter() == "inputs");
  CHECK(e.message().find("1000000") != std::string::npos);  // what was asked for
  CHECK(e.message().find("4096") != std::string::npos);     // the limit
  const auto w = parameter_error("math.mux", {{"widths", V(1'000'000, 1.0)}});
  CHECK(w.parameter() == "widths");
  CHECK(w.message().find("declares 1000000 inputs; a mux takes at most 4096") != std::string::npos);
  // Widths each within the limit whose sum is not: summed in 64 bits, refused by name.
  const auto sum = parameter_error("math.mux", {{"widths", V(4, 500'000.0)}});
  CHECK(sum.parameter() == "widths");
  CHECK(sum.message().find("y would have 2000000 entries") != std::string::npos);
  CHECK(parameter_error("math.mux", {{"widths", V{2e6}}}).message().find("1000000") !=
        std::string::npos);
  BlockHarness at_limit("math.mux", {{"inputs", std::int64_t{4096}}}, std::vector<int>(4096, 1));
  CHECK(at_limit.block().outputs()[0].width == 4096);
}
