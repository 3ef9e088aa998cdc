// Blocks of one's own: install the project to a temporary prefix, build the tutorial's plugin
// out of tree against it, run the tutorial's scenario (docs/custom-blocks.md cannot go stale).
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "support/cli.hpp"
#include "support/h5_read.hpp"

using namespace piezosim::testing;
namespace fs = std::filesystem;

namespace {

int shell(const std::string& cmd, std::string* output = nullptr) {
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  const int raw = pclose(pipe);
  if (output != nullptr) *output = out;
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

}  // namespace

TEST_CASE("plugin: the custom-block tutorial builds out of tree and runs") {
  TempDir dir;
  const std::string prefix = dir.file("prefix");
  std::string log;
  REQUIRE_MESSAGE(
      shell("cmake --install \"" + build_paths().binary_dir + "\" --prefix \"" + prefix + "\"",
            &log) == 0,
      log);
  const std::string piezosim = prefix + "/bin/piezosim";
  REQUIRE(fs::exists(piezosim));

  const std::string example = dir.file("custom_block");
  fs::copy(source_path("docs/examples/custom_block"), example, fs::copy_options::recursive);
  const std::string configure = "cmake -S \"" + example + "\" -B \"" + example +
                                "/build\" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=\"" +
                                prefix + "\"";
  REQUIRE_MESSAGE(shell(configure, &log) == 0, log);
  REQUIRE_MESSAGE(shell("cmake --build \"" + example + "/build\"", &log) == 0, log);
  const std::string plugin = example + "/build/libmy_blocks.so";
  REQUIRE(fs::exists(plugin));

  // Its blocks appear in `blocks` and `describe` like built-in ones.
  REQUIRE(shell("\"" + piezosim + "\" blocks --plugin \"" + plugin + "\"", &log) == 0);
  CHECK(log.find("custom.first_order_creep") != std::string::npos);
  REQUIRE(
      shell("\"" + piezosim + "\" describe custom.first_order_creep --plugin \"" + plugin + "\"",
            &log) == 0);
  CHECK(log.find("tau") != std::string::npos);

  // The scenario runs, and the creep follows its closed form.
  const std::string out = dir.file("creep.h5");
  REQUIRE_MESSAGE(
      shell("\"" + piezosim + "\" run \"" + example + "/scenario.toml\" -q -o \"" + out + "\"",
            &log) == 0,
      log);
  const auto y = read_dataset(out, "/signals/stack/y");
  const auto t = read_dataset(out, "/time/log");
  REQUIRE(y.ok);
  REQUIRE(y.rows == 501);
  double worst = 0.0;
  for (hsize_t k = 0; k < y.rows; ++k) {
    const double tau = t.data[k] - 0.1;
    const double exact = tau < 0 ? 0.0 : 1e-6 + 2e-7 * (1 - std::exp(-tau / 0.05));
    worst = std::max(worst, std::abs(y.data[k] - exact));
  }
  CHECK(worst < 1e-14);

  // A plugin built against another release is refused with a clear error.
  const std::string bad = dir.file("bad_version");
  fs::copy(source_path("tests/data/plugins/bad_version"), bad, fs::copy_options::recursive);
  REQUIRE(shell("cmake -S \"" + bad + "\" -B \"" + bad + "/build\" -DCMAKE_PREFIX_PATH=\"" +
                    prefix + "\" && cmake --build \"" + bad + "/build\"",
                &log) == 0);
  const int status =
      shell("\"" + piezosim + "\" blocks --plugin \"" + bad + "/build/libbad_version.so\"", &log);
  CHECK(status == 2);
  CHECK(log.find("built against piezosim 0.0.1") != std::string::npos);
}

TEST_CASE("plugin: a missing plugin is a user error naming the file and line") {
  TempDir dir;
  const std::string scen =
      dir.write("p.toml", "plugins = [\"nosuch/libx.so\"]\n[simulation]\nt_end = 1.0\n");
  const auto r = run_cli("run " + scen);
  CHECK(r.status == 2);
  CHECK(r.output.find("p.toml:1:12: error: plugin") != std::string::npos);
  CHECK(r.output.find("does not exist") != std::string::npos);
}
