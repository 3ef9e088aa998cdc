// scenarios/everyday_blocks.toml: a notch at the resonance of a lightly damped stage (500 Hz,
// ζ = 0.02) in its PID loop, with a rate-limited reference, noisy measurement, a calibrating
// lookup and an in-position relay.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "support/scenario_support.hpp"

using namespace piezosim::testing;
using namespace piezosim::testing::scen;

namespace {
constexpr double kResonance = 500.0;  // Hz

/// Amplitude of the kResonance component of y over [t0, t1): a one-bin DFT.
double resonance_amplitude(const std::vector<double>& t, const std::vector<double>& y, double t0,
                           double t1) {
  double c = 0, s = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0 || t[i] >= t1) continue;
    c += y[i] * std::cos(2 * std::numbers::pi * kResonance * t[i]);
    s += y[i] * std::sin(2 * std::numbers::pi * kResonance * t[i]);
    ++n;
  }
  return 2 * std::hypot(c, s) / n;
}
}  // namespace

TEST_CASE("scenario everyday_blocks: the notch removes the resonance's ringing") {
  const ScenarioRun notched("everyday_blocks");
  const ScenarioRun plain("everyday_blocks", "--set notch.depth=1.0");  // H = 1: no notch
  const std::vector<double> t = notched.time();
  // After the transient (the noise keeps exciting the mode): 5e-12 m with the notch, 2e-7 m
  // (a 0.2 µm ringing, the loop near its stability limit) without.
  const double with_notch = resonance_amplitude(t, notched.signal("stage"), 0.1, 0.3);
  const double without = resonance_amplitude(t, plain.signal("stage"), 0.1, 0.3);
  CHECK(with_notch < 1e-10);
  CHECK(without > 1e-8);
  // And over the step response too.
  CHECK(resonance_amplitude(t, notched.signal("stage"), 0.01, 0.05) <
        0.5 * resonance_amplitude(t, plain.signal("stage"), 0.01, 0.05));
}

TEST_CASE("scenario everyday_blocks: rate limiter, calibration and relay do their jobs") {
  const ScenarioRun run("everyday_blocks");
  const std::vector<double> t = run.time();
  const std::vector<double> lim = run.signal("lim");
  const std::vector<double> stage = run.signal("stage");
  const std::vector<double> cal = run.signal("cal");
  const std::vector<double> relay = run.signal("in_position");

  // The reference slews at 0.02 m/s: 10 µm from t = 0.01 s to 0.0105 s.
  for (std::size_t i = 1; i < t.size(); ++i) {
    CHECK((lim[i] - lim[i - 1]) <= 0.02 * (t[i] - t[i - 1]) * (1 + 1e-9));
  }
  CHECK(lim[row_at(t, 0.01025)] == doctest::Approx(5e-6).epsilon(1e-6));
  CHECK(lim.back() == 10e-6);

  // The lookup undoes the sensor's 2 % gain: the loop settles at 10 µm, not 10/1.02 µm, and
  // the calibrated reading differs from the stage by the noise only (5 nm rms, mean ≈ 0).
  CHECK(stage.back() == doctest::Approx(10e-6).epsilon(1e-3));
  double mean = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 0.1) continue;
    mean += cal[i] - stage[i];
    ++n;
  }
  CHECK(std::abs(mean / n) < 1e-9);

  // The relay: off until the stage first reaches 9.5 µm, then on for good (the ringing stays
  // far inside the 0.5 µm hysteresis band).
  std::size_t first_on = 0;
  int switches = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (relay[i] != relay[i - 1]) {
      ++switches;
      first_on = i;
    }
  }
  CHECK(switches == 1);
  CHECK(relay.back() == 1.0);
  CHECK(stage[first_on] >= 9.5e-6);
  CHECK(stage[first_on - 1] < 9.5e-6);
}

TEST_CASE("scenario everyday_blocks: the error monitor's expression, dead zone, filter, switch") {
  const ScenarioRun run("everyday_blocks");
  const std::vector<double> t = run.time();
  const std::vector<double> lim = run.signal("lim");
  const std::vector<double> stage = run.signal("stage");
  const std::vector<double> err = run.signal("err");
  const std::vector<double> band = run.signal("band");
  const std::vector<double> avg = run.signal("avg");
  const std::vector<double> reported = run.signal("reported");
  const std::vector<double> relay = run.signal("in_position");
  constexpr double kBand = 20e-9;  // m
  int outside = 0;
  int inside = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    // "u1 - u2" is evaluated in double: the same rounding as the subtraction here.
    CHECK(err[i] == lim[i] - stage[i]);
    const double excess = err[i] > kBand ? err[i] - kBand : (err[i] < -kBand ? err[i] + kBand : 0);
    CHECK(band[i] == doctest::Approx(excess).epsilon(1e-12).scale(1e-18));
    (band[i] != 0.0 ? outside : inside) += 1;
    // The log rows are the filter's hits (both every 50 µs): y_k = (e_k + e_{k−1})/2.
    if (i > 0) CHECK(avg[i] == doctest::Approx(0.5 * (err[i] + err[i - 1])).scale(1e-18));
    CHECK(reported[i] == (relay[i] >= 0.5 ? avg[i] : err[i]));
  }
  // The step's transient leaves the band; the settled loop stays inside it.
  CHECK(outside > 100);
  CHECK(inside > 1000);
}
