// scenarios/ch6_active_probe.toml: Table 6.1's discontinuous model against the measured modes,
// and the uniform model's miss (§6.4, Fig. 6.9).
#include <doctest/doctest.h>

#include <array>
#include <regex>

#include "support/cli.hpp"
#include "support/h5_read.hpp"

using namespace piezosim::testing;

TEST_CASE("scenario ch6_active_probe: stepped within 5 % of 52.3/203.0/382.5 kHz, uniform not") {
  TempDir dir;
  const std::string file = "\"" + source_path("scenarios/ch6_active_probe.toml") + "\"";
  const CliResult r = run_cli("modal " + file + " -o \"" + dir.file("m.h5") + "\"");
  REQUIRE(r.status == 0);
  const Dataset2 probe = read_dataset(dir.file("m.h5"), "/modes/probe/frequencies");
  const Dataset2 uniform = read_dataset(dir.file("m.h5"), "/modes/uniform/frequencies");
  REQUIRE(probe.ok);
  REQUIRE(uniform.ok);
  const std::array<double, 3> measured = {52.3e3, 203.0e3, 382.5e3};
  double worst_stepped = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    worst_stepped = std::max(worst_stepped, std::abs(probe.data[i] / measured[i] - 1.0));
  }
  CHECK(worst_stepped < 0.05);
  CHECK(std::abs(uniform.data[0] / measured[0] - 1.0) > 0.2);
  CHECK(std::abs(uniform.data[2] / measured[2] - 1.0) > 0.2);

  // The probe rings after a 1 V step; the run stays finite and short.
  const CliResult run = run_cli("run --quiet " + file + " -o \"" + dir.file("r.h5") + "\"");
  REQUIRE(run.status == 0);
  const Dataset2 y = read_dataset(dir.file("r.h5"), "/signals/probe/y");
  REQUIRE(y.ok);
  double peak = 0.0;
  for (double v : y.data) peak = std::max(peak, std::abs(v));
  CHECK(peak > 0.0);
}
