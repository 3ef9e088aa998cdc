#include <doctest/doctest.h>

#include "support/block_harness.hpp"

namespace {
using piezosim::Rational;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
}  // namespace

TEST_CASE("trajectory.square: switches every half period through its time events") {
  BlockHarness h("trajectory.square", {{"amplitude", 2.0}, {"frequency", 50.0}, {"offset", 1.0}});
  REQUIRE(h.block().time_events().size() == 1);
  CHECK(h.block().time_events()[0].first == Rational{1, 100});
  CHECK(h.block().time_events()[0].period == Rational{1, 100});

  h.advance(0.0);
  CHECK(h.out("y") == 3.0);
  h.advance(0.005);
  CHECK(h.out("y") == 3.0);
  h.eval(0.01);  // last stage before the switch: still high
  CHECK(h.out("y") == 3.0);
  h.advance(0.01);
  CHECK(h.out("y") == -1.0);
  h.advance(0.0199);
  CHECK(h.out("y") == -1.0);
  h.advance(0.02);
  CHECK(h.out("y") == 3.0);
  h.advance(1.015);  // 101 half periods after 0
  CHECK(h.out("y") == -1.0);
  CHECK(h.time_events_fired() == 101);
  CHECK(h.out("dy") == 0.0);
  CHECK(h.out("ddy") == 0.0);
}

TEST_CASE("trajectory.square: the half period of 0.3 Hz is exactly 5/3 s") {
  BlockHarness h("trajectory.square", {{"frequency", 0.3}});
  CHECK(h.block().time_events()[0].first == Rational{5, 3});
  h.advance(5.0);  // three half periods: low
  CHECK(h.out("y") == -1.0);
}

TEST_CASE("trajectory.square: frequency must be positive") {
  CHECK(parameter_error("trajectory.square", {{"frequency", 0.0}}).parameter() == "frequency");
}
