// scenarios/ch3_xy_pid_vs_ra.toml (Fig. 3.8, 3.10–3.12): two-axis tracking of 5 Hz (x) and
// 50 Hz (y) sines with coupling on, PID against the robust adaptive controller.
#include <doctest/doctest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "support/scenario_support.hpp"

using namespace piezosim::testing;
using namespace piezosim::testing::scen;

TEST_CASE("scenario ch3_xy_pid_vs_ra: PID good on x, poor on y, robust adaptive good on both") {
  const ScenarioRun run("ch3_xy_pid_vs_ra");
  const double pid_x = run.metric("err_pid_x", "max_error_percent");
  const double pid_y = run.metric("err_pid_y", "max_error_percent");
  const double ra_x = run.metric("err_ra_x", "max_error_percent");
  const double ra_y = run.metric("err_ra_y", "max_error_percent");
  // Paper (steady state, max in % of 60 µm): PID 1 % / 20 %, robust adaptive 1.67 % / 1.71 %.
  MESSAGE("PID x " << pid_x << " %, y " << pid_y << " %; RA x " << ra_x << " %, y " << ra_y
                   << " %");
  CHECK(pid_x < 2.0);   // the low-frequency axis: PID tracks well …
  CHECK(pid_y > 10.0);  // … the 50 Hz one it cannot
  CHECK(ra_x < 2.0);    // the robust adaptive controller tracks both
  CHECK(ra_y < 2.0);
  CHECK(ra_y < pid_y / 5);  // and beats PID by far at 50 Hz
  // Its steady error stays within the ultimate bound (3.36) of its gains (Table 3.4: 17.4 µm).
  const double beta = run.metric("ra_x.ra", "ultimate_bound");
  CHECK(beta == doctest::Approx(1.7391e-5).epsilon(1e-4));
  CHECK(run.metric("err_ra_x", "max_abs_error") < beta);
  CHECK(run.metric("err_ra_y", "max_abs_error") < beta);
  // The transient from the nonzero initial values (x_d(0) = 30 µm, the stage at 0): PID
  // overshoots by a third of it, the robust adaptive controller hardly at all (Fig. 3.8, 3.10).
  const std::vector<double> t = run.time();
  const std::vector<double> ref = run.signal("ref_x");
  auto overshoot = [&](const std::string& stage) {
    const std::vector<double> x = run.signal(stage, "x");
    double worst = 0.0;
    for (std::size_t k = 0; k < t.size() && t[k] < 0.2; ++k) worst = std::max(worst, x[k] - ref[k]);
    return worst;
  };
  const double pid_overshoot = overshoot("stage_pid"), ra_overshoot = overshoot("stage_ra");
  MESSAGE("overshoot on x: PID " << pid_overshoot << " m, RA " << ra_overshoot << " m");
  CHECK(pid_overshoot > 5e-6);
  CHECK(ra_overshoot < pid_overshoot / 5);
  // The sampled s-loop is inside its stability limit of 2 (docs/control.md).
  CHECK(run.metric("ra_y.ra", "boundary_layer_gain") < 1.0);
}
