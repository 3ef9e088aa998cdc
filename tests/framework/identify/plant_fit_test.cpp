// framework/identify/: plant fits from a run file (issue 17). A known stage is simulated, its
// run file read back with read_logged_pair and fitted; the fitted values must be the stage's.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "framework/error.hpp"
#include "framework/identify/fit_scenario.hpp"
#include "framework/identify/logged_pair.hpp"
#include "framework/identify/plant_fit.hpp"
#include "output/logged_pair_file.hpp"
#include "support/cli.hpp"
#include "support/identify_support.hpp"

using namespace piezosim;
using namespace piezosim::testing;

namespace {

/// A 2 V chirp (50 Hz → 1.5 kHz in 40 ms) into `plant` (a [[block]] named "stage"), directly
/// (`dac` false: the input is continuous) or through a 50 kHz DAC; both logged at 50 kHz.
std::string record(const TempDir& dir, const std::string& name, const std::string& plant,
                   bool dac) {
  const std::string text =
      "[simulation]\nt_end = 0.04\n\n[solver]\nrtol = 1e-10\natol = 1e-18\n\n"
      "[[block]]\nname = \"drive\"\ntype = \"trajectory.chirp\"\namplitude = 2.0\nf0 = 50.0\n"
      "f1 = 1500.0\nduration = 0.04\n\n" +
      std::string(dac ? "[[block]]\nname = \"dac\"\ntype = \"daq.sample_hold\"\nperiod = 20e-6\n\n"
                      : "") +
      plant + "\n[connections]\n" +
      (dac ? "dac.u = \"drive.y\"\nstage.u = \"dac.y\"\n" : "stage.u = \"drive.y\"\n") +
      "\n[log]\nsignals = [\"" + (dac ? "dac" : "drive") + ".y\", \"stage.y\"]\nperiod = 20e-6\n";
  return record_run(dir, name, text);
}

const char* kStage =
    "[[block]]\nname = \"stage\"\ntype = \"plant.second_order\"\nwn = 2700.0\nzeta = 0.3\n"
    "gain = 1e-6\n";

double value_of(const identify::PlantFit& fit, const std::string& name) {
  for (const auto& v : fit.values) {
    if (v.name == name) return v.value;
  }
  FAIL("no fitted value " << name);
  return NAN;
}

}  // namespace

TEST_CASE("identify second_order: a known stage from its own run file to 0.1 %") {
  TempDir dir;
  const std::string h5 = record(dir, "own", kStage, false);
  const identify::LoggedPair pair =
      identify::read_logged_pair(h5, "/signals/drive/y", "/signals/stage/y", true);
  REQUIRE(pair.t.size() == 2001);
  CHECK(pair.t.back() == doctest::Approx(0.04));
  const identify::PlantFit fit = identify::fit_second_order(pair, {});
  CHECK(fit.type == "plant.second_order");
  CHECK(std::abs(value_of(fit, "wn") / 2700.0 - 1.0) < 1e-3);
  CHECK(std::abs(value_of(fit, "zeta") / 0.3 - 1.0) < 1e-3);
  CHECK(std::abs(value_of(fit, "gain") / 1e-6 - 1.0) < 1e-3);
  // The residual is the input's linear replay between samples: far below the output.
  CHECK(fit.rms_residual < 1e-3 * fit.output_rms);
  CHECK(fit.samples == 2001);
  // Conditioning. y is proportional to the gain, so ∂y/∂ln(gain) = y: its relative
  // sensitivity is 1 (to the residual's size); JᵀJ is positive definite.
  REQUIRE(fit.values.size() == 3);
  CHECK(fit.values[2].sensitivity == doctest::Approx(1.0).epsilon(1e-3));
  CHECK(fit.condition_number >= 1.0);
  CHECK(std::isfinite(fit.condition_number));
  for (const auto& v : fit.values) CHECK(v.uncertainty < 1e-3);
}

TEST_CASE("identify second_order: a DAC-driven stage, the input held, is recovered exactly") {
  TempDir dir;
  const std::string h5 = record(dir, "dac", kStage, true);
  const identify::LoggedPair pair =
      identify::read_logged_pair(h5, "/signals/dac/y", "/signals/stage/y", true);
  identify::PlantFitOptions opt;
  opt.hold_input = true;
  const identify::PlantFit fit = identify::fit_second_order(pair, opt);
  // Held between samples the replay is the run's own input: only the optimiser's tolerance is
  // left.
  CHECK(std::abs(value_of(fit, "wn") / 2700.0 - 1.0) < 1e-6);
  CHECK(std::abs(value_of(fit, "zeta") / 0.3 - 1.0) < 1e-6);
  CHECK(std::abs(value_of(fit, "gain") / 1e-6 - 1.0) < 1e-6);
  CHECK(fit.rms_residual < 1e-6 * fit.output_rms);
}

TEST_CASE("identify second_order: the window --from/--to is the error's window") {
  TempDir dir;
  const std::string h5 = record(dir, "window", kStage, true);
  const identify::LoggedPair pair =
      identify::read_logged_pair(h5, "/signals/dac/y", "/signals/stage/y", true);
  identify::PlantFitOptions opt;
  opt.hold_input = true;
  opt.from = 0.01;
  opt.to = 0.03;
  const identify::PlantFit fit = identify::fit_second_order(pair, opt);
  CHECK(fit.samples == identify::samples_in_window(pair, 0.01, 0.03));
  CHECK(fit.samples == 1001);  // 0.01 s to 0.03 s at 20 µs, both ends
  CHECK(std::abs(value_of(fit, "wn") / 2700.0 - 1.0) < 1e-5);
}

TEST_CASE("identify transfer_function: a second-order plant.transfer_function to 0.1 %") {
  TempDir dir;
  // H(s) = 5·ωn² / (s² + 2ζωn s + ωn²) with ωn = 3000 rad/s, ζ = 0.2.
  const std::string h5 = record(dir, "tf",
                                "[[block]]\nname = \"stage\"\ntype = \"plant.transfer_function\"\n"
                                "num = [4.5e7]\nden = [1.0, 1200.0, 9.0e6]\n",
                                true);
  const identify::LoggedPair pair =
      identify::read_logged_pair(h5, "/signals/dac/y", "/signals/stage/y", true);
  identify::PlantFitOptions opt;
  opt.hold_input = true;
  const identify::PlantFit fit = identify::fit_transfer_function(pair, 2, opt);
  CHECK(fit.type == "plant.transfer_function");
  REQUIRE(fit.params.size() == 2);
  const auto& num = std::get<std::vector<double>>(fit.params[0].second);
  const auto& den = std::get<std::vector<double>>(fit.params[1].second);
  REQUIRE(num.size() == 2);
  REQUIRE(den.size() == 3);
  CHECK(den[0] == 1.0);
  CHECK(std::abs(den[1] / 1200.0 - 1.0) < 1e-3);
  CHECK(std::abs(den[2] / 9.0e6 - 1.0) < 1e-3);
  CHECK(std::abs(num[1] / 4.5e7 - 1.0) < 1e-3);
  CHECK(std::abs(num[0]) < 1e-3 * 4.5e7 / 3000.0);  // no zero: the s¹ coefficient vanishes
  CHECK(std::abs(value_of(fit, "wn1") / 3000.0 - 1.0) < 1e-3);
  CHECK(std::abs(value_of(fit, "zeta1") / 0.2 - 1.0) < 1e-3);
}

TEST_CASE("identify transfer_function: an odd order keeps every pole stable (first-order lag)") {
  TempDir dir;
  // H(s) = 2·500 / (s + 500).
  const std::string h5 = record(dir, "lag",
                                "[[block]]\nname = \"stage\"\ntype = \"plant.transfer_function\"\n"
                                "num = [1000.0]\nden = [1.0, 500.0]\n",
                                true);
  const identify::LoggedPair pair =
      identify::read_logged_pair(h5, "/signals/dac/y", "/signals/stage/y", true);
  identify::PlantFitOptions opt;
  opt.hold_input = true;
  const identify::PlantFit fit = identify::fit_transfer_function(pair, 1, opt);
  const auto& num = std::get<std::vector<double>>(fit.params[0].second);
  const auto& den = std::get<std::vector<double>>(fit.params[1].second);
  REQUIRE(den.size() == 2);
  CHECK(den[1] > 0.0);
  CHECK(std::abs(den[1] / 500.0 - 1.0) < 1e-3);
  CHECK(std::abs(num.back() / 1000.0 - 1.0) < 1e-3);
}

TEST_CASE("identify: a record that cannot be fitted is a user error naming the file") {
  TempDir dir;
  const std::string h5 = record(dir, "bad", kStage, true);
  const auto message_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const UserError& e) {
      return e.what();
    }
    return "(no exception)";
  };
  const std::string wrong = message_of(
      [&] { (void)identify::read_logged_pair(h5, "/signals/dac/y", "/signals/stage/x", true); });
  CHECK(wrong.find(h5) != std::string::npos);
  CHECK(wrong.find("no dataset '/signals/stage/x'") != std::string::npos);
  const identify::LoggedPair pair =
      identify::read_logged_pair(h5, "/signals/dac/y", "/signals/stage/y", true);
  identify::PlantFitOptions opt;
  opt.from = 0.03;
  opt.to = 0.030001;
  const std::string narrow = message_of([&] { (void)identify::fit_second_order(pair, opt); });
  CHECK(narrow.find("holds 1 samples") != std::string::npos);
  identify::LoggedPair constant = pair;
  for (double& u : constant.u) u = 1.0;
  const std::string flat = message_of([&] { (void)identify::fit_second_order(constant, {}); });
  CHECK(flat.find("is constant") != std::string::npos);
  identify::LoggedPair uneven = pair;
  uneven.t[7] += 5e-6;
  const std::string axis = message_of([&] { (void)identify::fit_second_order(uneven, {}); });
  CHECK(axis.find("not uniform") != std::string::npos);
}
