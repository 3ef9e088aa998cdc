// `piezosim identify` (framework/cli/identify_command.cpp) and the HDF5 reader it uses
// (output/hdf5_reader.hpp): data made by a scenario, identified, the printed TOML block parsed
// and run again; user errors.
#include <doctest/doctest.h>

#include <toml++/toml.h>

#include <cmath>
#include <string>
#include <vector>

#include "framework/error.hpp"
#include "output/hdf5_reader.hpp"
#include "support/build_paths.hpp"
#include "support/identify_support.hpp"
#include "support/scenario_support.hpp"

using namespace piezosim::testing;
using namespace piezosim::testing::scen;

namespace {

// Table 2.1 (µm/V, V).
const std::vector<double> kW = {0.0824, 0.0178, 0.0071, 0.0048, 0.0041, 0.0025, 0.0012,
                                0.0022, 0.0010, 0.0007, 0.0011, 0.0003, 0.0033, 0.0018,
                                0.0011, 0.0009, 0.0031, 0.0023, 0.0038, 0.0012, 0.0043,
                                0.0101, 0.0009, 0.0006, 0.0004, 0.0079};
const std::vector<double> kEta = {0.35, 1.04, 1.74, 1.87, 3.13, 0.97, 2.27, 0.69, 0.75,
                                  0.51, 0.54, 0.31, 0.49, 0.26, 0.18, 0.19, 0.17, 0.15,
                                  0.15, 0.07, 0.29, 0.16, 0.35, 0.35, 0.35, 0.35};
const char* kThresholds = "0,1,2,3,4,5,6,7,8,9,10,12,14,16,18,20,22,24,26,28,30,35,40,45,50,55";
const char* kThresholdsToml =
    "[0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 12.0, 14.0, 16.0, 18.0, 20.0, "
    "22.0, 24.0, 26.0, 28.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0]";

std::string toml_list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

/// An identification input over 0–60 V: the sum of a slow (0–40 V, 8 V/s) and a fast
/// (0–20 V, 20 V/s) triangle, 0 → 28 → 16 → 44 → 32 → 60 → 32 → 44 → 16 → 28 → 0 V in 10 s,
/// every corner on the 0.01 s log grid. `blocks` is the stage (named "stage", input u) and
/// whatever else; `connections` and `signals` are added.
std::string record_scenario(const std::string& blocks, const std::string& connections = "",
                            const std::string& signals = "\"u.y\", \"stage.y\"",
                            double t_end = 10.0) {
  return "[simulation]\nt_end = " + std::to_string(t_end) +
         "\n\n"
         "[[block]]\nname = \"slow\"\ntype = \"trajectory.triangle\"\nlow = 0.0\nhigh = 40.0\nrate "
         "= 8.0\n\n"
         "[[block]]\nname = \"fast\"\ntype = \"trajectory.triangle\"\nlow = 0.0\nhigh = 20.0\nrate "
         "= 20.0\n\n"
         "[[block]]\nname = \"u\"\ntype = \"math.sum\"\nsigns = \"++\"\n\n" +
         blocks + "\n[connections]\nu.u1 = \"slow.y\"\nu.u2 = \"fast.y\"\n" + connections +
         "\n[log]\nperiod = 0.01\nsignals = [" + signals + "]\n";
}

std::vector<double> numbers(const toml::table& block, const char* key) {
  std::vector<double> out;
  const toml::array* a = block[key].as_array();
  REQUIRE(a != nullptr);
  for (const auto& n : *a) out.push_back(n.value<double>().value_or(NAN));
  return out;
}

std::string stdout_of(const std::string& args) {
  // Without 2>&1: the TOML on stdout must parse on its own.
  const std::string cmd = "\"" + piezosim::testing::cli_path() + "\" " + args + " 2>/dev/null";
  std::string out;
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  REQUIRE(pclose(pipe) == 0);
  return out;
}

}  // namespace

TEST_CASE("identify pi: the classical weights from their own record, and the printed block runs") {
  TempDir dir;
  const std::string h5 = record_run(
      dir, "classical",
      record_scenario("[[block]]\nname = \"stage\"\ntype = \"hysteresis.prandtl_ishlinskii\"\n"
                      "thresholds = " +
                          std::string(kThresholdsToml) + "\nweights = " + toml_list(kW) + "\n",
                      "stage.u = \"u.y\"\n"));
  const std::string out = stdout_of(
      "identify pi " + h5 + " --input /signals/u/y --output /signals/stage/y --thresholds " +
      kThresholds + " --block-name model");
  const PrintedFit fit = parse_fit_line(out);
  REQUIRE(fit.ok);
  CHECK(fit.max_percent < 1e-8);
  CHECK(out.find("classical PI operator") != std::string::npos);
  const toml::table block = first_block(out);
  CHECK(block["name"].value<std::string>() == "model");
  CHECK(block["type"].value<std::string>() == "hysteresis.prandtl_ishlinskii");
  const std::vector<double> w = numbers(block, "weights");
  REQUIRE(w.size() == kW.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    CAPTURE(i);
    CHECK(std::abs(w[i] - kW[i]) < 1e-8);
  }
  // Paste the printed text into a scenario next to the stage: the model reproduces it.
  const std::string h5b = record_run(
      dir, "pasted",
      record_scenario(
          "[[block]]\nname = \"stage\"\ntype = \"hysteresis.prandtl_ishlinskii\"\n"
          "thresholds = " +
              std::string(kThresholdsToml) + "\nweights = " + toml_list(kW) + "\n\n" + out +
              "\n[[block]]\nname = \"err\"\ntype = \"metrics.tracking_error\"\n",
          "stage.u = \"u.y\"\nmodel.u = \"u.y\"\nerr.r = \"stage.y\"\nerr.y = \"model.y\"\n"));
  const Dataset2 e = read_dataset(h5b, "/metrics/err/max_abs_error");
  REQUIRE(e.ok);
  CHECK(e.data[0] < 1e-9);
}

TEST_CASE("identify pi --eta: the modified operator of Table 2.1 with its eta fixed") {
  TempDir dir;
  const std::string h5 =
      record_run(dir, "modified",
                 record_scenario("[[block]]\nname = \"stage\"\ntype = \"hysteresis.modified_pi\"\n"
                                 "thresholds = " +
                                     std::string(kThresholdsToml) + "\nweights = " + toml_list(kW) +
                                     "\neta = " + toml_list(kEta) + "\n",
                                 "stage.u = \"u.y\"\n"));
  std::string eta;
  for (std::size_t i = 0; i < kEta.size(); ++i) {
    if (i > 0) eta += ',';
    eta += std::to_string(kEta[i]);
  }
  const std::string out = stdout_of(
      "identify pi " + h5 + " --input /signals/u/y --output /signals/stage/y --thresholds " +
      kThresholds + " --eta " + eta);
  const toml::table block = first_block(out);
  CHECK(block["type"].value<std::string>() == "hysteresis.modified_pi");
  const std::vector<double> w = numbers(block, "weights");
  const std::vector<double> e = numbers(block, "eta");
  REQUIRE(w.size() == 26);
  for (std::size_t i = 0; i < 26; ++i) {
    CAPTURE(i);
    CHECK(std::abs(w[i] - kW[i]) < 1e-8);
    CHECK(e[i] == doctest::Approx(kEta[i]));
  }
  CHECK(parse_fit_line(out).max_abs < 1e-9);
}

TEST_CASE("identify pi --modified --eta-search common: eta recovered by the outer search") {
  TempDir dir;
  const std::vector<double> r = {0, 2, 5, 10, 20};
  const std::vector<double> w = {0.08, 0.02, 0.015, 0.01, 0.02};
  const std::string h5 = record_run(
      dir, "common",
      record_scenario("[[block]]\nname = \"stage\"\ntype = \"hysteresis.modified_pi\"\n"
                      "thresholds = " +
                          toml_list(r) + "\nweights = " + toml_list(w) + "\neta = [0.6]\n",
                      "stage.u = \"u.y\"\n"));
  const std::string out = stdout_of("identify pi " + h5 +
                                    " --input /signals/u/y --output /signals/stage/y "
                                    "--thresholds 0,2,5,10,20 --modified --eta-search common");
  const toml::table block = first_block(out);
  const std::vector<double> eta = numbers(block, "eta");
  const std::vector<double> wf = numbers(block, "weights");
  REQUIRE(eta.size() == 5);
  CHECK(eta[0] == 1.0);  // r = 0: η has no effect
  for (std::size_t i = 1; i < 5; ++i) CHECK(std::abs(eta[i] - 0.6) < 1e-5);
  for (std::size_t i = 0; i < 5; ++i) CHECK(std::abs(wf[i] - w[i]) < 1e-6);
  CHECK(parse_fit_line(out).max_percent < 1e-4);
  CHECK(out.find("eta searched (common)") != std::string::npos);
}

TEST_CASE("identify pi --offset -o FILE: the offset blocks, written to a file, run") {
  TempDir dir;
  const std::string h5 =
      record_run(dir, "offset",
                 record_scenario(
                     "[[block]]\nname = \"pi\"\ntype = \"hysteresis.prandtl_ishlinskii\"\n"
                     "thresholds = [0.0, 3.0, 10.0]\nweights = [0.1, 0.05, 0.02]\n\n"
                     "[[block]]\nname = \"bias\"\ntype = \"trajectory.constant\"\nvalue = -0.75\n\n"
                     "[[block]]\nname = \"stage\"\ntype = \"math.sum\"\nsigns = \"++\"\n",
                     "pi.u = \"u.y\"\nstage.u1 = \"pi.y\"\nstage.u2 = \"bias.y\"\n"));
  const std::string toml_file = dir.file("fit.toml");
  const CliResult r = run_cli("identify pi " + h5 +
                              " --input /signals/u/y --output /signals/stage/y --thresholds 0,3,10 "
                              "--offset --block-name fit -o " +
                              toml_file);
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(r.output.find("# wrote " + toml_file) != std::string::npos);
  CHECK(r.output.find("offset -0.75") != std::string::npos);
  CHECK(r.output.find("[[block]]") == std::string::npos);  // the block went to the file
  const std::string text = read_text(toml_file);
  const toml::table t = toml::parse(text);
  const toml::array& blocks = *t["block"].as_array();
  REQUIRE(blocks.size() == 3);
  CHECK(blocks[1].as_table()->at("name").value<std::string>() == "fit_offset");
  CHECK(blocks[1].as_table()->at("value").value<double>().value() ==
        doctest::Approx(-0.75).epsilon(1e-9));
  // The three blocks with the connections the comment gives reproduce the stage.
  const std::string h5b = record_run(
      dir, "offset_pasted",
      record_scenario(
          "[[block]]\nname = \"stage\"\ntype = \"hysteresis.prandtl_ishlinskii\"\n"
          "thresholds = [0.0, 3.0, 10.0]\nweights = [0.1, 0.05, 0.02]\n\n" +
              text + "\n[[block]]\nname = \"err\"\ntype = \"metrics.tracking_error\"\n",
          "stage.u = \"u.y\"\nfit.u = \"u.y\"\nfit_total.u1 = \"fit.y\"\n"
          "fit_total.u2 = \"fit_offset.y\"\nerr.r = \"stage.y\"\nerr.y = \"fit_total.y\"\n"));
  const Dataset2 e = read_dataset(h5b, "/metrics/err/max_abs_error");
  REQUIRE(e.ok);
  CHECK(std::abs(e.data[0] - 0.75) < 1e-9);  // the model has the offset, this stage not
}

TEST_CASE("identify memory_polynomial: the cubic reference curves from a major loop") {
  TempDir dir;
  const std::string h5 = record_run(
      dir, "loop",
      "[simulation]\nt_end = 20.0\n\n"
      "[[block]]\nname = \"u\"\ntype = \"trajectory.triangle\"\nlow = 0.0\nhigh = 100.0\nrate = "
      "10.0\n\n"
      "[[block]]\nname = \"stage\"\ntype = \"hysteresis.memory_polynomial\"\n"
      "ascending = [0.0, 0.10, 6.0e-4, -2.0e-6]\ndescending = [0.0, 0.18, -2.0e-4, -2.0e-6]\n"
      "range = [0.0, 100.0]\n\n"
      "[connections]\nstage.u = \"u.y\"\n\n[log]\nperiod = 0.1\nsignals = [\"u.y\", "
      "\"stage.y\"]\n");
  const std::string out = stdout_of("identify memory_polynomial " + h5 +
                                    " --input /signals/u/y --output /signals/stage/y");
  CAPTURE(out);
  const toml::table block = first_block(out);
  CHECK(block["type"].value<std::string>() == "hysteresis.memory_polynomial");
  const std::vector<double> a = numbers(block, "ascending"), d = numbers(block, "descending");
  const std::vector<double> a_true = {0.0, 0.10, 6.0e-4, -2.0e-6};
  const std::vector<double> d_true = {0.0, 0.18, -2.0e-4, -2.0e-6};
  REQUIRE(a.size() == 4);
  REQUIRE(d.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    CAPTURE(i);
    CHECK(std::abs(a[i] - a_true[i]) < 1e-9);
    CHECK(std::abs(d[i] - d_true[i]) < 1e-9);
  }
  CHECK(numbers(block, "range") == std::vector<double>{0.0, 100.0});
  CHECK(out.find("model over the record") != std::string::npos);
  // --degree 2 is a worse fit, still a valid block.
  const std::string out2 = stdout_of("identify memory_polynomial " + h5 +
                                     " --input /signals/u/y --output /signals/stage/y --degree 2");
  CHECK(numbers(first_block(out2), "ascending").size() == 3);
}

TEST_CASE("identify: user errors exit 2 and say what to fix") {
  TempDir dir;
  const std::string h5 = record_run(
      dir, "rec",
      record_scenario(
          "[[block]]\nname = \"stage\"\ntype = \"hysteresis.prandtl_ishlinskii\"\n"
          "thresholds = [0.0, 5.0]\nweights = [0.1, 0.05]\n\n"
          "[[block]]\nname = \"both\"\ntype = \"math.mux\"\n\n"
          "[[block]]\nname = \"adc\"\ntype = \"daq.sample_hold\"\nperiod = 0.1\n",
          "stage.u = \"u.y\"\nboth.u1 = \"u.y\"\nboth.u2 = \"stage.y\"\nadc.u = \"u.y\"\n",
          "\"u.y\", \"stage.y\", \"both.y\""));
  const std::string io = " --input /signals/u/y --output /signals/stage/y";
  const auto expect = [](const std::string& args, const std::string& message) {
    const CliResult r = run_cli("identify " + args);
    CAPTURE(args);
    CAPTURE(r.output);
    CHECK(r.status == 2);
    CHECK(r.output.find(message) != std::string::npos);
  };
  expect("pi " + dir.file("missing.h5") + io + " --thresholds 0,1", "no such file");
  dir.write("text.h5", "not an HDF5 file\n");
  expect("pi " + dir.file("text.h5") + io + " --thresholds 0,1", "is not an HDF5 file");
  expect("pi " + h5 + " --input /signals/u/x --output /signals/stage/y --thresholds 0,1",
         "no dataset '/signals/u/x'");
  // … and the message lists what there is.
  expect("pi " + h5 + " --input /signals/u/x --output /signals/stage/y --thresholds 0,1",
         "/signals/stage/y");
  expect("pi " + h5 + " --input signals/u/y --output /signals/stage/y --thresholds 0,1",
         "not an absolute dataset path");
  expect("pi " + h5 + " --input /signals --output /signals/stage/y --thresholds 0,1",
         "no dataset '/signals'");
  expect("pi " + h5 + " --input /signals/both/y --output /signals/stage/y --thresholds 0,1",
         "has width 2");
  expect("pi " + h5 + " --thresholds 2,1" + io, "strictly increasing");
  expect("pi " + h5 + " --thresholds 0,-1" + io, "must be >= 0");
  expect("pi " + h5 + " --thresholds 0,x" + io, "'x' is not a finite number");
  expect("pi " + h5 + " --thresholds 0,,2" + io, "empty entry");
  expect("pi " + h5 + " --thresholds 0,1," + io, "empty entry");
  expect("pi " + h5 + io, "needs --thresholds");
  expect("pi " + h5 + " --thresholds 0,1", "needs --input and --output");
  expect("pi --thresholds 0,1" + io, "needs a run file");
  expect("preisach " + h5 + io, "unknown model 'preisach'");
  expect("pi " + h5 + io + " --thresholds 0,1 --degree 2", "--degree applies to");
  expect("memory_polynomial " + h5 + io + " --thresholds 0,1", "applies to 'identify pi' only");
  expect("memory_polynomial " + h5 + io + " --degree 0", "--degree");
  expect("pi " + h5 + io + " --thresholds 0,1 --eta 1,2,3", "--eta has 3 values for 2 thresholds");
  expect("pi " + h5 + io + " --thresholds 0,1 --eta 1 --modified", "exclude each other");
  expect("pi " + h5 + io + " --thresholds 0,1 --eta-search some", "'some' is not");
  expect("pi " + h5 + io + " --thresholds 0,1 --block-name a-b", "is not a block name");
  expect("pi " + h5 + io + " --thresholds 0,1 --bogus", "unknown option '--bogus'");
  // Signals logged on different rates.
  const std::string h5r = record_run(
      dir, "rates",
      "[simulation]\nt_end = 1.0\n\n"
      "[[block]]\nname = \"u\"\ntype = \"trajectory.triangle\"\nhigh = 10.0\nrate = 10.0\n\n"
      "[[block]]\nname = \"adc\"\ntype = \"daq.sample_hold\"\nperiod = 0.1\n\n"
      "[[block]]\nname = \"stage\"\ntype = \"math.gain\"\ngain = 2.0\n\n"
      "[[block]]\nname = \"tick\"\ntype = \"daq.sample_hold\"\nperiod = 0.01\n\n"
      "[connections]\nadc.u = \"u.y\"\nstage.u = \"adc.y\"\ntick.u = \"u.y\"\n\n"
      "[log]\nsignals = [\"tick.y\", \"stage.y\"]\n");
  expect("pi " + h5r + " --input /signals/tick/y --output /signals/stage/y --thresholds 0,1",
         "rows but --output");
  // A record too short for the fit: six samples, all on the rise.
  const std::string h5s = record_run(
      dir, "short",
      "[simulation]\nt_end = 0.05\n\n"
      "[[block]]\nname = \"u\"\ntype = \"trajectory.triangle\"\nhigh = 10.0\nrate = 10.0\n\n"
      "[[block]]\nname = \"stage\"\ntype = \"math.gain\"\ngain = 2.0\n\n"
      "[connections]\nstage.u = \"u.y\"\n\n[log]\nperiod = 0.01\n");
  expect("memory_polynomial " + h5s + io, "has 5 rising and 0 falling samples");
  expect("pi " + h5s + io + " --thresholds " + std::string(kThresholds),
         "too few for 26 operators");
  // Help is not an error.
  const CliResult help = run_cli("identify --help");
  CHECK(help.status == 0);
  CHECK(help.output.find("identify pi RUN.h5") != std::string::npos);
  CHECK(run_cli("identify").status == 2);
}

TEST_CASE("Hdf5Reader: lists and reads datasets, errors name the file and the dataset") {
  TempDir dir;
  const std::string h5 =
      record_run(dir, "reader",
                 record_scenario("[[block]]\nname = \"stage\"\ntype = \"math.gain\"\ngain = 2.0\n\n"
                                 "[[block]]\nname = \"both\"\ntype = \"math.mux\"\n",
                                 "stage.u = \"u.y\"\nboth.u1 = \"u.y\"\nboth.u2 = \"stage.y\"\n",
                                 "\"u.y\", \"stage.y\", \"both.y\"", 1.0));
  const piezosim::Hdf5Reader reader(h5);
  const std::vector<std::string> signals = reader.datasets("/signals");
  CHECK(signals == std::vector<std::string>{"/signals/both/y", "/signals/stage/y", "/signals/u/y"});
  CHECK(reader.datasets("/nowhere").empty());
  CHECK(reader.has_dataset("/signals/u/y"));
  CHECK_FALSE(reader.has_dataset("/signals/u"));    // a group
  CHECK_FALSE(reader.has_dataset("/signals/x/y"));  // a missing intermediate group
  CHECK_FALSE(reader.has_dataset("relative/path"));
  const piezosim::Hdf5Matrix both = reader.read("/signals/both/y");
  CHECK(both.rows == 101);
  CHECK(both.cols == 2);
  for (std::size_t r = 0; r < both.rows; ++r)
    CHECK(both.at(r, 1) == doctest::Approx(2.0 * both.at(r, 0)));
  const piezosim::Hdf5Matrix time = reader.read("/time/log");  // 1-D
  CHECK(time.cols == 1);
  CHECK(time.at(100, 0) == doctest::Approx(1.0));
  CHECK(reader.string_attribute("/signals/stage/y", "block_type") == "math.gain");
  CHECK(reader.string_attribute("/signals/stage/y", "no_such_attribute").empty());

  const auto message_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const piezosim::Error& e) {
      return e.what();
    }
    return "(no exception)";
  };
  const std::string group = message_of([&] { (void)reader.read("/signals"); });
  CHECK(group.find(h5) != std::string::npos);
  CHECK(group.find("'/signals'") != std::string::npos);
  CHECK(group.find("not a dataset") != std::string::npos);
  const std::string missing = message_of([&] { (void)reader.read("/signals/nope/y"); });
  CHECK(missing.find("'/signals/nope/y': no such dataset") != std::string::npos);
  const std::string text = message_of([&] { (void)reader.read("/scenario"); });
  CHECK(text.find("'/scenario': is not numeric") != std::string::npos);
  const std::string no_file = message_of([&] { piezosim::Hdf5Reader r(dir.file("none.h5")); });
  CHECK(no_file.find("none.h5': no such file") != std::string::npos);
}
