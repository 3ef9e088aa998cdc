// The `unit` parameter of every trajectory source (blocks/trajectory/trajectory_source.hpp):
// y gets it, dy and ddy the unit per second and per second squared; the run file carries them.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "output/hdf5_log.hpp"
#include "support/block_harness.hpp"
#include "support/cli.hpp"
#include "support/h5_read.hpp"
#include "support/run_scenario.hpp"

namespace {
using piezosim::ParamValue;
using piezosim::testing::BlockHarness;
using V = std::vector<double>;
namespace fs = std::filesystem;

std::string table() {
  const fs::path path = fs::temp_directory_path() / "piezosim_trajectory_unit_test.csv";
  std::ofstream(path) << "t,u\n0,0\n1,1\n";
  return path.string();
}
}  // namespace

TEST_CASE("trajectory sources: unit sets y, dy and ddy, without it they are unitless") {
  const std::map<std::string, std::map<std::string, ParamValue>> required = {
      {"trajectory.constant", {{"value", 1.0}}},
      {"trajectory.step", {{"time", 1e-3}}},
      {"trajectory.sine", {{"frequency", 50.0}}},
      {"trajectory.multisine", {{"amplitudes", V{1.0}}, {"frequencies", V{3.0}}}},
      {"trajectory.chirp", {{"f0", 1.0}, {"f1", 100.0}, {"duration", 1e-3}}},
      {"trajectory.triangle", {{"high", 1.0}, {"rate", 1e3}}},
      {"trajectory.square", {{"frequency", 500.0}}},
      {"trajectory.from_file", {{"file", table()}}},
  };
  for (const auto& [type, params] : required) {
    const auto& type_of_case = type;  // clang 14 (asan preset) cannot capture a structured binding
    CAPTURE(type_of_case);
    auto with_unit = params;
    with_unit["unit"] = std::string("m");
    BlockHarness h(type, with_unit);
    REQUIRE(h.block().outputs().size() == 3);
    CHECK(h.block().outputs()[0].unit == "m");
    CHECK(h.block().outputs()[1].unit == "m/s");
    CHECK(h.block().outputs()[2].unit == "m/s^2");
    BlockHarness plain(type, params);
    CHECK(plain.block().outputs()[0].unit == "");
    CHECK(plain.block().outputs()[1].unit == "/s");
    CHECK(plain.block().outputs()[2].unit == "/s^2");
  }
}

TEST_CASE("trajectory sources: the unit reaches the run file") {
  const std::string text = R"(
[simulation]
t_end = 1e-3
[[block]]
name = "ref"
type = "trajectory.sine"
frequency = 50.0
amplitude = 15e-6
unit = "m"
[log]
signals = ["ref.y", "ref.dy"]
period = 1e-4
)";
  piezosim::testing::TempDir dir;
  const std::string out = dir.file("unit.h5");
  {
    piezosim::Hdf5Log log(out, text);
    auto run = piezosim::testing::run_text(text, &log);
    REQUIRE(run->result.status == piezosim::RunResult::Status::kCompleted);
    log.close({}, {});
  }
  CHECK(piezosim::testing::read_string_attribute(out, "/signals/ref/y", "units") == "m");
  CHECK(piezosim::testing::read_string_attribute(out, "/signals/ref/dy", "units") == "m/s");
}
