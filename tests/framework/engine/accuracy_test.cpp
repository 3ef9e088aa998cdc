// The engine against closed forms: a step response with every solver, a stiff system with the
// implicit one, and a sampled-data loop against its exact discrete-time recursion.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "support/probe_block.hpp"
#include "support/run_scenario.hpp"

namespace {

using namespace piezosim;

testing::Probe& probe(testing::ScenarioRun& run, const char* name) {
  return dynamic_cast<testing::Probe&>(run.block(name));
}

}  // namespace

TEST_CASE("plant.second_order step response matches the closed form to 1e-7 (erk, ark, rk4)") {
  const double wn = 2700.0, zeta = 0.3, gain = 2.0, amplitude = 1.5, t0 = 1e-3;
  for (const char* solver :
       {"method = \"erk\"\nrtol = 1e-10\natol = 1e-13",
        "method = \"ark\"\nrtol = 1e-10\natol = 1e-13", "method = \"rk4\"\nmax_step = 2e-6"}) {
    CAPTURE(solver);
    const std::string text = std::string(R"(
[simulation]
t_end = 0.01
[solver]
)") + solver + R"(
[[block]]
name = "u"
type = "trajectory.step"
time = 1e-3
initial = 0.0
final = 1.5
[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
gain = 2.0
[[block]]
name = "p"
type = "testing.probe"
[connections]
stage.u = "u.y"
p.u = "stage.y"
)";
    auto run = testing::run_text(text);
    REQUIRE(run->result.status == RunResult::Status::kCompleted);
    const auto& pr = probe(*run, "p");
    REQUIRE(pr.times.size() > 50);
    const double wd = wn * std::sqrt(1 - zeta * zeta);
    double worst = 0.0;
    for (std::size_t k = 0; k < pr.times.size(); ++k) {
      const double tau = pr.times[k] - t0;
      const double exact =
          tau <= 0 ? 0.0
                   : gain * amplitude *
                         (1 - std::exp(-zeta * wn * tau) *
                                  (std::cos(wd * tau) +
                                   zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * tau)));
      worst = std::max(worst, std::abs(pr.values[k][0] - exact) / (gain * amplitude));
    }
    CAPTURE(worst);
    CHECK(worst < 1e-7);
    CHECK(pr.times.back() == 0.01);
  }
}

TEST_CASE("stiff plant.state_space (eigenvalues -1 and -1e6) with ark matches expm") {
  const std::string text = R"(
[simulation]
t_end = 2.0
[solver]
method = "ark"
rtol = 1e-9
atol = 1e-12
exact_linear = false
[[block]]
name = "one"
type = "trajectory.constant"
value = 1.0
[[block]]
name = "plant"
type = "plant.state_space"
A = [[-1.0, -999999.0], [0.0, -1000000.0]]
B = [[0.0], [1.0]]
C = [[1.0, 0.0], [0.0, 1.0]]
x0 = [1.0, 1.0]
[[block]]
name = "p"
type = "testing.probe"
[connections]
plant.u = "one.y"
p.u = "plant.y"
[log]
period = 0.25
)";
  auto run = testing::run_text(text);
  REQUIRE(run->result.status == RunResult::Status::kCompleted);
  Eigen::Matrix2d A;
  A << -1.0, -999999.0, 0.0, -1e6;
  const Eigen::Vector2d B(0.0, 1.0), x0(1.0, 1.0);
  const auto& pr = probe(*run, "p");
  int checked = 0;
  for (std::size_t k = 0; k < pr.times.size(); ++k) {
    const double t = pr.times[k];
    if (t < 0.25 || std::fmod(t, 0.25) != 0.0) continue;
    const Eigen::Matrix2d E = (A * t).exp();
    const Eigen::Vector2d x = E * x0 + A.inverse() * (E - Eigen::Matrix2d::Identity()) * B;
    CHECK(std::abs(pr.values[k][0] - x(0)) < 1e-7 * std::max(1.0, std::abs(x(0))));
    CHECK(std::abs(pr.values[k][1] - x(1)) < 1e-7);
    ++checked;
  }
  CHECK(checked == 8);
  // An explicit method would need ~1e6 steps for stability; the implicit one needs few.
  CHECK(run->result.stats.solver.steps < 5000);
}

TEST_CASE("sampled-data loop: state_space + sample_hold + gain equals the exact recursion") {
  for (const char* exact : {"true", "false"}) {
    CAPTURE(exact);
    const double T = 1e-3, K = 0.8;
    const std::string text = std::string(R"(
[simulation]
t_end = 0.2
[solver]
method = "erk"
rtol = 1e-12
atol = 1e-15
exact_linear = )") + exact + R"(
[[block]]
name = "plant"
type = "plant.state_space"
A = [[0.0, 1.0], [-400.0, -4.0]]
B = [[0.0], [400.0]]
C = [[1.0, 0.0]]
x0 = [1.0, 0.0]
[[block]]
name = "adc"
type = "daq.sample_hold"
period = 1e-3
[[block]]
name = "k"
type = "math.gain"
gain = -0.8
[[block]]
name = "p"
type = "testing.probe"
[connections]
adc.u = "plant.y"
k.u = "adc.y"
plant.u = "k.y"
p.u = "adc.y"
)";
    auto run = testing::run_text(text);
    REQUIRE(run->result.status == RunResult::Status::kCompleted);
    Eigen::Matrix2d A;
    A << 0.0, 1.0, -400.0, -4.0;
    const Eigen::Vector2d B(0.0, 400.0);
    // Zero-order-hold discretisation: [Φ Γ; 0 1] = exp([A B; 0 0]·T).
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    M.topLeftCorner<2, 2>() = A;
    M.topRightCorner<2, 1>() = B;
    const Eigen::Matrix3d E = (M * T).exp();
    const Eigen::Matrix2d Phi = E.topLeftCorner<2, 2>();
    const Eigen::Vector2d Gamma = E.topRightCorner<2, 1>();
    Eigen::Vector2d x(1.0, 0.0);
    const auto& pr = probe(*run, "p");
    REQUIRE(pr.times.size() == 201);
    double worst = 0.0;
    for (std::size_t k = 0; k < pr.times.size(); ++k) {
      CHECK(pr.times[k] == static_cast<double>(k) / 1000.0);
      worst = std::max(worst, std::abs(pr.values[k][0] - x(0)));
      const double u = -K * x(0);
      x = Phi * x + Gamma * u;
    }
    CAPTURE(worst);
    CHECK(worst < 1e-9);
    // Exact discretisation replaces the solver entirely here; without it the solver runs.
    CHECK((run->result.stats.solver.steps == 0) == (std::string(exact) == "true"));
  }
}
