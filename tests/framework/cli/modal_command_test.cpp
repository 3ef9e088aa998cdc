// `piezosim modal` (framework/cli/modal_command.cpp) and its file (output/modes_file.cpp).
#include <doctest/doctest.h>

#include <hdf5.h>
#include <hdf5_hl.h>

#include <array>
#include <cmath>
#include <regex>
#include <string>

#include "support/cli.hpp"
#include "support/h5_read.hpp"

using namespace piezosim::testing;

namespace {
// Every "mode N   f = F Hz" line of the output, in order.
std::vector<double> printed_frequencies(const std::string& out) {
  std::vector<double> f;
  const std::regex line(R"(mode \d+\s+f = ([0-9.eE+-]+) Hz)");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), line); it != std::sregex_iterator();
       ++it) {
    f.push_back(std::stod((*it)[1]));
  }
  return f;
}
}  // namespace

TEST_CASE("cli modal: Table 5.1 printed and written to /modes/<block>/") {
  TempDir dir;
  const std::string out = dir.file("modes.h5");
  const CliResult r = run_cli("modal \"" + source_path("scenarios/ch5_rod_modes.toml") +
                              "\" -o \"" + out + "\" --points 51");
  REQUIRE(r.status == 0);
  // Table 5.1 (kHz, f = ω/2π), C4 f1 = 1.3995 (ERRATA 10).
  const std::array<double, 16> table = {20.25, 40.5,  60.76, 81.0,  10.21,  30.62, 51.03, 71.44,
                                        7.31,  24.09, 43.04, 62.79, 1.3995, 20.5,  40.87, 61.27};
  const std::vector<double> printed = printed_frequencies(r.output);
  REQUIRE(printed.size() == 16);
  for (std::size_t i = 0; i < 16; ++i) {
    CHECK(printed[i] / 1e3 == doctest::Approx(table[i]).epsilon(1e-3));
  }
  const Dataset2 f = read_dataset(out, "/modes/c3/frequencies");
  REQUIRE(f.ok);
  CHECK(f.rows == 4);
  CHECK(f.data[0] == doctest::Approx(7311.7).epsilon(1e-4));
  const Dataset2 x = read_dataset(out, "/modes/c3/x");
  const Dataset2 shapes = read_dataset(out, "/modes/c3/shapes");
  REQUIRE(x.ok);
  REQUIRE(shapes.ok);
  CHECK(x.rows == 51);
  CHECK(shapes.rows == 4);
  CHECK(shapes.cols == 51);
  CHECK(x.data.front() == 0.0);
  CHECK(x.data.back() == doctest::Approx(0.1));
  // φ_r(L) of C3 (VALUES.md) in the last column; the fixed end is a node.
  const std::array<double, 4> tip = {5.067837, -3.298623, 2.132826, -1.525118};
  for (std::size_t m = 0; m < 4; ++m) {
    CHECK(shapes.data[m * 51 + 50] == doctest::Approx(tip[m]).epsilon(1e-6));
    CHECK(shapes.data[m * 51] == 0.0);
  }
  // x is a dimension scale attached to dimension 1 of shapes.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t xs = H5Dopen2(file, "/modes/c3/x", H5P_DEFAULT);
  const hid_t sh = H5Dopen2(file, "/modes/c3/shapes", H5P_DEFAULT);
  CHECK(H5DSis_scale(xs) > 0);
  CHECK(H5DSis_attached(sh, xs, 1) > 0);
  H5Dclose(sh);
  H5Dclose(xs);
  H5Fclose(file);
}

TEST_CASE("cli modal: Fig. 5.2's trends through --set: f rises with k (m = 0), falls with m") {
  const std::string file = "\"" + source_path("scenarios/ch5_rod_modes.toml") + "\"";
  double previous_k = 0.0;
  for (const char* k : {"0", "1e7", "1e8", "1e9", "1e11"}) {
    const CliResult r = run_cli("modal " + file + " --set c2.tip_stiffness=" + k);
    REQUIRE(r.status == 0);
    const double f1 = printed_frequencies(r.output)[4];
    CHECK(f1 > previous_k);
    previous_k = f1;
  }
  // k → ∞ approaches the fixed–fixed rod: f1 → c/(2L) = 20.41 kHz.
  CHECK(previous_k == doctest::Approx(20412.4).epsilon(2e-3));
  double previous_m = 1e300;
  for (const char* m : {"0", "0.05", "0.5", "5"}) {
    const CliResult r = run_cli("modal " + file + " --set c4.tip_mass=" + m);
    REQUIRE(r.status == 0);
    const double f2 = printed_frequencies(r.output)[13];
    CHECK(f2 < previous_m);
    previous_m = f2;
  }
  // A heavy mass: the second mode approaches the first of the fixed–fixed rod.
  CHECK(previous_m == doctest::Approx(20412.4).epsilon(1e-2));
}

TEST_CASE("cli modal: user errors exit with status 2") {
  TempDir dir;
  CHECK(run_cli("modal").status == 2);
  CHECK(
      run_cli("modal \"" + source_path("scenarios/ch5_rod_modes.toml") + "\" --points 1").status ==
      2);
  const CliResult none = run_cli("modal \"" + source_path("scenarios/quickstart.toml") + "\"");
  CHECK(none.status == 2);
  CHECK(none.output.find("no plant.rod or plant.stepped_beam") != std::string::npos);
  const CliResult bad =
      run_cli("modal \"" + source_path("scenarios/ch5_rod_modes.toml") + "\" --set c3.modes=0");
  CHECK(bad.status == 2);
  const CliResult unwritable = run_cli("modal \"" + source_path("scenarios/ch5_rod_modes.toml") +
                                       "\" -o \"" + dir.file("missing/dir/m.h5") + "\"");
  CHECK(unwritable.status == 2);
}
