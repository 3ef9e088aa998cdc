// scenarios/ch4_tune_ra.toml: the robust adaptive controller's σ, η1, η2, ε tuned for the chirp
// of Fig. 4.4 under β <= 1.0404 µm (Eq. 3.36) and (η1 + η2/ε)·T/m <= 1.5, against the hand-tuned
// Table 4.1 set it starts from (on a 1 s chirp here: --set ref.duration=1, simulation.t_end=1).
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "framework/sweep/plan.hpp"
#include "framework/tune/tuning.hpp"
#include "support/cli.hpp"

namespace {

using namespace piezosim;
using namespace piezosim::testing;

TEST_CASE("ch4_tune_ra: the tuned set satisfies both constraints and beats the hand-tuned one") {
  const std::string path = source_path("scenarios/ch4_tune_ra.toml");
  const std::string text = read_text(path);
  const SweepPlan plan = plan_points(text, path, {"ref.duration=1.0", "simulation.t_end=1.0"});
  TuneSpec spec = parse_tune(text, path);
  spec.max_evals = 60;
  check_tune(spec, plan.base);
  const TuneOutcome out = run_tune(plan, spec, TuneRunOptions{});
  const OptimizerResult& r = out.result;
  // The start is ch4_chirp.toml's ra_chirp set; its boundary-layer gain 1.52 breaks the second
  // constraint (β is at its bound).
  CHECK(out.start_x == std::vector<double>{5800.0, 576.0, 25.2, 0.007});
  CHECK(out.start_constraints[1] > 0.0);
  REQUIRE(r.feasible);
  const double beta = r.best_constraints[0] + 1.0404e-6;
  const double layer = r.best_constraints[1] + 1.5;
  CHECK(beta <= 1.0404e-6);
  CHECK(layer <= 1.5);
  // β of Eq. (3.36) recomputed from the tuned values: η2·ε / (σ·(η1·ε + η2)).
  const double sigma = r.best_x[0], eta1 = r.best_x[1], eta2 = r.best_x[2], eps = r.best_x[3];
  CHECK(beta == doctest::Approx(eta2 * eps / (sigma * (eta1 * eps + eta2))).epsilon(1e-9));
  MESSAGE("ch4_tune_ra: hand-tuned RMS " << out.start_objective << " m, tuned " << r.best_objective
                                         << " m (sigma " << sigma << ", eta1 " << eta1 << ", eta2 "
                                         << eta2 << ", epsilon " << eps << ")");
  CHECK(r.best_objective < out.start_objective);
}

}  // namespace
