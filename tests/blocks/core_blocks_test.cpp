// Checks shared by the core blocks (trajectory, math, plant, daq, control, metrics): each type
// lives at blocks/<family>/<name>.cpp, documents every port and parameter, and evaluates
// without allocating.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "framework/registry.hpp"
#include "support/allocation_counter.hpp"
#include "support/block_harness.hpp"
#include "support/build_paths.hpp"

namespace {
using piezosim::BlockRegistry;
using piezosim::ParamValue;
using piezosim::testing::AllocationCounter;
using piezosim::testing::BlockHarness;
using V = std::vector<double>;

const std::set<std::string> kFamilies{"trajectory", "math", "plant", "daq", "control", "metrics"};

const std::vector<std::string> kTypes{"trajectory.constant",
                                      "trajectory.step",
                                      "trajectory.sine",
                                      "trajectory.multisine",
                                      "trajectory.chirp",
                                      "trajectory.triangle",
                                      "trajectory.square",
                                      "trajectory.from_file",
                                      "math.gain",
                                      "math.sum",
                                      "math.product",
                                      "math.saturation",
                                      "math.integrator",
                                      "math.delay",
                                      "math.mux",
                                      "math.demux",
                                      "plant.second_order",
                                      "plant.state_space",
                                      "plant.transfer_function",
                                      "daq.sample_hold",
                                      "control.pid",
                                      "metrics.tracking_error"};

std::string csv_path() {
  const auto path = std::filesystem::temp_directory_path() / "piezosim_core_blocks_test.csv";
  std::ofstream(path) << "t,y\n0,0\n0.001,1\n0.003,-1\n";
  return path.string();
}
}  // namespace

TEST_CASE("core blocks: every type is registered and documented") {
  for (const std::string& type : kTypes) {
    CAPTURE(type);
    const auto* entry = BlockRegistry::instance().find(type);
    REQUIRE(entry != nullptr);
    const auto& d = entry->description;
    CHECK(!d.doc.empty());
    for (const auto& p : d.inputs) CHECK(!p.doc.empty());
    for (const auto& p : d.outputs) CHECK(!p.doc.empty());
    for (const auto& p : d.params) {
      CAPTURE(p.name);
      CHECK(!p.doc.empty());
    }
  }
}

TEST_CASE("core blocks: the type name is the path blocks/<family>/<name>.cpp") {
  // Every folder of blocks/ is a family. A .cpp there that registers a block is named after its
  // type; one that registers none is code its family shares (hysteresis/play_operator.cpp,
  // memory_model.cpp, pi_identification.cpp) and must not look like a block's file.
  const auto blocks_dir =
      std::filesystem::path(piezosim::testing::build_paths().source_dir) / "blocks";
  std::set<std::string> families;
  for (const auto& f : std::filesystem::directory_iterator(blocks_dir)) {
    if (f.is_directory()) families.insert(f.path().filename().string());
  }
  CHECK(families.count("hysteresis") == 1);
  for (const std::string& family : kFamilies) CHECK(families.count(family) == 1);
  std::set<std::string> registered;
  for (const auto* e : BlockRegistry::instance().sorted()) {
    const std::string& type = e->description.type;
    const std::string family = type.substr(0, type.find('.'));
    if (family == "testing" || family == "custom") continue;  // test-local blocks
    registered.insert(type);
    const std::string name = type.substr(type.find('.') + 1);
    CAPTURE(type);
    CHECK(families.count(family) == 1);
    CHECK(std::filesystem::exists(blocks_dir / family / (name + ".cpp")));
  }
  int files = 0;
  for (const std::string& family : families) {
    for (const auto& f : std::filesystem::directory_iterator(blocks_dir / family)) {
      if (f.path().extension() != ".cpp") continue;
      CAPTURE(f.path().string());
      std::ifstream in(f.path());
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      const bool registers = text.find("PZ_REGISTER_BLOCK(") != std::string::npos;
      CHECK(registered.count(family + "." + f.path().stem().string()) == (registers ? 1 : 0));
      ++files;
    }
  }
  CHECK(files >= 34);  // 31 blocks and the hysteresis family's 3 shared sources
}

TEST_CASE("core blocks: output, derivatives, update, commit and events do not allocate") {
  Eigen::MatrixXd a(2, 2);
  a << 0, 1, -4, -0.4;
  const std::vector<std::pair<std::string, std::map<std::string, ParamValue>>> cases{
      {"trajectory.constant", {{"value", V{1.0, 2.0}}}},
      {"trajectory.step", {{"time", 1e-3}}},
      {"trajectory.sine", {{"frequency", 50.0}}},
      {"trajectory.multisine", {{"amplitudes", V{1.0, 2.0}}, {"frequencies", V{3.0, 4.0}}}},
      {"trajectory.chirp", {{"f0", 1.0}, {"f1", 100.0}, {"duration", 1e-3}}},
      {"trajectory.triangle", {{"high", 1.0}, {"rate", 1e3}}},
      {"trajectory.square", {{"frequency", 500.0}}},
      {"trajectory.from_file", {{"file", csv_path()}}},
      {"math.gain", {{"gain", a}}},
      {"math.sum", {{"signs", std::string("+-")}}},
      {"math.product", {{"ops", std::string("*/")}}},
      {"math.saturation", {{"lower", -1.0}, {"upper", 1.0}}},
      {"math.integrator", {}},
      {"math.delay", {{"period", 1e-3}, {"samples", std::int64_t{3}}}},
      {"math.mux", {}},
      {"math.demux", {{"widths", V{1.0, 1.0}}}},
      {"plant.second_order", {{"wn", 2700.0}, {"zeta", 0.3}}},
      {"plant.state_space", {{"A", a}, {"B", V{0.0, 1.0}}, {"C", V{1.0, 0.0}}, {"D", 0.5}}},
      {"plant.transfer_function", {{"num", V{1.0, 2.0}}, {"den", V{1.0, 3.0, 2.0}}}},
      {"daq.sample_hold",
       {{"period", 1e-3},
        {"bits", std::int64_t{12}},
        {"range", V{-1.0, 1.0}},
        {"noise_rms", 0.01},
        {"delay", std::int64_t{2}}}},
      {"control.pid", {{"period", 1e-3}, {"kp", 1.0}, {"ki", 2.0}, {"kd", 0.1}, {"u_max", 1.0}}},
      {"metrics.tracking_error", {}},
  };
  CHECK(cases.size() == kTypes.size());
  for (const auto& test_case : cases) {
    // Not a structured binding: clang 14 (the asan preset) cannot capture one in CAPTURE's lambda.
    const auto& type = test_case.first;
    const auto& params = test_case.second;
    CAPTURE(type);
    BlockHarness h(type, params);
    auto& block = h.block();
    std::vector<double> dxdt(static_cast<std::size_t>(block.continuous_state_size()) + 1, 0.0);
    h.fire_time_events(1e-2);  // warm the harness; events themselves are checked below
    AllocationCounter counter;
    for (int k = 0; k < 10; ++k) {
      const auto ctx = h.context(1e-3 * k);
      if (!block.time_events().empty()) block.on_time_event(ctx);
      block.output(ctx);
      block.derivatives(ctx, dxdt.data());
      block.update(ctx);
      block.commit(ctx);
    }
    CHECK(counter.count() == 0);
  }
}
