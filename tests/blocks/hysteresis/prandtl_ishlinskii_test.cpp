// hysteresis.prandtl_ishlinskii: the classical operator, Eq. (2.1)–(2.2) with ERRATA 1.
#include <doctest/doctest.h>

#include <random>

#include "framework/error.hpp"
#include "support/hysteresis_support.hpp"

using piezosim::ParameterError;
using piezosim::testing::BlockHarness;
using namespace piezosim::testing::hyst;

TEST_CASE("prandtl_ishlinskii: hand-computed sequence") {
  // r = 0, 1, 2; w = 1, 0.5, 0.25; zero initial states. By hand, per operator:
  //   x    : 0    2    3    1    0    2.5
  //   z_0  : 0    2    3    1    0    2.5
  //   z_1  : 0    1    2    2    1    1.5
  //   z_2  : 0    0    1    1    1    1
  //   y    : 0    2.5  4.25 2.25 0.75 3.5
  BlockHarness h("hysteresis.prandtl_ishlinskii", {{"thresholds", std::vector<double>{0, 1, 2}},
                                                   {"weights", std::vector<double>{1, 0.5, 0.25}}});
  const std::vector<double> y = drive(h, {0, 2, 3, 1, 0, 2.5});
  const std::vector<double> expected = {0, 2.5, 4.25, 2.25, 0.75, 3.5};
  for (std::size_t k = 0; k < y.size(); ++k)
    CHECK(y[k] == doctest::Approx(expected[k]).epsilon(1e-15));
}

TEST_CASE("prandtl_ishlinskii: weights multiply each operator's own state (ERRATA 1)") {
  // With the printed form (weighted output fed back) the loop of a small weight collapses.
  // With the state-based form the play holds: a single operator of weight 0.01 and r = 5 keeps
  // its state on reversal, so 0 → 20 → 12 gives 0.01·15 both at 20 and at 12.
  BlockHarness h("hysteresis.prandtl_ishlinskii",
                 {{"thresholds", std::vector<double>{5}}, {"weights", std::vector<double>{0.01}}});
  const std::vector<double> y = drive(h, {0, 20, 12});
  CHECK(y[1] == doctest::Approx(0.15));
  CHECK(y[2] == doctest::Approx(0.15));
}

TEST_CASE("prandtl_ishlinskii: initial states and reset") {
  BlockHarness h("hysteresis.prandtl_ishlinskii",
                 {{"thresholds", std::vector<double>{0, 2}},
                  {"weights", std::vector<double>{1, 1}},
                  {"initial_states", std::vector<double>{0, 1.5}}});
  // x = 0: z_1 = max(−2, min(2, 1.5)) = 1.5.
  h.set_input("u", 0.0);
  h.hit(0);
  CHECK(h.out("y") == doctest::Approx(1.5));
  h.set_input("u", 5.0);
  h.hit(1);
  CHECK(h.out("y") == doctest::Approx(8.0));
  h.initialize();
  h.set_input("u", 0.0);
  h.hit(2);
  CHECK(h.out("y") == doctest::Approx(1.5));
}

TEST_CASE("prandtl_ishlinskii: output() is pure, only commit() changes the memory") {
  BlockHarness h("hysteresis.prandtl_ishlinskii", {{"thresholds", std::vector<double>{0, 1, 3}},
                                                   {"weights", std::vector<double>{1, 0.5, 0.25}}});
  drive(h, {0, 4});
  // Trial stages at other inputs, several times at the same time.
  for (double trial : {10.0, -3.0, 2.0, 10.0}) {
    h.set_input("u", trial);
    h.eval(2.0, false);
  }
  h.set_input("u", 2.0);
  h.eval(2.0, false);
  const double first = h.out("y");
  h.eval(2.0, false);
  CHECK(h.out("y") == first);
  // Same as a fresh operator given 0, 4, 2.
  BlockHarness ref("hysteresis.prandtl_ishlinskii",
                   {{"thresholds", std::vector<double>{0, 1, 3}},
                    {"weights", std::vector<double>{1, 0.5, 0.25}}});
  CHECK(drive(ref, {0, 4, 2}).back() == first);
}

TEST_CASE("prandtl_ishlinskii: wiping-out and return-point memory") {
  const Values p = {{"thresholds", std::vector<double>{0, 1, 2, 4, 8}},
                    {"weights", std::vector<double>{0.5, 0.2, 0.1, 0.1, 0.05}}};
  BlockHarness a("hysteresis.prandtl_ishlinskii", p);
  BlockHarness b("hysteresis.prandtl_ishlinskii", p);
  // Minor loops between 4 and 12 inside 0 → 20 → 2 → 15, then 18: same as 0 → 20 → 2 → 18.
  const std::vector<double> ya = drive(a, path({0, 20, 2, 15, 6, 12, 8, 11, 15, 18, 3}, 0.5));
  const std::vector<double> yb = drive(b, path({0, 20, 2, 18, 3}, 0.5));
  CHECK(std::abs(ya.back() - yb.back()) < 1e-12);
}

TEST_CASE("prandtl_ishlinskii: parameter errors") {
  CHECK_THROWS_AS(
      BlockHarness("hysteresis.prandtl_ishlinskii", {{"thresholds", std::vector<double>{0, 1}},
                                                     {"weights", std::vector<double>{1}}}),
      ParameterError);
  CHECK_THROWS_AS(
      BlockHarness("hysteresis.prandtl_ishlinskii", {{"thresholds", std::vector<double>{0, -1}},
                                                     {"weights", std::vector<double>{1, 1}}}),
      ParameterError);
  CHECK_THROWS_AS(BlockHarness("hysteresis.prandtl_ishlinskii",
                               {{"thresholds", std::vector<double>{0, 1, 2}},
                                {"weights", std::vector<double>{1, 1, 1}},
                                {"initial_states", std::vector<double>{0, 1}}}),
                  ParameterError);
}
