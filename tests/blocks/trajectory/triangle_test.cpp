#include <doctest/doctest.h>

#include "support/block_harness.hpp"

namespace {
using piezosim::Rational;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
}  // namespace

TEST_CASE("trajectory.triangle: values and slopes at known times") {
  // low −1, high 3, rate 2: corners every 2 s, period 4 s.
  BlockHarness h("trajectory.triangle", {{"low", -1.0}, {"high", 3.0}, {"rate", 2.0}});
  REQUIRE(h.block().time_events().size() == 1);
  CHECK(h.block().time_events()[0].first == Rational{2, 1});
  CHECK(h.block().time_events()[0].period == Rational{2, 1});

  const struct {
    double t, y, dy;
  } expected[] = {
      {0.0, -1.0, 2.0}, {0.5, 0.0, 2.0},   {1.75, 2.5, 2.0},  {2.0, 3.0, -2.0},    {3.0, 1.0, -2.0},
      {4.5, 0.0, 2.0},  {6.25, 2.5, -2.0}, {101.0, 1.0, 2.0}, {1002.0, 3.0, -2.0},
  };
  for (const auto& e : expected) {
    h.advance(e.t);
    CAPTURE(e.t);
    CHECK(h.out("y") == doctest::Approx(e.y).epsilon(1e-12));
    CHECK(h.out("dy") == e.dy);
    CHECK(h.out("ddy") == 0.0);
  }
}

TEST_CASE("trajectory.triangle: up to a corner the old ramp holds, the event turns it") {
  BlockHarness h("trajectory.triangle", {{"low", 0.0}, {"high", 1.0}, {"rate", 4.0}});
  h.eval(0.25);  // the solver's last stage of the step ending at the corner
  CHECK(h.out("y") == 1.0);
  CHECK(h.out("dy") == 4.0);
  h.fire_time_events(0.25);
  h.eval(0.25);
  CHECK(h.out("y") == 1.0);
  CHECK(h.out("dy") == -4.0);
  h.eval(0.3);
  CHECK(h.out("y") == doctest::Approx(0.8).epsilon(1e-14));
}

TEST_CASE("trajectory.triangle: the half period is the exact fraction of the decimals written") {
  // (10e-6 − 0)/1e-3 as doubles is not the double nearest 0.01; the event is still 1/100 s.
  BlockHarness h("trajectory.triangle", {{"low", 0.0}, {"high", 10e-6}, {"rate", 1e-3}});
  CHECK(h.block().time_events()[0].first == Rational{1, 100});
  BlockHarness n("trajectory.triangle", {{"low", -5e-6}, {"high", 15e-6}, {"rate", 2e-3}});
  CHECK(n.block().time_events()[0].first == Rational{1, 100});
}

TEST_CASE("trajectory.triangle: high must exceed low, rate must be positive") {
  CHECK(parameter_error("trajectory.triangle", {{"low", 1.0}, {"high", 1.0}, {"rate", 1.0}})
            .parameter() == "high");
  CHECK(parameter_error("trajectory.triangle", {{"high", 1.0}, {"rate", 0.0}}).parameter() ==
        "rate");
}
