// scenarios/ch5_sliding.toml (Fig. 5.13, 5.14): sgn chatters, sat does not, and the
// soft-switching error stays within the bound (5.53).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "framework/modal/rod.hpp"
#include "support/scenario_support.hpp"

using piezosim::testing::scen::ScenarioRun;

namespace {
/// How often u reverses direction (a sign change of successive differences) after t0.
int reversals(const std::vector<double>& t, const std::vector<double>& u, double t0) {
  int count = 0;
  double last = 0;
  for (std::size_t k = 1; k < u.size(); ++k) {
    if (t[k] < t0) continue;
    const double d = u[k] - u[k - 1];
    if (d != 0 && last != 0 && (d > 0) != (last > 0)) ++count;
    if (d != 0) last = d;
  }
  return count;
}
}  // namespace

TEST_CASE("ch5_sliding: sgn chatters, sat does not, the soft error is within (5.53)") {
  const ScenarioRun run("ch5_sliding");
  const double sigma = 3.5e4, eta1 = 3.5e4, eta2 = 2e5, eps = 5e-3;
  const double bound = eta2 * eps / (sigma * (eta1 * eps + eta2));  // (5.53), 1.43e-7 m
  const double soft = run.metric("err_soft", "max_abs_error");
  const double hard = run.metric("err_hard", "max_abs_error");
  MESSAGE("steady |e|: soft " << soft << " m (bound " << bound << " m), sgn " << hard << " m");
  CHECK(soft < bound);
  const std::vector<double> t = run.time();
  const int hard_flips = reversals(t, run.signal("hard", "u"), 3e-4);
  const int soft_flips = reversals(t, run.signal("soft", "u"), 3e-4);
  MESSAGE("direction reversals of u in the last 0.1 ms: sgn " << hard_flips << ", sat "
                                                              << soft_flips);
  // A 50 kHz sine reverses 10 times in 0.1 ms; sgn switches at the 100 MHz samples.
  CHECK(soft_flips <= 40);
  CHECK(hard_flips > 100 * std::max(1, soft_flips) / 10);
}

TEST_CASE("ch5_sliding: the model's +5 % stiffness and damping keep C exact and scale A") {
  // The plant and the model of scenarios/ch5_sliding.toml: E, k, B and C +5 %, ρ and m the
  // plant's. κ = kL/EA is unchanged, so θ_r and φ_r are: only ω_r² and d_rs change, × 1.05.
  piezosim::modal::RodProperties plant;
  const double area = std::numbers::pi * 0.005 * 0.005;
  plant.length = 0.1;
  plant.mass_per_length = 6000.0 * area;
  plant.axial_rigidity = 1e11 * area;
  plant.tip_mass = 0.02;
  plant.tip_stiffness = 1e4;
  plant.tip_damping = 0.05;
  plant.distributed_damping = 0.1;
  piezosim::modal::RodProperties model = plant;
  model.axial_rigidity *= 1.05;
  model.tip_stiffness *= 1.05;
  model.tip_damping *= 1.05;
  model.distributed_damping *= 1.05;
  const auto p = piezosim::modal::RodModes(plant, 4).model();
  const auto m = piezosim::modal::RodModes(model, 4).model();
  CHECK((m.output - p.output).norm() < 1e-12 * p.output.norm());  // C = φ(L): exact
  CHECK((m.input - p.input).norm() < 1e-12 * p.input.norm());     // B
  for (int r = 0; r < 4; ++r) {
    CHECK(m.omega(r) == doctest::Approx(std::sqrt(1.05) * p.omega(r)).epsilon(1e-12));
  }
  CHECK((m.damping - 1.05 * p.damping).norm() < 1e-12 * p.damping.norm());
}
