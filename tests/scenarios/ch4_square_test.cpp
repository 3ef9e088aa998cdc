// scenarios/ch4_square.toml (Fig. 4.5–4.6): a 50 Hz square of ±1 µm. Gains tuned for the chirp
// ring after each jump; gains tuned for steps settle.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/scenario_support.hpp"

using namespace piezosim::testing::scen;

namespace {

constexpr double kJump = 2e-6;  // m: the square's −1 → +1 µm

/// The error after the jump at t0, up to the next jump half a period later.
struct StepResponse {
  double overshoot;      ///< max error past the target, as a fraction of the jump
  int crossings;         ///< sign changes of e among the samples with |e| > 1 % of the jump
  double settling_time;  ///< s after t0 from which |e| stays below 2 % of the jump
  double final_error;    ///< |e| at the end of the half period, m
};

StepResponse step_response(const std::vector<double>& t, const std::vector<double>& e, double t0,
                           double t1) {
  StepResponse s{0.0, 0, 0.0, 0.0};
  int last_sign = 0;
  double first_error = 0.0;
  bool first = true;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t0 - 1e-9 || t[k] >= t1 - 1e-9) continue;
    if (first) first_error = e[k];
    first = false;
    const double toward = first_error > 0.0 ? e[k] : -e[k];  // > 0 before the target
    s.overshoot = std::max(s.overshoot, -toward / kJump);
    if (std::abs(e[k]) > 0.01 * kJump) {
      const int sign = e[k] > 0.0 ? 1 : -1;
      if (last_sign != 0 && sign != last_sign) ++s.crossings;
      last_sign = sign;
    }
    if (std::abs(e[k]) > 0.02 * kJump) s.settling_time = t[k] - t0;
    s.final_error = std::abs(e[k]);
  }
  return s;
}

}  // namespace

TEST_CASE("scenario ch4_square: chirp-tuned gains ring after a jump, step-tuned gains settle") {
  const ScenarioRun run("ch4_square");
  const std::vector<double> t = run.time();
  // The rising jump at 80 ms, after four periods: the start-up is long over.
  auto response = [&](const std::string& loop) {
    const StepResponse s = step_response(t, run.signal(loop + "_error", "e"), 0.08, 0.09);
    CAPTURE(loop);
    CAPTURE(s.overshoot);
    CAPTURE(s.crossings);
    CAPTURE(s.settling_time);
    MESSAGE(loop << ": overshoot " << 100.0 * s.overshoot << " %, " << s.crossings
                 << " sign changes, settled to 2 % after " << 1e3 * s.settling_time << " ms");
    // Every loop converges (Fig. 4.5: "stable convergence"), to within 1 % of the jump.
    CHECK(s.final_error < 0.01 * kJump);
    return s;
  };
  const StepResponse ra_chirp = response("ra_chirp");
  const StepResponse pid_chirp = response("pid_chirp");
  const StepResponse ra_step = response("ra_step");
  const StepResponse pid_step = response("pid_step");

  // Fig. 4.5: tuned for the chirp, both oscillate after the jump.
  CHECK(ra_chirp.crossings >= 10);
  CHECK(pid_chirp.crossings >= 10);
  CHECK(ra_chirp.overshoot > 0.05);
  CHECK(pid_chirp.overshoot > 0.5);
  // Fig. 4.6: tuned for steps, a single small swing past the target at most, and settled sooner.
  CHECK(ra_step.crossings <= 3);
  CHECK(pid_step.crossings <= 3);
  CHECK(ra_step.overshoot < 0.01);
  CHECK(pid_step.overshoot < 0.1);
  CHECK(ra_step.settling_time < 3e-3);
  CHECK(pid_step.settling_time < 1e-3);
  CHECK(ra_step.settling_time < ra_chirp.settling_time);
  CHECK(pid_step.settling_time < pid_chirp.settling_time);
}
