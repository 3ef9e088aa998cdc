// scenarios/ch2_memory_units.toml (Fig. 2.11 / 2.19): the exponential memory model with one,
// two and three memory units (open allocation) on an input that needs three; the true stage is
// the unlimited model plus a weak creep (its error floor, 0.01 µm).
#include <doctest/doctest.h>

#include "support/scenario_support.hpp"

using namespace piezosim::testing;
using namespace piezosim::testing::scen;

namespace {
constexpr double kPass1 = 23.0;    // s: the input reaches 70 V again (first dominant extremum)
constexpr double kPass2 = 29.0;    // s: the input reaches 30 V again (second)
constexpr double kFloor = 0.0101;  // µm: the creep term, c·τ·rate = 0.001 · 1 · 10
}  // namespace

TEST_CASE("scenario ch2_memory_units: error near zero until the lost extremum, then divergence") {
  const ScenarioRun run("ch2_memory_units");
  const std::vector<double> t = run.time();
  const std::vector<double> u = run.signal("u");
  const std::vector<double> full = run.signal("full");
  const std::vector<double> stage = run.signal("stage");
  const std::vector<double> m1 = run.signal("m1"), m2 = run.signal("m2"), m3 = run.signal("m3");

  // The input: the dominant extrema are passed where the header says.
  CHECK(u[row_at(t, kPass1)] == doctest::Approx(70.0).epsilon(1e-12));
  CHECK(u[row_at(t, kPass2)] == doctest::Approx(30.0).epsilon(1e-12));
  CHECK(run.metric("full", "peak_turning_points") == 4.0);  // four stored at once

  SUBCASE("the creep floor is the only error of a model with enough memory") {
    CHECK(max_diff(t, stage, full) < kFloor);
    CHECK(max_diff(t, stage, full) > 0.009);  // the stage is richer than the model
    CHECK(max_diff(t, m3, full) < 1e-12);     // three units: the unlimited model exactly
    CHECK(run.metric("e3", "max_abs_error") < kFloor);
  }

  SUBCASE("one unit: exact until 70 V is passed at t = 23 s, diverged after") {
    CHECK(max_diff(t, m1, full, 0.0, kPass1) < 1e-12);
    CHECK(run.metric("e1_before", "max_abs_error") < kFloor);
    CHECK(max_diff(t, m1, full, kPass1, kPass1 + 0.5) > 0.05);  // within 0.5 s
    CHECK(run.metric("e1_after", "max_abs_error") > 0.5);
    CHECK(run.metric("e1_after", "max_abs_error") > 40 * run.metric("e1_before", "max_abs_error"));
  }

  SUBCASE("two units: exact until 30 V is passed at t = 29 s, diverged after") {
    CHECK(max_diff(t, m2, full, 0.0, kPass2) < 1e-12);
    CHECK(run.metric("e2_before", "max_abs_error") < kFloor);
    CHECK(max_diff(t, m2, full, kPass2, kPass2 + 0.5) > 0.05);
    CHECK(run.metric("e2_after", "max_abs_error") > 0.4);
    // Two units survive the first pass that one unit does not.
    CHECK(max_diff(t, m2, full, kPass1, kPass2) < 1e-12);
  }

  SUBCASE("the error falls as the units grow to the needed number") {
    const double r1 = run.metric("e1", "rms_error");
    const double r2 = run.metric("e2", "rms_error");
    const double r3 = run.metric("e3", "rms_error");
    CHECK(r1 > 1.3 * r2);
    CHECK(r2 > 10 * r3);
    // Regression values of this run (µm), see the scenario header.
    CHECK(run.metric("e1", "max_abs_error") == doctest::Approx(0.636).epsilon(0.01));
    CHECK(run.metric("e2", "max_abs_error") == doctest::Approx(0.452).epsilon(0.01));
  }
}
