// scenarios/ch5_state_tracking.toml (Fig. 5.5, 5.9, 5.10): the law (5.34) on the C3 rod with
// its exact state, with an observer's, and with none.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "support/scenario_support.hpp"

using piezosim::testing::scen::ScenarioRun;

namespace {
/// max |e(t)| over [t0, t1] of the closed form of (5.35) at ω = 35 000 rad/s (k₁ = 2ω,
/// k₂ = ω²) from e₀ = A sin 60°, ė₀ = A·2πf·cos 60° (the rod starts at rest).
double closed_form_max(double f, double t0, double t1) {
  const double w = 35000.0, a = 10e-6;
  const double e0 = a * std::sin(std::numbers::pi / 3);
  const double de0 = a * 2 * std::numbers::pi * f * std::cos(std::numbers::pi / 3);
  double m = 0;
  for (int k = 0; k <= 2000; ++k) {
    const double t = t0 + (t1 - t0) * k / 2000.0;
    m = std::max(m, std::abs((e0 + (de0 + w * e0) * t) * std::exp(-w * t)));
  }
  return m;
}
}  // namespace

TEST_CASE("ch5_state_tracking: 1 kHz — exact and observed state track, no feedback does not") {
  const ScenarioRun run("ch5_state_tracking");
  // After 1 ms the error of (5.35) is e^{−35}·… ≈ 1e-19 m: round-off.
  CHECK(run.metric("err_full", "max_abs_error") < 1e-15);
  CHECK(run.metric("err_obs", "max_abs_error") < 1e-12);
  // Fig. 5.10: without the state feedback the tip misses by a large part of the 10 µm.
  CHECK(run.metric("err_nofb", "max_abs_error") > 1e-6);
  // ERRATA 13: the observability matrix is rank-deficient in double precision as it stands,
  // well conditioned once scaled.
  CHECK(run.metric("obs", "observability_cond_raw") > 1e16);
  CHECK(run.metric("obs", "observability_cond_scaled") < 1e4);
}

TEST_CASE("ch5_state_tracking: 50 kHz — the error follows (5.35), observer and exact alike") {
  const ScenarioRun run("ch5_state_tracking",
                        "--set ref.frequency=50e3 --set simulation.t_end=2e-4 "
                        "--set err_full.t_from=1e-4 --set err_obs.t_from=1e-4 "
                        "--set err_nofb.t_from=1e-4");
  const double expected = closed_form_max(50e3, 1e-4, 2e-4);
  const double full = run.metric("err_full", "max_abs_error");
  MESSAGE("50 kHz: max |e| after 0.1 ms " << full << " m, (5.35) gives " << expected << " m");
  CHECK(full == doctest::Approx(expected).epsilon(1e-3));
  // Plant and observer start alike at rest: the observed loop is the exact one (Sect. 5.7).
  CHECK(run.metric("err_obs", "max_abs_error") == doctest::Approx(full).epsilon(1e-3));
  CHECK(run.metric("err_nofb", "max_abs_error") > 3 * full);
}

TEST_CASE("ch5_state_tracking: mri is stable with the observer's loop in one partition") {
  // The observer's loop rod_obs → obs → law_obs → rod_obs kept slow (the other two rods fast):
  // stable and accurate at a slow step of 1 µs. Cut by the partition (rod_obs fast, obs slow),
  // the explicit coupling is stable only below 4–5e-7 s (docs/state-tracking.md).
  const std::string mri = "--set solver.method=mri ";
  const ScenarioRun kept(
      "ch5_state_tracking",
      mri + "--set solver.max_step=1e-6 --set 'solver.fast=[\"rod_full\", \"rod_nofb\"]'");
  CHECK(kept.metric("err_obs", "max_abs_error") < 1e-13);
  CHECK(kept.metric("err_full", "max_abs_error") < 1e-15);
  const std::string cut = "--set 'solver.fast=[\"rod_full\", \"rod_obs\", \"rod_nofb\"]' ";
  const ScenarioRun small("ch5_state_tracking", mri + cut + "--set solver.max_step=2e-7");
  const ScenarioRun large("ch5_state_tracking", mri + cut + "--set solver.max_step=5e-7");
  const double e_small = small.metric("err_obs", "max_abs_error");
  const double e_large = large.metric("err_obs", "max_abs_error");
  MESSAGE("observer loop cut: max |e| after 1 ms " << e_small << " m at 2e-7 s, " << e_large
                                                   << " m at 5e-7 s");
  CHECK(e_small < 1e-6);   // stable: 9.4e-8 m, fourth-order in the slow step
  CHECK(e_large > 10e-6);  // beyond the limit the error outgrows the 10 µm reference
}
