#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "support/block_harness.hpp"
#include "support/recording_log_sink.hpp"
#include "support/run_scenario.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using piezosim::testing::RecordingLogSink;
using V = std::vector<double>;

// A [x, y] parameter as the loader gives it: a one-row matrix.
Eigen::MatrixXd row(const V& v) {
  Eigen::MatrixXd m(1, static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) m(0, static_cast<Eigen::Index>(i)) = v[i];
  return m;
}

// Step response of q̈ + 2ζω q̇ + ω² q = ω² K (ζ < 1) from rest.
double step_response(double k, double wn, double zeta, double t) {
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return k *
         (1.0 - std::exp(-zeta * wn * t) *
                    (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t)));
}

// A constant drive on x (and `uy` on y); x and y logged every 0.1 ms over 20 ms.
std::string stage_run(const std::string& stage, double ux, double uy) {
  return "[simulation]\nt_end = 0.02\n\n"
         "[[block]]\nname = \"ux\"\ntype = \"trajectory.constant\"\nvalue = " +
         std::to_string(ux) +
         "\n\n[[block]]\nname = \"uy\"\ntype = \"trajectory.constant\"\nvalue = " +
         std::to_string(uy) +
         "\n\n[[block]]\nname = \"zero\"\ntype = \"trajectory.constant\"\nvalue = 0.0\n\n"
         "[[block]]\nname = \"stage\"\ntype = \"plant.xy_stage\"\n" +
         stage +
         "\n\n[connections]\nstage.ux = \"ux.y\"\nstage.uy = \"uy.y\"\n"
         "stage.wx = \"zero.y\"\nstage.wy = \"zero.y\"\n\n"
         "[log]\nsignals = [\"stage.x\", \"stage.y\"]\nperiod = 1e-4\n";
}
}  // namespace

TEST_CASE("plant.xy_stage: linear_dynamics is the derivative it integrates (Eq. 3.9)") {
  BlockHarness h("plant.xy_stage", {{"wn", row({2700.0, 3100.0})},
                                    {"zeta", row({0.3, 0.5})},
                                    {"gain", row({1e-6, 1.2e-6})},
                                    {"coupling", V{0.003, -0.002}}});
  h.state() = {1e-6, 2e-3, -3e-6, 4e-3};
  h.set_input("ux", 10.0);
  h.set_input("uy", -5.0);
  h.set_input("wx", 2e-7);
  h.set_input("wy", -1e-7);
  const V d = h.derivatives(0.0);
  Eigen::MatrixXd a, b;
  REQUIRE(h.block().linear_dynamics(&a, &b));
  const Eigen::Vector4d q(1e-6, 2e-3, -3e-6, 4e-3), u(10.0, -5.0, 2e-7, -1e-7);
  const Eigen::Vector4d expected = a * q + b * u;
  for (int i = 0; i < 4; ++i) {
    CAPTURE(i);
    CHECK(d[static_cast<std::size_t>(i)] == doctest::Approx(expected(i)).epsilon(1e-14));
  }
  // ẍ by hand: ωx²(ax ux + b_yx y + wx − x) − 2ζx ωx ẋ.
  CHECK(d[1] == doctest::Approx(2700.0 * 2700.0 * (1e-5 + 0.003 * -3e-6 + 2e-7 - 1e-6) -
                                2 * 0.3 * 2700.0 * 2e-3)
                    .epsilon(1e-14));
  CHECK(d[3] == doctest::Approx(3100.0 * 3100.0 * (-6e-6 - 0.002 * 1e-6 - 1e-7 + 3e-6) -
                                2 * 0.5 * 3100.0 * 4e-3)
                    .epsilon(1e-14));
}

TEST_CASE("plant.xy_stage: a decoupled axis follows the closed-form step response") {
  RecordingLogSink sink;
  piezosim::testing::run_text(
      stage_run("wn = 2700.0\nzeta = 0.3\ngain = 1e-6\ny0 = 2e-6", 10.0, 0.0), &sink);
  const auto& x = sink.signal("stage", "x");
  const auto& y = sink.signal("stage", "y");
  const auto& t = sink.axis_of(x).times;
  REQUIRE(t.size() > 100);
  double worst = 0.0, worst_y = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    worst = std::max(worst, std::abs(x.values[k] - step_response(1e-5, 2700.0, 0.3, t[k])));
    // y starts at y0 = 2 µm and decays with no drive: the step response of −2 µm, shifted.
    worst_y =
        std::max(worst_y, std::abs(y.values[k] - (2e-6 - step_response(2e-6, 2700.0, 0.3, t[k]))));
  }
  CHECK(worst < 1e-9 * 1e-5);
  CHECK(worst_y < 1e-9 * 2e-6);
}

TEST_CASE("plant.xy_stage: symmetric coupling splits into the modes x ± y (closed form)") {
  // Identical axes, b_yx = b_xy = b: p = x + y and q = x − y obey
  //   p̈ + 2ζω ṗ + ω²(1 − b) p = ω² a (ux + uy),  q̈ + 2ζω q̇ + ω²(1 + b) q = ω² a (ux − uy),
  // second-order steps with ω' = ω√(1 ∓ b), ζ' = ζ/√(1 ∓ b), K = a(ux ± uy)/(1 ∓ b).
  const double wn = 2700.0, zeta = 0.3, a = 1e-6, b = 0.3, ux = 10.0, uy = 4.0;
  RecordingLogSink sink;
  piezosim::testing::run_text(
      stage_run("wn = 2700.0\nzeta = 0.3\ngain = 1e-6\ncoupling = [0.3, 0.3]", ux, uy), &sink);
  const auto& x = sink.signal("stage", "x");
  const auto& y = sink.signal("stage", "y");
  const auto& t = sink.axis_of(x).times;
  double worst = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double p = step_response(a * (ux + uy) / (1 - b), wn * std::sqrt(1 - b),
                                   zeta / std::sqrt(1 - b), t[k]);
    const double q = step_response(a * (ux - uy) / (1 + b), wn * std::sqrt(1 + b),
                                   zeta / std::sqrt(1 + b), t[k]);
    worst =
        std::max({worst, std::abs(x.values[k] - (p + q) / 2), std::abs(y.values[k] - (p - q) / 2)});
  }
  CHECK(worst < 1e-9 * 1e-5);
  // And the static coupling: x = (a ux + b a uy)/(1 − b²) once settled.
  CHECK(x.values.back() == doctest::Approx(a * (ux + b * uy) / (1 - b * b)).epsilon(1e-6));
}

TEST_CASE("plant.xy_stage: parameters per axis or shared, and their errors") {
  BlockHarness shared("plant.xy_stage", {});
  Eigen::MatrixXd a, b;
  REQUIRE(shared.block().linear_dynamics(&a, &b));
  // Defaults: Table 3.3's stage, ωn = 2700 rad/s, ζ = 3, a = 1e-6 m/V, both axes, uncoupled.
  CHECK(a(1, 0) == -2700.0 * 2700.0);
  CHECK(a(3, 3) == -2.0 * 3.0 * 2700.0);
  CHECK(b(1, 0) == 2700.0 * 2700.0 * 1e-6);
  CHECK(a(1, 2) == 0.0);
  CHECK(a(3, 0) == 0.0);
  CHECK(parameter_error("plant.xy_stage", {{"wn", row({1.0, 2.0, 3.0})}}).parameter() == "wn");
}
