#include <doctest/doctest.h>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;
}  // namespace

TEST_CASE("math.demux: splits u into pieces of the given widths") {
  BlockHarness h("math.demux", {{"widths", V{1.0, 2.0}}});
  CHECK(h.block().inputs()[0].width == 3);
  REQUIRE(h.block().outputs().size() == 2);
  CHECK(h.block().outputs()[1].name == "y2");
  h.set_input("u", V{1.0, 2.0, 3.0});
  h.eval(0.0);
  CHECK(h.output("y1") == V{1.0});
  CHECK(h.output("y2") == V{2.0, 3.0});
}

TEST_CASE("math.demux: widths are required whole numbers >= 1") {
  CHECK(parameter_error("math.demux", {}).parameter() == "widths");
  CHECK(parameter_error("math.demux", {{"widths", V{1.0, 0.0}}}).parameter() == "widths");
  CHECK(parameter_error("math.demux", {{"widths", V{2.5}}}).parameter() == "widths");
}
