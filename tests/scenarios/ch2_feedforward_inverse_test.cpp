// scenarios/ch2_feedforward_inverse.toml (Fig. 2.22–2.24, Table 2.4): inverse memory-model
// feedforward with 1…N units against the best linear gain, on the ±1 µm/s profile (xa) and
// on the multi-frequency trajectory (xb).
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "support/scenario_support.hpp"

using namespace piezosim::testing;
using namespace piezosim::testing::scen;

namespace {

struct Err {
  double max_percent, rms;
};

Err err(const ScenarioRun& run, const std::string& controller) {
  return {run.metric("err_" + controller, "max_error_percent"),
          run.metric("err_" + controller, "rms_error")};
}

/// Least-squares line u = g x + b.
std::pair<double, double> line_fit(const std::vector<double>& x, const std::vector<double>& u) {
  const double n = static_cast<double>(x.size());
  double mx = 0, mu = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    mx += x[k] / n;
    mu += u[k] / n;
  }
  double sxx = 0, sxu = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxu += (x[k] - mx) * (u[k] - mu);
  }
  const double g = sxu / sxx;
  return {g, mu - g * mx};
}

}  // namespace

TEST_CASE(
    "scenario ch2_feedforward_inverse: error falls with memory units, one unit loses to a line") {
  const ScenarioRun run("ch2_feedforward_inverse");

  SUBCASE("xa, the +-1 um/s profile: needs four units") {
    const Err e1 = err(run, "inv1_a"), e2 = err(run, "inv2_a"), e3 = err(run, "inv3_a"),
              e4 = err(run, "inv4_a"), lin = err(run, "lin_a");
    CAPTURE(e1.max_percent);
    CAPTURE(e2.max_percent);
    CAPTURE(e3.max_percent);
    CAPTURE(e4.max_percent);
    CAPTURE(lin.max_percent);
    // Table 2.4's pattern: falling with the units up to the needed four …
    CHECK(e1.max_percent > e2.max_percent);
    CHECK(e2.max_percent > e3.max_percent);
    CHECK(e3.max_percent > e4.max_percent);
    CHECK(e1.rms > e2.rms);
    CHECK(e2.rms > e3.rms);
    CHECK(e3.rms > e4.rms);
    // … with one unit worse than the best linear controller, four far better.
    CHECK(e1.max_percent > lin.max_percent);
    CHECK(e1.rms > lin.rms);
    CHECK(e4.max_percent < lin.max_percent / 5);
    CHECK(e4.rms < lin.rms / 10);
    CHECK(e4.max_percent < 1.5);
    // Four units are what the unlimited inverse needs on this profile.
    CHECK(run.metric("inv4_a", "peak_turning_points") == 4.0);
    CHECK(run.metric("stage_inv4_a_h", "peak_turning_points") == 4.0);
    // Regression values of this run (paper: line 7.43 %, 1–4 units 8.66, 1.90, 1.27, 1.04 %).
    CHECK(lin.max_percent == doctest::Approx(16.8).epsilon(0.01));
    CHECK(e1.max_percent == doctest::Approx(28.4).epsilon(0.01));
    CHECK(e4.max_percent == doctest::Approx(1.40).epsilon(0.01));
  }

  SUBCASE("xb, the multi-frequency trajectory: needs five units") {
    const Err e1 = err(run, "inv1_b"), e3 = err(run, "inv3_b"), e5 = err(run, "inv5_b"),
              lin = err(run, "lin_b");
    CAPTURE(e1.max_percent);
    CAPTURE(e3.max_percent);
    CAPTURE(e5.max_percent);
    CAPTURE(lin.max_percent);
    CHECK(e1.max_percent > e3.max_percent);
    CHECK(e3.max_percent > e5.max_percent);
    CHECK(e1.max_percent > lin.max_percent);
    CHECK(e5.max_percent < lin.max_percent / 10);  // paper: 15.5 % -> 1.6 %
    CHECK(e5.max_percent < 1.5);
    CHECK(run.metric("inv5_b", "peak_turning_points") == 5.0);
  }

  SUBCASE("the linear controllers are the paper's best line") {
    // "fitting a line into the inverse hysteresis response of the stage obtained with the best
    // feedforward controller": u against x under the controller with enough units.
    for (const auto& [best, gain, offset] :
         {std::tuple<std::string, double, double>{"inv4_a", 7.341, 5.760},
          std::tuple<std::string, double, double>{"inv5_b", 9.157, -1.106}}) {
      const auto& best_of_case =
          best;  // clang 14 (asan preset) cannot capture a structured binding
      CAPTURE(best_of_case);
      const auto [g, b] = line_fit(run.signal("stage_" + best), run.signal("amp_" + best));
      CHECK(std::abs(g - gain) < 2e-3);
      CHECK(std::abs(b - offset) < 2e-3);
    }
  }
}
