// `piezosim mass-from-shift` (framework/cli/mass_from_shift_command.cpp) on §6.5's shifts.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <regex>
#include <string>

#include "framework/modal/stepped_beam.hpp"
#include "support/cli.hpp"

using namespace piezosim::testing;

namespace {
const char* kShifts = " --block probe --before 54257,222812,380742 --after 54218,220781,380078";

std::string scenario() { return "\"" + source_path("scenarios/ch6_mass_detection.toml") + "\""; }

double value_after(const std::string& out, const std::string& key) {
  const std::regex re(key + R"( = ([0-9.eE+-]+))");
  std::smatch m;
  REQUIRE(std::regex_search(out, m, re));
  return std::stod(m[1]);
}

// The probe of the scenario (Table 6.1, discontinuous, (EI)_1 = 3.65e-10 N·m²).
piezosim::modal::SteppedBeamProperties probe(double mu) {
  piezosim::modal::SteppedBeamProperties b;
  b.lengths = {315.0e-6, 35.0e-6, 135.9e-6};
  const double ei[3] = {3.65e-10, 3.65e-10 * 0.1966, 3.65e-10 * 0.1966 * 0.2260};
  const double q[3] = {7914.5, 23130.4, 13461.5};
  for (int i = 0; i < 3; ++i) {
    b.flexural_rigidity.push_back(ei[i]);
    b.mass_per_length.push_back(q[i] * ei[i]);
  }
  b.tip_mass = mu * b.mass_per_length.back() * b.total_length();
  return b;
}
}  // namespace

TEST_CASE("cli mass-from-shift: mode 2 alone reproduces its measured relative shift") {
  const CliResult r = run_cli("mass-from-shift " + scenario() + kShifts + " --mode 2");
  REQUIRE(r.status == 0);
  const double mu = value_after(r.output, "mass_ratio");
  CHECK(mu > 0.0);
  // The fitted μ, put back into the library, shifts mode 2 by the measured −2.031/222.812.
  const piezosim::modal::SteppedBeamModes before(probe(0.0), 3);
  const piezosim::modal::SteppedBeamModes after(probe(mu), 3);
  CHECK(after.omega(1) / before.omega(1) - 1.0 ==
        doctest::Approx(220781.0 / 222812.0 - 1.0).epsilon(1e-6));
  // The absolute mass is μ m_3 L with the scenario's m_3.
  const double m3 = probe(0.0).mass_per_length.back();
  CHECK(value_after(r.output, "mass") == doctest::Approx(mu * m3 * 485.9e-6).epsilon(1e-5));
  // Mode 2 is the most sensitive (§6.5, Fig. 6.13).
  CHECK(r.output.find("most sensitive mode: 2") != std::string::npos);
}

TEST_CASE("cli mass-from-shift: the least-squares estimate lies between the single-mode ones") {
  double lo = 1e300, hi = 0.0;
  for (int mode = 1; mode <= 3; ++mode) {
    const CliResult r =
        run_cli("mass-from-shift " + scenario() + kShifts + " --mode " + std::to_string(mode));
    REQUIRE(r.status == 0);
    const double mu = value_after(r.output, "mass_ratio");
    lo = std::min(lo, mu);
    hi = std::max(hi, mu);
  }
  const CliResult all = run_cli("mass-from-shift " + scenario() + kShifts);
  REQUIRE(all.status == 0);
  const double mu = value_after(all.output, "mass_ratio");
  CHECK(mu > lo);
  CHECK(mu < hi);
  CHECK(all.output.find("uncertainty (from the fit's residuals)") != std::string::npos);
}

TEST_CASE("cli mass-from-shift: user errors exit with status 2") {
  CHECK(run_cli("mass-from-shift " + scenario() + " --block probe --before 1,2 --after 1").status ==
        2);
  CHECK(run_cli("mass-from-shift " + scenario() + " --block nothing --before 1 --after 1").status ==
        2);
  CHECK(run_cli("mass-from-shift " + scenario() + " --block drive --before 1 --after 1").status ==
        2);
  CHECK(run_cli("mass-from-shift " + scenario() + kShifts + " --mode 4").status == 2);
  CHECK(
      run_cli("mass-from-shift " + scenario() + " --block probe --before 1,x --after 1,2").status ==
      2);
  CHECK(run_cli("mass-from-shift").status == 2);
}
