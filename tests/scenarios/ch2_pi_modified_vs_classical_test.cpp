// scenarios/ch2_pi_modified_vs_classical.toml (Fig. 2.5–2.6): the classical and the modified PI
// operator identified with `piezosim identify pi` on the same 0–60 V record of a true stage
// that is not a PI operator (the exponential memory model plus creep).
#include <doctest/doctest.h>

#include <algorithm>
#include <string>
#include <utility>

#include "support/scenario_support.hpp"

using namespace piezosim::testing;
using namespace piezosim::testing::scen;

namespace {

const char* kThresholds = "0,1,2,3,4,5,6,7,8,9,10,12,14,16,18,20,22,24,26,28,30,35,40,45,50,55";

PrintedFit identify(const ScenarioRun& run, const std::string& options) {
  const CliResult r = run_cli("identify pi " + run.file() +
                              " --input /signals/u/y --output /signals/stage/y --thresholds " +
                              kThresholds + " " + options);
  INFO(r.output);
  REQUIRE(r.status == 0);
  const PrintedFit f = parse_fit_line(r.output);
  REQUIRE(f.ok);
  return f;
}

}  // namespace

TEST_CASE("scenario ch2_pi_modified_vs_classical: the modified operator fits better") {
  const ScenarioRun run("ch2_pi_modified_vs_classical");
  // The record spans the whole 0–60 V input range (Fig. 2.5(a)).
  const std::vector<double> u = run.signal("u");
  CHECK(*std::min_element(u.begin(), u.end()) == 0.0);
  CHECK(*std::max_element(u.begin(), u.end()) == doctest::Approx(60.0).epsilon(1e-12));

  // With the paper's adjustable offset, as the scenario's pasted models.
  const PrintedFit classical = identify(run, "--offset");
  const PrintedFit modified = identify(run, "--offset --modified");   // η per operator
  const PrintedFit conventional = identify(run, "--offset --eta 0");  // the paper's η = 0
  CAPTURE(classical.max_percent);
  CAPTURE(modified.max_percent);
  CAPTURE(conventional.max_percent);

  // Fig. 2.6: smaller error for the modified operator, in max % and in mean |e|. (No SUBCASEs
  // here: each would rerun the identifications.)
  {
    CHECK(modified.max_percent < 0.6 * classical.max_percent);
    CHECK(modified.mean_abs < 0.6 * classical.mean_abs);
    CHECK(modified.rms < 0.6 * classical.rms);
    // Its family contains η = 0: the searched fit is at least as good in least squares.
    CHECK(modified.rms <= conventional.rms);
    CHECK(modified.mean_abs <= conventional.mean_abs);
    // Neither is exact: the stage is not a PI operator.
    CHECK(modified.max_percent > 1.0);
    // Regression values of this run (paper: modified 0.82 % / 0.015 µm, conventional 4.1 % /
    // 0.04 µm).
    CHECK(classical.max_percent == doctest::Approx(5.85).epsilon(0.01));
    CHECK(classical.mean_abs == doctest::Approx(0.0449).epsilon(0.01));
    CHECK(modified.max_percent == doctest::Approx(2.71).epsilon(0.02));
    CHECK(modified.mean_abs == doctest::Approx(0.0229).epsilon(0.02));
  }

  // Without the offset too.
  {
    const PrintedFit c = identify(run, "");
    const PrintedFit m = identify(run, "--modified --eta-search common");
    CHECK(m.max_percent < 0.7 * c.max_percent);
    CHECK(m.mean_abs < 0.7 * c.mean_abs);
  }

  // The models pasted into the scenario are those identify prints.
  {
    // Same record, same parameters (printed to 12 digits): the run's tracking errors are the
    // printed fit errors.
    for (const auto& [block, fit] :
         {std::pair<std::string, PrintedFit>{"err_classical", classical},
          std::pair<std::string, PrintedFit>{"err_modified", modified},
          std::pair<std::string, PrintedFit>{"err_conventional", conventional}}) {
      const auto& block_of_case =
          block;  // clang 14 (asan preset) cannot capture a structured binding
      CAPTURE(block_of_case);
      CHECK(run.metric(block, "rms_error") == doctest::Approx(fit.rms).epsilon(1e-5));
      CHECK(run.metric(block, "max_abs_error") == doctest::Approx(fit.max_abs).epsilon(1e-5));
      CHECK(run.metric(block, "samples") == static_cast<double>(u.size()));
    }
  }
}
