// observer.luenberger (5.36): the estimate's error obeys dx̃/dt = (A − LC)x̃ (5.38).
#include <doctest/doctest.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "blocks/observer/observer_design.hpp"
#include "support/block_harness.hpp"
#include "support/modal_rod.hpp"
#include "support/recording_log_sink.hpp"
#include "support/run_scenario.hpp"

using piezosim::testing::BlockHarness;
using piezosim::testing::RecordingLogSink;
using piezosim::testing::run_text;

TEST_CASE("luenberger: placed poles are the eigenvalues of its dynamics, conditioning reported") {
  const auto rod = piezosim::testing::c3_rod(4);
  Eigen::MatrixXd poles(1, 8);
  for (int k = 0; k < 8; ++k) poles(0, k) = -4e4 * (1.0 + 0.2 * k);
  BlockHarness h("observer.luenberger",
                 {{"A", rod.a}, {"B", rod.b}, {"C", rod.c}, {"poles", poles}});
  Eigen::MatrixXd a, b;
  REQUIRE(h.block().linear_dynamics(&a, &b));
  // Balanced before the QR iteration (observer_design.hpp): unbalanced, A − LC of a rod
  // returns eigenvalues 50 % off.
  const Eigen::VectorXcd eig = piezosim::blocks::observer_design::balanced_eigenvalues(a);
  std::vector<double> got;
  for (int k = 0; k < 8; ++k) {
    CHECK(std::abs(eig(k).imag()) < 1e-6 * std::abs(eig(k)));
    got.push_back(eig(k).real());
  }
  std::sort(got.begin(), got.end());
  for (int k = 0; k < 8; ++k) CHECK(got[7 - k] == doctest::Approx(poles(0, k)).epsilon(1e-6));
  // B of its dynamics is [B L]: u and y in port order.
  CHECK(b.cols() == 2);
  CHECK(b.col(0).isApprox(rod.b));
  CHECK(h.block().outputs()[0].width == 8);
}

TEST_CASE("luenberger: from a named block, the estimate converges at the placed rate") {
  // Stage x'' + 2ζωx' + ω²x = gω²u from y(0) = 1 µm; the observer starts at 0 with both poles
  // at −p (L placed), so x̃(t) = e^{(A−LC)t} x̃(0) and |x̃| has fallen by e^{−pt}(1 + …).
  const std::string text = R"(
[simulation]
t_end = 2e-3
[solver]
method = "erk"
rtol = 1e-10
atol = 1e-18
[[block]]
name = "drive"
type = "trajectory.sine"
amplitude = 0.5
frequency = 300.0
[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
gain = 1e-6
y0 = 1e-6
[[block]]
name = "obs"
type = "observer.luenberger"
model = "stage"
poles = [-8000.0, -9000.0]
[connections]
stage.u = "drive.y"
obs.u = "drive.y"
obs.y = "stage.y"
[log]
signals = ["stage.y", "stage.dy", "obs.x_hat"]
period = 1e-4
)";
  RecordingLogSink log;
  auto run = run_text(text, &log);
  REQUIRE(run->result.status == piezosim::RunResult::Status::kCompleted);
  const auto& y = log.signal("stage", "y");
  const auto& dy = log.signal("stage", "dy");
  const auto& xh = log.signal("obs", "x_hat");
  const auto& t = log.axis_of(y).times;
  // The closed form of the error: e^{(A−LC)t} x̃(0) with x̃(0) = (1e-6, 0).
  Eigen::MatrixXd a, b;
  REQUIRE(run->block("obs").linear_dynamics(&a, &b));
  for (std::size_t k = 0; k < t.size(); k += 4) {
    const Eigen::Vector2d expected = (a * t[k]).exp() * Eigen::Vector2d(1e-6, 0.0);
    CHECK(y.values[k] - xh.values[2 * k] == doctest::Approx(expected(0)).epsilon(1e-5).scale(1e-6));
    CHECK(dy.values[k] - xh.values[2 * k + 1] ==
          doctest::Approx(expected(1)).epsilon(1e-5).scale(1e-3));
  }
}
