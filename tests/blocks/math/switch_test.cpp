#include <doctest/doctest.h>

#include <vector>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using V = std::vector<double>;
}  // namespace

TEST_CASE("math.switch: u1 where c >= threshold, u2 below") {
  BlockHarness h("math.switch", {{"threshold", 0.5}}, {2, 1, 2});
  h.set_input("u1", V{1.0, 2.0});
  h.set_input("u2", V{-1.0, -2.0});
  h.set_input("c", 0.5);  // at the threshold: u1
  h.eval(0.0);
  CHECK(h.output("y") == V{1.0, 2.0});
  h.set_input("c", 0.4999);
  h.eval(0.0);
  CHECK(h.output("y") == V{-1.0, -2.0});
  h.set_input("c", 7.0);
  h.eval(0.0);
  CHECK(h.output("y") == V{1.0, 2.0});
}

TEST_CASE("math.switch: the default threshold is 0") {
  BlockHarness h("math.switch", {});
  h.set_input("u1", 3.0);
  h.set_input("u2", 4.0);
  h.set_input("c", 0.0);
  h.eval(0.0);
  CHECK(h.out("y") == 3.0);
  h.set_input("c", -1e-300);
  h.eval(0.0);
  CHECK(h.out("y") == 4.0);
}
