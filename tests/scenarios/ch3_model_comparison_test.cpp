// scenarios/ch3_model_comparison.toml (Table 3.1, Fig. 3.2–3.4): the four models of
// Eq. (3.1)–(3.4) against the true stage at ±10 V/s and ±1000 V/s.
#include <doctest/doctest.h>

#include <string>

#include "support/scenario_support.hpp"

using namespace piezosim::testing;
using namespace piezosim::testing::scen;

TEST_CASE("scenario ch3_model_comparison: hysteresis wins at low rate, only (3.1) at high rate") {
  const ScenarioRun run("ch3_model_comparison");
  auto max_percent = [&](int model, const std::string& rate) {
    return run.metric("m" + std::to_string(model) + "_" + rate, "max_error_percent");
  };
  for (const std::string rate : {"low", "high"}) {
    MESSAGE(rate << " rate, max % (3.1)…(3.4): " << max_percent(1, rate) << ", "
                 << max_percent(2, rate) << ", " << max_percent(3, rate) << ", "
                 << max_percent(4, rate));
  }
  // Low rate (paper: 1.24, 7.75, 1.22, 7.73 %): the dynamics do not matter, the hysteresis does.
  CHECK(max_percent(1, "low") < 1.0);
  CHECK(max_percent(3, "low") < 1.0);
  CHECK(max_percent(2, "low") > 5.0);
  CHECK(max_percent(4, "low") > 5.0);
  CHECK(max_percent(4, "low") == doctest::Approx(max_percent(2, "low")).epsilon(0.05));
  // High rate (paper: 1.04, 11.24, 5.40, 8.60 %): hysteresis alone falls behind, the
  // proportional model is worst, dynamics alone between; only the combined model stays accurate.
  CHECK(max_percent(1, "high") < 1.0);
  CHECK(max_percent(3, "high") > 3.0 * max_percent(3, "low"));
  CHECK(max_percent(3, "high") > 2.0);
  CHECK(max_percent(2, "high") > max_percent(4, "high"));
  CHECK(max_percent(2, "high") > max_percent(2, "low"));
  for (int model = 2; model <= 4; ++model) {
    CAPTURE(model);
    CHECK(max_percent(1, "high") < max_percent(model, "high") / 5);
  }
}
