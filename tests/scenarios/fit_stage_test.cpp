// scenarios/fit_stage.toml: a chirp response recorded from a known stage (the quickstart's,
// ωn = 2700 rad/s, ζ = 0.3, 1 µm/V), fitted back by `piezosim identify second_order` (issue 17).
#include <doctest/doctest.h>

#include <toml++/toml.h>

#include <cmath>
#include <string>

#include "support/identify_support.hpp"
#include "support/scenario_support.hpp"

using namespace piezosim::testing;

TEST_CASE("scenario fit_stage: identify second_order recovers ωn and ζ to 0.5 %") {
  const scen::ScenarioRun run("fit_stage");
  const std::string h5 = run.file();
  const std::string out_file = run.dir().file("fit.toml");
  const CliResult r = run_cli("identify second_order \"" + h5 +
                              "\" --input /signals/dac/y --output /signals/stage/y "
                              "--interpolation hold --block-name fitted -o \"" +
                              out_file + "\"");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(r.output.find("RMS residual") != std::string::npos);
  CHECK(r.output.find("cond(JᵀJ)") != std::string::npos);
  const toml::table block = first_block(read_text(out_file));
  CHECK(block["name"].value<std::string>() == "fitted");
  CHECK(block["type"].value<std::string>() == "plant.second_order");
  const double wn = block["wn"].value<double>().value_or(NAN);
  const double zeta = block["zeta"].value<double>().value_or(NAN);
  const double gain = block["gain"].value<double>().value_or(NAN);
  MESSAGE("fit_stage: wn = " << wn << " rad/s, zeta = " << zeta << ", gain = " << gain);
  CHECK(std::abs(wn / 2700.0 - 1.0) < 5e-3);
  CHECK(std::abs(zeta / 0.3 - 1.0) < 5e-3);
  CHECK(std::abs(gain / 1e-6 - 1.0) < 5e-3);
}

TEST_CASE("identify second_order | transfer_function: user errors exit 2 and say what to fix") {
  TempDir dir;
  const std::string h5 = dir.file("rec.h5");
  REQUIRE(run_cli("run \"" + source_path("scenarios/fit_stage.toml") +
                  "\" -q --set simulation.t_end=0.01 -o \"" + h5 + "\"")
              .status == 0);
  const std::string io = " --input /signals/dac/y --output /signals/stage/y";
  const auto expect = [](const std::string& args, const std::string& message) {
    const CliResult r = run_cli("identify " + args);
    CAPTURE(args);
    CAPTURE(r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find(message) != std::string::npos);
  };
  expect("second_order \"" + h5 + "\"", "needs --input and --output");
  expect("second_order" + io, "needs a run file");
  expect("second_order \"" + h5 + "\"" + io + " --bogus", "unknown option '--bogus'");
  expect("second_order \"" + h5 + "\"" + io + " --from 0.005 --to 0.002", "--to must be after");
  expect("second_order \"" + h5 + "\"" + io + " --interpolation cubic", "--interpolation");
  expect("second_order \"" + h5 + "\"" + io + " --method LD_LBFGS", "LD_LBFGS");
  expect("second_order \"" + h5 + "\" --input /scenario --output /signals/stage/y",
         "is not numeric");
  expect("transfer_function \"" + h5 + "\"" + io + " --order 0", "--order");
  expect("second_order \"" + h5 + "\"" + io + " --thresholds 0,1", "unknown option");
  const CliResult help = run_cli("identify --help");
  CHECK(help.status == 0);
  CHECK(help.output.find("identify second_order RUN.h5") != std::string::npos);
  CHECK(help.output.find("identify transfer_function RUN.h5") != std::string::npos);
}
