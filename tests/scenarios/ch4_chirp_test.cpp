// scenarios/ch4_chirp.toml (Fig. 4.4, 4.7): a 1 µm chirp from 0 to 300 Hz. The robust adaptive
// controller stays accurate over the sweep, the PID's error grows with frequency, and the
// step-tuned gains track it worse than the chirp-tuned ones. The whole 30 s sweep (the stages
// are advanced exactly: well under a second).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "support/scenario_support.hpp"

using namespace piezosim::testing::scen;

namespace {

constexpr double kAmplitude = 1e-6;  // m
constexpr double kSweep = 30.0;      // s, 0 → 300 Hz

/// max |e| in % of the amplitude while the instantaneous frequency is within f ± 10 Hz.
double max_percent_near(const std::vector<double>& t, const std::vector<double>& e, double f) {
  const double lo = (f - 10.0) / 300.0 * kSweep;
  const double hi = (f + 10.0) / 300.0 * kSweep;
  double m = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= lo && t[k] <= hi) m = std::max(m, std::abs(e[k]));
  }
  return 100.0 * m / kAmplitude;
}

}  // namespace

TEST_CASE("scenario ch4_chirp: RA accurate over the sweep, PID error grows with frequency") {
  const ScenarioRun run("ch4_chirp");
  const std::vector<double> t = run.time();
  struct Loop {
    std::string name;
    double at25, at100, at250, max_percent;
  };
  auto measure = [&](const char* name) {
    const std::vector<double> e = run.signal(std::string(name) + "_error", "e");
    Loop l{name, max_percent_near(t, e, 25.0), max_percent_near(t, e, 100.0),
           max_percent_near(t, e, 250.0),
           100.0 * run.metric(std::string(name) + "_error", "max_abs_error") / kAmplitude};
    CAPTURE(l.name);
    CAPTURE(l.at25);
    CAPTURE(l.at100);
    CAPTURE(l.at250);
    CAPTURE(l.max_percent);
    MESSAGE(l.name << ": max |e| " << l.at25 << " % at 25 Hz, " << l.at100 << " % at 100 Hz, "
                   << l.at250 << " % at 250 Hz, " << l.max_percent << " % over the sweep");
    return l;
  };
  const Loop ra_chirp = measure("ra_chirp");
  const Loop pid_chirp = measure("pid_chirp");
  const Loop ra_step = measure("ra_step");
  const Loop pid_step = measure("pid_step");

  // Fig. 4.4(a): the chirp-tuned RA stays below 2 % over the whole sweep (paper: below 2 %,
  // a 2.5 % peak near 25 Hz) …
  CHECK(ra_chirp.max_percent < 2.0);
  // … while the PID's error grows with frequency, roughly in proportion (a type-1 loop's
  // error at ω ≪ bandwidth is ∝ ω): ×10 in frequency gives well over ×5 in error.
  for (const Loop& pid : {pid_chirp, pid_step}) {
    CAPTURE(pid.name);
    CHECK(pid.at25 < pid.at100);
    CHECK(pid.at100 < pid.at250);
    CHECK(pid.at250 > 5.0 * pid.at25);
  }
  // At high frequency the RA is far better than the PID tuned for the same task.
  CHECK(ra_chirp.at250 < 0.5 * pid_chirp.at250);
  CHECK(ra_step.at250 < 0.5 * pid_step.at250);
  // Fig. 4.7: gains tuned for steps track the chirp worse than gains tuned for it.
  CHECK(ra_step.at250 > 2.0 * ra_chirp.at250);
  CHECK(pid_step.at250 > 2.0 * pid_chirp.at250);
  CHECK(ra_step.max_percent > ra_chirp.max_percent);
  CHECK(pid_step.max_percent > pid_chirp.max_percent);
}

TEST_CASE("scenario ch4_chirp: Table 4.1's printed chirp gains are past the sampled loop's limit") {
  // Read in SI, (η1 + η2/ε)·T/m = (800 + 35/0.007)·50e-6/m with m = 1/(a·ωn²) of (3.11).
  const double m = 1.0 / (1e-6 * 2700.0 * 2700.0);
  const double gain_per_period = (800.0 + 35.0 / 0.007) * 50e-6 / m;
  CHECK(m == doctest::Approx(0.137174).epsilon(1e-5));
  CHECK(gain_per_period == doctest::Approx(2.1141).epsilon(1e-4));
  // With them, on the rig with its one-period computation delay, the loop does not track: it
  // oscillates at a large fraction of the amplitude even at the sweep's slow start. The
  // retuned set of the scenario (η1, η2 × 0.72: 1.52) tracks within 2 % over the same span.
  const ScenarioRun printed("ch4_chirp",
                            "--set simulation.t_end=0.3 --set ra_chirp.eta1=800.0 "
                            "--set ra_chirp.eta2=35.0");
  const std::vector<double> t = printed.time();
  const std::vector<double> e = printed.signal("ra_chirp_error", "e");
  double worst = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= 0.1) worst = std::max(worst, std::abs(e[k]));
  }
  CAPTURE(worst);
  CHECK(worst > 0.2 * kAmplitude);
}

TEST_CASE("scenario ch4_chirp: with 1 nm of sensor noise the PID is the better at low frequency") {
  // docs/control.md, "Why, and what would change it": the RA differentiates the sampled
  // position, so sensor noise sets a flat floor under its error, while the PID's error grows
  // with frequency from a lower floor; the two cross between 25 and 60 Hz (Fig. 4.4: "after
  // about 30 Hz"). The sweep up to 120 Hz (12 s), white noise of 1 nm rms at every ADC.
  std::string noise = "--set simulation.t_end=12.0";
  for (const char* loop : {"ra_chirp", "pid_chirp", "ra_step", "pid_step"}) {
    noise += std::string(" --set ") + loop + "_adc.noise_rms=1e-9";
  }
  const ScenarioRun run("ch4_chirp", noise);
  const std::vector<double> t = run.time();
  const std::vector<double> ra = run.signal("ra_chirp_error", "e");
  const std::vector<double> pid = run.signal("pid_chirp_error", "e");
  const double ra15 = max_percent_near(t, ra, 15.0), pid15 = max_percent_near(t, pid, 15.0);
  const double ra100 = max_percent_near(t, ra, 100.0), pid100 = max_percent_near(t, pid, 100.0);
  MESSAGE("1 nm sensor noise: max |e| at 15 Hz RA "
          << ra15 << " %, PID " << pid15 << " %; at 100 Hz RA " << ra100 << " %, PID " << pid100
          << " %");
  // The RA's floor is about the noise itself (1 nm = 0.1 % of the amplitude, peaks of ~3σ) …
  CHECK(ra15 > 0.1);
  // … above the PID's at low frequency, below it once the PID's error has grown.
  CHECK(pid15 < ra15);
  CHECK(ra100 < pid100);
}
