// scenarios/ch5_rod_modes.toml: the four rods ring about their static deflection (Fig. 5.4's
// plant in the time domain). Table 5.1 itself is checked by tests/framework/cli/modal_command_test.
#include <doctest/doctest.h>

#include <numeric>

#include "framework/modal/rod.hpp"
#include "support/cli.hpp"
#include "support/h5_read.hpp"

using namespace piezosim::testing;

TEST_CASE("scenario ch5_rod_modes: the C3 tip oscillates about the 4-mode static deflection") {
  TempDir dir;
  const std::string out = dir.file("rod.h5");
  const CliResult r = run_cli("run --quiet \"" + source_path("scenarios/ch5_rod_modes.toml") +
                              "\" -o \"" + out + "\"");
  REQUIRE(r.status == 0);
  const Dataset2 y = read_dataset(out, "/signals/c3/y");
  REQUIRE(y.ok);
  REQUIRE(y.rows > 1000);
  const double mean = std::accumulate(y.data.begin(), y.data.end(), 0.0) / y.data.size();
  // Undamped modes oscillate about q_r = φ_r(L) f/ω_r²; over 2 ms (≥ 14 periods of mode 1)
  // the mean is that static value to about 1/(ω_1 T) ≈ 1 %.
  piezosim::modal::RodProperties rod;
  rod.length = 0.1;
  rod.mass_per_length = 6000.0 * 7.853981633974483e-5;
  rod.axial_rigidity = 100e9 * 7.853981633974483e-5;
  rod.tip_mass = 0.02;
  rod.tip_stiffness = 1e4;
  const piezosim::modal::RodModes modes(rod, 4);
  double static_deflection = 0.0;
  for (int k = 0; k < 4; ++k) {
    static_deflection += std::pow(modes.shape(k, 0.1) / modes.omega(k), 2);
  }
  CHECK(mean == doctest::Approx(static_deflection).epsilon(0.03));
  // C1's spring (k = 1e10 N/m against EA/L = 7.85e7 N/m) holds the tip: 1/(k + EA/L) is
  // under 1 % of C3's deflection, and C1's mean stays below 2 % of it.
  const Dataset2 y1 = read_dataset(out, "/signals/c1/y");
  REQUIRE(y1.ok);
  const double mean1 = std::accumulate(y1.data.begin(), y1.data.end(), 0.0) / y1.data.size();
  CHECK(std::abs(mean1) < 0.02 * mean);
}
