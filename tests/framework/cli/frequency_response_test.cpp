// `piezosim frequency-response`: G(jω) = C(jωI − A)⁻¹B + D of a linear block, printed and
// written, against closed forms.
#include <doctest/doctest.h>
#include <hdf5.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>

#include "framework/diagram.hpp"
#include "framework/linear_model.hpp"
#include "support/cli.hpp"
#include "support/h5_read.hpp"
#include "support/modal_rod.hpp"

using piezosim::testing::CliResult;
using piezosim::testing::run_cli;
using piezosim::testing::TempDir;

namespace {

const char* kStage = R"(
[simulation]
t_end = 1e-3
[[block]]
name = "drive"
type = "trajectory.constant"
value = 0.0
[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
gain = 2e-6
[connections]
stage.u = "drive.y"
)";

/// Every value of a float64 dataset of any rank.
std::vector<double> read_all(const std::string& file, const std::string& path) {
  std::vector<double> v;
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return v;
  hid_t ds = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  if (ds >= 0) {
    hid_t sp = H5Dget_space(ds);
    v.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp)));
    H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(sp);
    H5Dclose(ds);
  }
  H5Fclose(f);
  return v;
}

std::complex<double> second_order(double f) {
  const double wn = 2700.0, zeta = 0.3, g = 2e-6;
  const double w = 2 * std::numbers::pi * f;
  return g * wn * wn / std::complex<double>(wn * wn - w * w, 2 * zeta * wn * w);
}

}  // namespace

TEST_CASE("frequency-response: a second-order block against its closed form (y and dy)") {
  TempDir dir;
  const std::string file = dir.write("stage.toml", kStage);
  const std::string out = dir.file("fr.h5");
  const CliResult r =
      run_cli("frequency-response " + file + " --block stage --at 10,429.7,1000,5000 -o " + out);
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(r.output.find("stage: u -> y") != std::string::npos);
  CHECK(r.output.find("stage: u -> dy") != std::string::npos);
  const auto freq = read_all(out, "/frequency_response/stage/frequency");
  const auto mag = read_all(out, "/frequency_response/stage/magnitude");
  const auto phase = read_all(out, "/frequency_response/stage/phase");
  REQUIRE(freq.size() == 4);
  REQUIRE(mag.size() == 4 * 2 * 1);  // frequency × output (y, dy) × input (u)
  for (std::size_t k = 0; k < 4; ++k) {
    const std::complex<double> gy = second_order(freq[k]);
    const std::complex<double> gdy = std::complex<double>(0, 2 * std::numbers::pi * freq[k]) * gy;
    CHECK(mag[2 * k] == doctest::Approx(std::abs(gy)).epsilon(1e-12));
    CHECK(mag[2 * k + 1] == doctest::Approx(std::abs(gdy)).epsilon(1e-12));
    // Unwrapped: the displacement's phase falls from 0 to −180°.
    CHECK(phase[2 * k] == doctest::Approx(std::arg(gy) * 180 / std::numbers::pi).epsilon(1e-10));
    CHECK(phase[2 * k] <= 0.0);
  }
  CHECK(piezosim::testing::read_string_attribute(out, "/frequency_response/stage", "outputs")
            .find('y') != std::string::npos);
}

TEST_CASE("frequency-response: a log sweep, and errors exit 2") {
  TempDir dir;
  const std::string file = dir.write("stage.toml", kStage);
  const CliResult sweep =
      run_cli("frequency-response " + file + " --block stage --from 1 --to 1e4 --points 5");
  REQUIRE(sweep.status == 0);
  // Five rows per channel: 1, 10, 100, 1000, 10000 Hz; the static gain is g at 1 Hz.
  std::istringstream lines(sweep.output);
  std::string line;
  std::getline(lines, line);  // header of u -> y
  std::getline(lines, line);
  double f = 0, m = 0;
  std::getline(lines, line);
  std::istringstream(line) >> f >> m;
  CHECK(f == doctest::Approx(1.0));
  CHECK(m == doctest::Approx(std::abs(second_order(1.0))).epsilon(1e-8));
  CHECK(run_cli("frequency-response " + file + " --block stag").status == 2);
  CHECK(run_cli("frequency-response " + file + " --block drive").status == 2);
  CHECK(run_cli("frequency-response " + file + " --block stage --from 10").status == 2);
  CHECK(run_cli("frequency-response " + file + " --block stage --at x").status == 2);
}

TEST_CASE("linear_model: C and D probed from a state_space block's outputs") {
  TempDir dir;
  const std::string text = R"(
[simulation]
t_end = 1e-3
[[block]]
name = "drive"
type = "trajectory.constant"
value = [0.0, 0.0]
[[block]]
name = "p"
type = "plant.state_space"
A = [[-1.0, 2.0], [0.0, -3.0]]
B = [[1.0, 0.0], [0.5, 1.0]]
C = [[1.0, 0.0], [2.0, -1.0], [0.0, 4.0]]
D = [[0.0, 0.0], [0.0, 7.0], [0.0, 0.0]]
[connections]
p.u = "drive.y"
)";
  const auto sc = piezosim::parse_scenario(text, "t.toml", {});
  auto d = piezosim::Diagram::build(sc);
  piezosim::Block& block = d->block(d->find("p"));
  const double* bound_out = block.outputs()[0].data;
  const double* bound_in = block.inputs()[0].data;
  const auto m = piezosim::linear_model(block);
  REQUIRE(m.has_value());
  CHECK(m->c.isApprox(Eigen::MatrixXd{{1.0, 0.0}, {2.0, -1.0}, {0.0, 4.0}}));
  CHECK(m->d.isApprox(Eigen::MatrixXd{{0.0, 0.0}, {0.0, 7.0}, {0.0, 0.0}}));
  // G(0) = −C A⁻¹ B + D.
  const Eigen::MatrixXd g0 = -m->c * m->a.inverse() * m->b + m->d;
  CHECK(m->transfer(0.0).real().isApprox(g0));
  // The probe leaves the block bound to the diagram's buffers.
  CHECK(block.outputs()[0].data == bound_out);
  CHECK(block.inputs()[0].data == bound_in);
}
