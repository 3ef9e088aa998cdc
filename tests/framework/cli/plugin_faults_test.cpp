// Plugins that are refused, and plugin blocks that fail at run time (issue #15): each a clear
// error naming the plugin or the block, never a crash. The plugins are built beside the tests
// from tests/data/plugins/faults/ (tests/CMakeLists.txt, pz_test_plugin).
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "support/cli.hpp"
#include "support/h5_read.hpp"

using namespace piezosim::testing;
namespace fs = std::filesystem;

namespace {

std::string plugin(const std::string& name) {
  return build_paths().plugin_dir + "/lib" + name + ".so";
}

/// A sine through the plugin block `type` (parameter at = `at`), logged every millisecond.
std::string faulty_scenario(const std::string& type, double at, double t_end = 0.05) {
  return "plugins = [\"" + plugin("pz_faulty_blocks") +
         "\"]\n"
         "[simulation]\nt_end = " +
         std::to_string(t_end) +
         "\n"
         "[[block]]\nname = \"ref\"\ntype = \"trajectory.sine\"\namplitude = 1.0\n"
         "frequency = 10.0\n"
         "[[block]]\nname = \"bad\"\ntype = \"" +
         type + "\"\nat = " + std::to_string(at) +
         "\n"
         "[connections]\nbad.u = \"ref.y\"\n"
         "[log]\nsignals = [\"bad.y\"]\nperiod = 1e-3\n";
}

}  // namespace

TEST_CASE("plugin faults: a file that is not a shared library is refused, naming it") {
  TempDir dir;
  const std::string fake = dir.write("libfake.so", "this is a text file, not a library\n");
  const auto r = run_cli("blocks --plugin \"" + fake + "\"");
  CHECK(r.status == 2);
  CHECK(r.output.find("plugin '" + fake + "' is not a shared library") != std::string::npos);
}

TEST_CASE("plugin faults: a library without piezosim's entry point is refused, naming it") {
  const auto r = run_cli("blocks --plugin \"" + plugin("pz_no_entry") + "\"");
  CHECK(r.status == 2);
  CHECK(r.output.find("plugin '" + plugin("pz_no_entry") + "' has no piezosim entry point") !=
        std::string::npos);
  CHECK(r.output.find("piezosim_add_plugin") != std::string::npos);  // the hint: how to fix it
}

TEST_CASE("plugin faults: a plugin of another plugin ABI is refused, naming both ABIs") {
  const auto r = run_cli("blocks --plugin \"" + plugin("pz_other_abi") + "\"");
  CHECK(r.status == 2);
  // other_abi.cpp exports PIEZOSIM_PLUGIN_ABI_VERSION + 41 = 42 (this build's ABI is 1).
  CHECK(r.output.find("plugin '" + plugin("pz_other_abi") + "' was built for plugin ABI 42") !=
        std::string::npos);
  CHECK(r.output.find("has plugin ABI 1") != std::string::npos);
}

TEST_CASE("plugin faults: a registration that throws is an error naming the plugin, no crash") {
  const auto r = run_cli("blocks --plugin \"" + plugin("pz_registration_throws") + "\"");
  CHECK(r.status == 2);
  CHECK(r.output.find("plugin '" + plugin("pz_registration_throws") +
                      "': a block registration threw: the description of "
                      "faulty.bad_description is broken") != std::string::npos);
}

TEST_CASE("plugin faults: two plugins registering one type name: the second is refused") {
  const auto r = run_cli("blocks --plugin \"" + plugin("pz_twin_a") + "\" --plugin \"" +
                         plugin("pz_twin_b") + "\"");
  CHECK(r.status == 2);
  CHECK(r.output.find("plugin '" + plugin("pz_twin_b") + "': block type 'faulty.twin' is " +
                      "already registered by plugin '" +
                      fs::weakly_canonical(plugin("pz_twin_a")).string() + "'") !=
        std::string::npos);
  // One plugin alone loads, and its type is listed.
  const auto one = run_cli("blocks --plugin \"" + plugin("pz_twin_a") + "\"");
  CHECK(one.status == 0);
  CHECK(one.output.find("faulty.twin") != std::string::npos);
}

TEST_CASE("plugin faults: a plugin block's C++ exception fails the run, naming the block") {
  TempDir dir;
  const std::string scen = dir.write("throws.toml", faulty_scenario("faulty.throws", 0.02));
  const std::string out = dir.file("throws.h5");
  const auto r = run_cli("run \"" + scen + "\" -q -o \"" + out + "\"");
  CHECK(r.status == 3);
  CHECK(r.output.find("block 'bad' (faulty.throws) threw at t = 0.02 s: the faulty block's "
                      "deliberate failure") != std::string::npos);
  // The file holds every row before the failure: t = 0, 1, …, 19 ms, y = sin(2π·10·t).
  const auto t = read_dataset(out, "/time/log");
  const auto y = read_dataset(out, "/signals/bad/y");
  REQUIRE(t.ok);
  REQUIRE(y.ok);
  CHECK(t.rows == 20);
  CHECK(y.rows == t.rows);
  for (hsize_t k = 0; k < t.rows && k < y.rows; ++k) {
    CHECK(t.data[k] == doctest::Approx(1e-3 * static_cast<double>(k)).epsilon(1e-12));
    CHECK(y.data[k] == doctest::Approx(std::sin(2 * M_PI * 10 * t.data[k])).epsilon(1e-9));
  }
}

TEST_CASE("plugin faults: a plugin block's non-finite output fails the run, naming the block") {
  TempDir dir;
  const std::string scen = dir.write("nan.toml", faulty_scenario("faulty.nan", 0.03));
  const std::string out = dir.file("nan.h5");
  const auto r = run_cli("run \"" + scen + "\" -q -o \"" + out + "\"");
  CHECK(r.status == 3);
  CHECK(r.output.find("non-finite at t = 0.03 s: block 'bad' (faulty.nan): output y[0] = nan") !=
        std::string::npos);
  const auto t = read_dataset(out, "/time/log");
  REQUIRE(t.ok);
  CHECK(t.rows == 30);
}

TEST_CASE("plugin faults: validate and run list the plugins loaded, --no-plugins refuses any") {
  TempDir dir;
  const std::string scen = dir.write("p.toml", faulty_scenario("faulty.nan", 1.0, 0.005));
  const std::string listed =
      "plugin      " + fs::weakly_canonical(plugin("pz_faulty_blocks")).string();
  const auto v = run_cli("validate \"" + scen + "\"");
  CHECK(v.status == 0);
  CHECK(v.output.find(listed) != std::string::npos);
  const auto r = run_cli("run \"" + scen + "\" -o \"" + dir.file("p.h5") + "\"");
  CHECK(r.status == 0);
  CHECK(r.output.find(listed) != std::string::npos);

  const std::string refused_out = dir.file("refused.h5");
  const auto refused = run_cli("run \"" + scen + "\" --no-plugins -o \"" + refused_out + "\"");
  CHECK(refused.status == 2);
  CHECK(refused.output.find("p.toml:1:12: error: plugin '" + plugin("pz_faulty_blocks") +
                            "' refused: --no-plugins is given") != std::string::npos);
  CHECK_FALSE(fs::exists(refused_out));
  const auto validate_refused = run_cli("validate \"" + scen + "\" --no-plugins");
  CHECK(validate_refused.status == 2);
  const auto command_line =
      run_cli("blocks --no-plugins --plugin \"" + plugin("pz_faulty_blocks") + "\"");
  CHECK(command_line.status == 2);
  CHECK(command_line.output.find("refused: --no-plugins") != std::string::npos);
  // Without plugins to refuse, --no-plugins changes nothing.
  CHECK(run_cli("validate \"" + source_path("scenarios/quickstart.toml") + "\" --no-plugins")
            .status == 0);
}

TEST_CASE("plugin faults: a registration that ends in std::terminate is the same error, no crash") {
  // pz_registration_terminates throws inside a noexcept function of its initialiser, so the
  // exception never reaches load_plugin(): std::terminate runs while the plugin loads (what the
  // C++ standard lets any exception out of a static initialiser do). The command line's
  // terminate handler reports the error load_plugin() would have thrown, status 2, no abort.
  const auto r = run_cli("blocks --plugin \"" + plugin("pz_registration_terminates") + "\"");
  CAPTURE(r.output);
  CHECK(r.status == 2);
  // Named by the plugin; the exception's own text is not there: g++ 12 calls std::terminate()
  // straight from the noexcept function's landing pad, without catching the exception, so the
  // handler has no current exception to quote ("std::terminate was called while its
  // initialisers ran" stands in).
  CHECK(r.output.find("plugin '" + plugin("pz_registration_terminates") +
                      "': a block registration threw: ") != std::string::npos);
  CHECK(r.output.find("hint: fix the block's description()") != std::string::npos);
  CHECK(r.output.find("terminate called") == std::string::npos);  // not the default handler
}
