// RunWorker::run_overrides and plan_points (framework/sweep/): a point chosen by the caller runs
// on the kept diagram and gives, bit for bit, the run a fresh parse with the same --set gives.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "framework/sweep/plan.hpp"
#include "framework/sweep/run_worker.hpp"
#include "support/cli.hpp"
#include "support/compare.hpp"

namespace {

using namespace piezosim;
using namespace piezosim::testing;

TEST_CASE("run_overrides: caller-chosen values reuse the diagram and match a fresh run") {
  const std::string path = source_path("scenarios/quickstart.toml");
  const std::string text = read_text(path);
  const std::vector<std::string> sets = {"simulation.t_end=0.02", "err.t_from=0.01"};
  const SweepPlan plan = plan_points(text, path, sets);
  CHECK(plan.size() == 0);
  RunWorker worker(plan);
  RunWorker fresh(plan, false);
  for (const std::string kp : {"3e5", "1.5e5", "3e5"}) {
    CAPTURE(kp);
    const std::vector<std::string> own = {"pid.kp=" + kp, "pid.kd=25.0"};
    const RunRecord a = worker.run_overrides(0, own);
    const RunRecord b = fresh.run_overrides(0, own);
    REQUIRE(a.status == RunStatus::kCompleted);
    REQUIRE(a.metrics.size() == b.metrics.size());
    for (std::size_t k = 0; k < a.metrics.size(); ++k) {
      CHECK(same_bits(a.metrics[k].value, b.metrics[k].value));
    }
    CHECK(a.steps == b.steps);
  }
  CHECK(worker.built_runs() == 1);
  CHECK(worker.reused_runs() == 2);
  CHECK(fresh.built_runs() == 3);
  // A value the block rejects is an invalid run, not an exception; the next run is fine.
  const RunRecord bad = worker.run_overrides(0, {"pid.period=-1.0"});
  CHECK(bad.status == RunStatus::kInvalid);
  CHECK(worker.run_overrides(0, {"pid.kp=2e5"}).status == RunStatus::kCompleted);
}

}  // namespace
