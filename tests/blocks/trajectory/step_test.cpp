#include <doctest/doctest.h>

#include "support/block_harness.hpp"

namespace {
using piezosim::Rational;
using piezosim::testing::BlockHarness;
}  // namespace

TEST_CASE("trajectory.step: the switch is a time event at the exact fraction of `time`") {
  BlockHarness h("trajectory.step", {{"time", 0.25}, {"initial", -1.0}, {"final", 3.0}});
  REQUIRE(h.block().time_events().size() == 1);
  CHECK(h.block().time_events()[0].first == Rational{1, 4});
  CHECK(h.block().time_events()[0].period.is_zero());

  h.advance(0.1);
  CHECK(h.out("y") == -1.0);
  // The solver's last stage lands on t = 0.25 before the event: the old value still holds.
  h.eval(0.25);
  CHECK(h.out("y") == -1.0);
  h.fire_time_events(0.25);
  CHECK(h.time_events_fired() == 1);
  h.eval(0.25);
  CHECK(h.out("y") == 3.0);
  h.advance(10.0);
  CHECK(h.out("y") == 3.0);
  CHECK(h.out("dy") == 0.0);
  CHECK(h.out("ddy") == 0.0);

  h.initialize();  // a new run starts before the step again
  h.eval(1.0);
  CHECK(h.out("y") == -1.0);
}

TEST_CASE("trajectory.step: a step at t = 0 is in effect at the first output") {
  BlockHarness h("trajectory.step", {{"final", 2.0}});  // time = 0, initial = 0 by default
  h.eval(0.0);
  CHECK(h.out("y") == 2.0);
  h.fire_time_events(0.0);  // the engine fires the event due at 0: harmless
  h.eval(0.0);
  CHECK(h.out("y") == 2.0);
}

TEST_CASE("trajectory.step: an exact fraction time is kept exact") {
  BlockHarness h("trajectory.step", {{"time", std::string("1/3000")}});
  CHECK(h.block().time_events()[0].first == Rational{1, 3000});
}
