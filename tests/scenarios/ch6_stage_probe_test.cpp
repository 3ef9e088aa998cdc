// scenarios/ch6_stage_probe.toml (issue #14, Multirate): the Table 6.1 probe driven at its first
// resonance on the Table 3.3 stage loop at 20 kHz; `mri` (probe fast) against the exact
// discretisation that `erk` uses for the same diagram.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "support/scenario_support.hpp"

using piezosim::testing::read_text;
using piezosim::testing::run_cli;
using piezosim::testing::source_path;
using piezosim::testing::TempDir;
using piezosim::testing::scen::max_diff;
using piezosim::testing::scen::ScenarioRun;

namespace {
/// |G(j2πf)| of the probe's v → y as `piezosim frequency-response` prints it (6.18).
double probe_gain(double f) {
  const auto r = run_cli("frequency-response " + source_path("scenarios/ch6_stage_probe.toml") +
                         " --block probe --at " + std::to_string(f));
  INFO(r.output);
  REQUIRE(r.status == 0);
  // "probe: v -> y", the column header, then "<frequency> <magnitude> <dB> <phase>".
  std::size_t at = r.output.find("probe: v -> y\n");
  REQUIRE(at != std::string::npos);
  at = r.output.find('\n', r.output.find('\n', at) + 1);
  char* end = nullptr;
  std::strtod(r.output.c_str() + at + 1, &end);  // the frequency
  return std::strtod(end, nullptr);
}

/// max |v| over t ∈ [lo, hi].
double peak(const std::vector<double>& t, const std::vector<double>& v, double lo, double hi) {
  return max_diff(t, v, std::vector<double>(v.size(), 0.0), lo, hi);
}
}  // namespace

TEST_CASE("ch6_stage_probe: the tip follows the stage plus the probe's resonance, mri = exact") {
  const ScenarioRun mri("ch6_stage_probe");
  const std::vector<double> t = mri.time();
  const std::vector<double> probe = mri.signal("probe"), stage = mri.signal("stage");
  const std::vector<double> tip = mri.signal("tip");

  // Driven at f₁ from rest, the first mode's envelope is A(1 − e^{−ζω₁t}): after 1.8 ms
  // (5.7 time constants 1/(ζω₁) = 0.32 ms) within 0.4 % of the steady |G(jω₁)|·0.01 V.
  const double f1 = 50041.7, steady = 0.01 * probe_gain(f1);
  const double amplitude = peak(t, probe, 1.8e-3, 2e-3);
  MESSAGE("probe at f1: amplitude " << amplitude << " m, |G(jω1)|·v = " << steady << " m");
  CHECK(amplitude == doctest::Approx(steady).epsilon(0.005));

  // Over whole periods of the drive the probe averages out: the tip's mean is the stage's.
  const double period = 1.0 / f1;
  double tip_mean = 0, stage_mean = 0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= 2e-3 - 10 * period && t[k] < 2e-3) {
      tip_mean += tip[k];
      stage_mean += stage[k];
      ++n;
    }
  }
  REQUIRE(n > 0);
  CHECK(std::abs(tip_mean - stage_mean) / n < 0.01 * steady);
  // The stage loop tracks its 1 µm, 500 Hz reference (Table 4.2's PID, one-period DAC delay).
  CHECK(mri.metric("err", "max_abs_error") < 0.3e-6);

  // erk on the same diagram advances both linear blocks exactly between the instants (no
  // solver steps): the reference for the multirate integration.
  std::string text = read_text(source_path("scenarios/ch6_stage_probe.toml"));
  const std::size_t at = text.find("\n[solver]") + 1;
  text = text.substr(0, at) + "[solver]\nmethod = \"erk\"\n" + text.substr(text.find("[[block]]"));
  TempDir dir;
  const std::string file = dir.write("sp.toml", text), out = dir.file("sp.h5");
  const auto r = run_cli("run " + file + " -q -o " + out);
  INFO(r.output);
  REQUIRE(r.status == 0);
  const auto exact = piezosim::testing::read_dataset(out, "/signals/tip/y");
  REQUIRE(exact.ok);
  const double diff = max_diff(t, tip, exact.data);
  MESSAGE("max |tip_mri − tip_exact| = " << diff << " m (" << diff / steady
                                         << " of the probe's amplitude)");
  CHECK(diff < 1e-4 * steady);
  CHECK(max_diff(t, stage, piezosim::testing::read_dataset(out, "/signals/stage/y").data) <
        1e-6 * 1e-6);
}
