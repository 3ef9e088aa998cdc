// scenarios/ch4_switching.toml (Fig. 4.8, 4.11): a multi-frequency harmonic with a 1 µm jump
// every 0.1 s. The supervisor hands each jump to the step-tuned PID and the tracking back to the
// chirp-tuned robust adaptive controller, and beats each of them alone.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "support/scenario_support.hpp"

using namespace piezosim::testing::scen;

namespace {

constexpr double kJumpPeriod = 0.1;  // s: the square's half period
constexpr double kSettle = 1e-3;     // s after a jump that the statistics leave out
constexpr double kStartUp = 0.02;    // s at the start that they leave out

/// Whether t lies in the first `kSettle` after a jump: there the error is the jump itself for
/// any causal controller (the reference moved by 1 µm in one period).
bool just_after_jump(double t) {
  const double since = t - kJumpPeriod * std::floor(t / kJumpPeriod + 1e-9);
  return since < kSettle - 1e-9;
}

struct Stats {
  double rms = 0.0;      ///< m
  double max = 0.0;      ///< m
  double rms_all = 0.0;  ///< m, over everything after the start-up, jumps included
};

Stats tracking_stats(const std::vector<double>& t, const std::vector<double>& e) {
  Stats s;
  double sum = 0.0, sum_all = 0.0;
  std::size_t n = 0, n_all = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < kStartUp) continue;
    sum_all += e[k] * e[k];
    ++n_all;
    if (just_after_jump(t[k])) continue;
    sum += e[k] * e[k];
    ++n;
    s.max = std::max(s.max, std::abs(e[k]));
  }
  s.rms = std::sqrt(sum / static_cast<double>(n));
  s.rms_all = std::sqrt(sum_all / static_cast<double>(n_all));
  return s;
}

}  // namespace

TEST_CASE("scenario ch4_switching: the supervisor beats each controller alone") {
  const ScenarioRun run("ch4_switching");
  const std::vector<double> t = run.time();
  const Stats ra = tracking_stats(t, run.signal("ra_alone_error", "e"));
  const Stats pid = tracking_stats(t, run.signal("pid_alone_error", "e"));
  const Stats sw = tracking_stats(t, run.signal("error", "e"));
  MESSAGE("RMS / max |e| outside the first ms after each jump (nm): RA alone "
          << ra.rms * 1e9 << " / " << ra.max * 1e9 << ", PID alone " << pid.rms * 1e9 << " / "
          << pid.max * 1e9 << ", switching " << sw.rms * 1e9 << " / " << sw.max * 1e9
          << "; RMS with the jumps (nm): " << ra.rms_all * 1e9 << ", " << pid.rms_all * 1e9 << ", "
          << sw.rms_all * 1e9);
  // Fig. 4.8: the RA rings after each jump, the PID tracks the harmonic poorly; Fig. 4.11: the
  // switching controller does both, better than either alone, in RMS and in maximum error.
  CHECK(sw.rms < 0.7 * ra.rms);
  CHECK(sw.rms < 0.7 * pid.rms);
  CHECK(sw.max < 0.7 * ra.max);
  CHECK(sw.max < 0.7 * pid.max);
  // Counted over the jumps too: the step controller takes each jump at the hit that sees it
  // (Eq. 4.1, 4.6), so the switching loop is no later at a jump than either alone.
  CHECK(sw.rms_all < ra.rms_all);
  CHECK(sw.rms_all < pid.rms_all);
}

TEST_CASE(
    "scenario ch4_switching: mode 2 at every jump, answered at once, back to 1 once tracked") {
  const ScenarioRun run("ch4_switching");
  const std::vector<double> t = run.time();
  const std::vector<double> mode = run.signal("sup", "mode");
  const std::vector<double> u = run.signal("sup", "u");
  const std::vector<double> u_ra = run.signal("ra", "u");
  const std::vector<double> u_pid = run.signal("pid", "u");
  const std::vector<double> ref = run.signal("ref");
  const double kp = 1.11132e7;  // V/m, the scenario's step PID
  int to_step = 0, to_tracking = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    CHECK((mode[k] == 1.0 || mode[k] == 2.0));
    if (mode[k] == mode[k - 1]) continue;
    CAPTURE(t[k]);
    // Eq. (4.5)–(4.7), the start-up's switch included: at the switch hit the control is
    // v(t_si), the last one, plus the increment of the controller taking over; held by the DAC
    // it acts for t_si < t.
    CHECK(u[k] == u[k - 1] + (mode[k] == 2.0 ? u_pid[k] : u_ra[k]));
    // The start from rest to the square's 0.5 µm: the supervisor sees it at the first hit
    // where ė exists and the stage moves; the statistics leave it out, so do the counts.
    if (t[k] < kStartUp) continue;
    if (mode[k] == 2.0) {
      ++to_step;
      // Only a jump of the reference triggers it: the harmonic alone moves by < 25 nm per
      // period.
      CHECK(std::abs(ref[k] - ref[k - 1]) > 0.5e-6);
      // The PID answers the jump at the hit that saw it: its increment holds kp·e for the
      // 1 µm error (it would be 0 if the restart waited a period).
      CHECK(u_pid[k] * (ref[k] - ref[k - 1]) > 0.0);
      CHECK(std::abs(u_pid[k]) > 0.5 * kp * 1e-6);
    } else {
      ++to_tracking;
    }
  }
  // The jumps at t = 0.1, 0.2, 0.3, 0.4 s and the one at t_end = 0.5 s: each handed to the PID,
  // each but the last (at the final row) back, and nothing else.
  CHECK(to_step == 5);
  CHECK(to_tracking == 4);
  CHECK(mode.back() == 2.0);
  // Back to the RA within a tenth of the time to the next jump: the step controller is there
  // only for steps. (The overshoot-free PID reaches |e| ≤ e_tr within 2 ms after a rising
  // jump; after a falling one it lags the harmonic by tens of nm and first crosses the 5 nm
  // band after about 5 ms.)
  double in_mode2 = 0.0;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    if (t[k] >= kStartUp && mode[k] == 2.0) in_mode2 += t[k + 1] - t[k];
  }
  CHECK(in_mode2 < 0.1 * kJumpPeriod * to_tracking);
}
