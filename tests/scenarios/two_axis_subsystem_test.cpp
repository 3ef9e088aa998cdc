// scenarios/two_axis_subsystem.toml: an XY stage made of one axis subsystem used twice with
// different gains gives, bit for bit, what the same diagram written flat
// (scenarios/two_axis_flat.toml) gives: a subsystem is flattened when the scenario is loaded.
#include <doctest/doctest.h>
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "support/scenario_support.hpp"

namespace {

using namespace piezosim::testing;
using piezosim::testing::scen::ScenarioRun;

/// /signals/<group>/<port> of a run, whole (every column, every row); REQUIREs it exists.
std::vector<double> whole(const ScenarioRun& run, const std::string& group,
                          const std::string& port) {
  const Dataset2 d = read_dataset(run.file(), "/signals/" + group + "/" + port);
  INFO(run.file() << ": /signals/" << group << "/" << port);
  REQUIRE(d.ok);
  REQUIRE(d.rows > 1000);
  return d.data;
}

bool bit_identical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// The 1-D variable-length string attribute `name` of /scenario (empty when absent).
std::vector<std::string> scenario_strings(const std::string& file, const char* name) {
  std::vector<std::string> out;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  const hid_t a = H5Aopen_by_name(f, "scenario", name, H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    const hid_t space = H5Aget_space(a);
    const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
    std::vector<char*> values(n, nullptr);
    const hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5T_CSET_UTF8);
    if (H5Aread(a, mem, values.data()) >= 0) {
      for (char* v : values) out.emplace_back(v == nullptr ? "" : v);
      H5Dvlen_reclaim(mem, space, H5P_DEFAULT, values.data());
    }
    H5Tclose(mem);
    H5Sclose(space);
    H5Aclose(a);
  }
  H5Fclose(f);
  return out;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("two_axis_subsystem: bit-identical to the same diagram written flat") {
  const ScenarioRun sub("two_axis_subsystem");
  const ScenarioRun flat("two_axis_flat");
  // Exposed outputs are logged under the subsystem's name, inner ones under their full name.
  CHECK(bit_identical(whole(sub, "x_axis", "y"), whole(flat, "x_stage", "y")));
  CHECK(bit_identical(whole(sub, "y_axis", "y"), whole(flat, "y_stage", "y")));
  CHECK(bit_identical(whole(sub, "x_axis", "u"), whole(flat, "x_pid", "u")));
  CHECK(bit_identical(whole(sub, "y_axis", "u"), whole(flat, "y_pid", "u")));
  CHECK(bit_identical(whole(sub, "x_axis.drive", "y"), whole(flat, "x_drive", "y")));
  CHECK(bit_identical(whole(sub, "y_axis.drive", "y"), whole(flat, "y_drive", "y")));
  CHECK(bit_identical(whole(sub, "ref_y", "y"), whole(flat, "ref_y", "y")));
  for (const char* m : {"rms_error", "max_abs_error"}) {
    CAPTURE(m);
    const double a = sub.metric("x_axis.err", m);
    const double b = flat.metric("x_err", m);
    CHECK(std::memcmp(&a, &b, sizeof a) == 0);
    const double c = sub.metric("y_axis.err", m);
    const double d = flat.metric("y_err", m);
    CHECK(std::memcmp(&c, &d, sizeof c) == 0);
  }
  // The two uses differ (other gains and stage), and each tracks its reference.
  CHECK_FALSE(bit_identical(whole(sub, "x_axis", "u"), whole(sub, "y_axis", "u")));
  CHECK(sub.metric("x_axis.err", "rms_error") < 0.25 * 10e-6);
  CHECK(sub.metric("y_axis.err", "rms_error") < 0.25 * 10e-6);
  // The inner stage output is logged only as the exposed y: no second copy under its own name.
  CHECK_FALSE(read_dataset(sub.file(), "/signals/x_axis.stage/y").ok);
}

TEST_CASE("two_axis_subsystem: --set with a dotted name equals the flat file's --set") {
  const ScenarioRun sub("two_axis_subsystem", "--set x_axis.pid.kd=5 --set simulation.t_end=0.06");
  const ScenarioRun flat("two_axis_flat", "--set x_pid.kd=5 --set simulation.t_end=0.06");
  CHECK(bit_identical(whole(sub, "x_axis", "y"), whole(flat, "x_stage", "y")));
  CHECK(bit_identical(whole(sub, "y_axis", "y"), whole(flat, "y_stage", "y")));
}

TEST_CASE("two_axis_subsystem: the run file holds the subsystem file's text, byte for byte") {
  const ScenarioRun sub("two_axis_subsystem", "--set simulation.t_end=0.01");
  // axis.toml, used by both axes, once; its path as the scenario writes it (relative to its
  // folder), its text as on disk.
  CHECK(scenario_strings(sub.file(), "included_files") ==
        std::vector<std::string>{"models/axis.toml"});
  const auto texts = scenario_strings(sub.file(), "included_texts");
  REQUIRE(texts.size() == 1);
  CHECK(texts[0] == file_text(source_path("scenarios/models/axis.toml")));
  // /scenario itself stays the top file's text as run.
  CHECK(read_string_dataset(sub.file(), "/scenario").find("type = 'subsystem'") !=
        std::string::npos);
  // A scenario without subsystems records none.
  const ScenarioRun flat("two_axis_flat", "--set simulation.t_end=0.01");
  CHECK(scenario_strings(flat.file(), "included_files").empty());
}

TEST_CASE("two_axis_subsystem: a sweep's run files hold the exposed outputs too") {
  // The same links as `piezosim run` writes: /signals/x_axis/y in every run file of a sweep.
  TempDir dir;
  std::ifstream in(source_path("scenarios/two_axis_subsystem.toml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string axis = "file = \"models/axis.toml\"";
  for (auto at = text.find(axis); at != std::string::npos; at = text.find(axis, at + 1)) {
    text.replace(at, axis.size(), "file = \"" + source_path("scenarios/models/axis.toml") + "\"");
  }
  const std::string scenario = dir.file("two_axis_sweep.toml");
  std::ofstream(scenario) << text << "\n[sweep]\n\"x_axis.pid.kp\" = [1.5e5, 2.5e5]\n";
  const std::string out = dir.file("gains.h5");
  const CliResult r =
      run_cli("sweep " + scenario + " -q -o " + out + " --threads 1 --set simulation.t_end=0.02");
  INFO(r.output);
  REQUIRE(r.status == 0);
  for (const char* run : {"gains.runs/0.h5", "gains.runs/1.h5"}) {
    CAPTURE(run);
    const Dataset2 y = read_dataset(dir.file(run), "/signals/x_axis/y");
    CHECK(y.ok);
    CHECK(y.rows > 100);
  }
  const Dataset2 y0 = read_dataset(dir.file("gains.runs/0.h5"), "/signals/x_axis/u");
  const Dataset2 y1 = read_dataset(dir.file("gains.runs/1.h5"), "/signals/x_axis/u");
  REQUIRE(y0.ok);
  REQUIRE(y1.ok);
  CHECK_FALSE(bit_identical(y0.data, y1.data));  // the swept gain reached the inner pid
  // Each run file records the subsystem file it was built from, like `piezosim run`'s.
  const auto texts = scenario_strings(dir.file("gains.runs/1.h5"), "included_texts");
  REQUIRE(texts.size() == 1);
  CHECK(texts[0] == file_text(source_path("scenarios/models/axis.toml")));
}
