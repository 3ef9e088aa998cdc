// scenarios/ch3_feedforward_multisine.toml (Table 3.2, Fig. 3.5): inverse against proportional
// feedforward on three multiple-frequency trajectories.
#include <doctest/doctest.h>

#include <string>

#include "support/scenario_support.hpp"

using namespace piezosim::testing;
using namespace piezosim::testing::scen;

TEST_CASE("scenario ch3_feedforward_multisine: inverse stays at a few %, proportional grows") {
  const ScenarioRun run("ch3_feedforward_multisine");
  double previous_prop = 0.0;
  for (const std::string t : {"a", "b", "c"}) {
    CAPTURE(t);
    const double inv = run.metric("err_inv_" + t, "max_error_percent");
    const double prop = run.metric("err_prop_" + t, "max_error_percent");
    // Paper: inverse 2.34, 2.70, 2.12 %; proportional 8.03, 10.92, 16.66 %.
    MESSAGE("trajectory " << t << ": inverse " << inv << " %, proportional " << prop << " %");
    CHECK(inv < 3.0);
    CHECK(prop > 3.0 * inv);
    CHECK(prop > previous_prop);  // the proportional error grows with the frequencies
    CHECK(run.metric("err_prop_" + t, "rms_error") > run.metric("err_inv_" + t, "rms_error"));
    previous_prop = prop;
  }
}
