// observer.kalman: the steady-state filter's error decays at the rate its Riccati solution
// gives, continuous and discrete (scalar closed forms).
#include <doctest/doctest.h>

#include <cmath>

#include "support/recording_log_sink.hpp"
#include "support/run_scenario.hpp"

using piezosim::testing::RecordingLogSink;
using piezosim::testing::run_text;

namespace {
/// dx/dt = −a x + u, y = x from x(0) = 1, u held (so the discrete model is exact); the filter
/// starts at 0, so its innovation is the estimation error (noise-free data).
std::string scalar_scenario(const std::string& filter_extra, const std::string& log_period) {
  return R"(
[simulation]
t_end = 2.0
[solver]
method = "erk"
rtol = 1e-11
atol = 1e-14
[[block]]
name = "drive"
type = "trajectory.constant"
value = 0.3
[[block]]
name = "plant"
type = "plant.state_space"
A = [[-2.0]]
B = [[1.0]]
C = [[1.0]]
x0 = [1.0]
[[block]]
name = "kf"
type = "observer.kalman"
model = "plant"
Q = [[3.0]]
R = [[0.5]]
)" + filter_extra +
         R"(
[connections]
plant.u = "drive.y"
kf.u = "drive.y"
kf.y = "plant.y"
[log]
signals = ["plant.y", "kf.x_hat", "kf.innovation"]
period = )" +
         log_period + "\n";
}
}  // namespace

TEST_CASE("kalman: continuous, the innovation decays as e^{−√(a² + q/r) t}") {
  RecordingLogSink log;
  auto run = run_text(scalar_scenario("", "0.05"), &log);
  REQUIRE(run->result.status == piezosim::RunResult::Status::kCompleted);
  const auto& nu = log.signal("kf", "innovation");
  const auto& t = log.axis_of(nu).times;
  const double rate = std::sqrt(4.0 + 3.0 / 0.5);
  for (std::size_t k = 0; k < t.size(); ++k) {
    CHECK(nu.values[k] == doctest::Approx(std::exp(-rate * t[k])).epsilon(1e-6).scale(1e-9));
  }
}

TEST_CASE("kalman: discrete, the prior error shrinks by Φ(1 − K) per period") {
  // Φ = e^{−aT}, Qd = q(1 − e^{−2aT})/(2a) (Van Loan), P from the scalar Riccati equation
  // P² + (r(1 − Φ²) − Qd)P − Qd·r = 0, K = P/(P + r); the innovation at hit k is the prior
  // error e_k and e_{k+1} = Φ(1 − K)e_k.
  const double a = 2.0, q = 3.0, r = 0.5, period = 0.1;
  const double phi = std::exp(-a * period);
  const double qd = q * (1 - std::exp(-2 * a * period)) / (2 * a);
  const double bq = r * (1 - phi * phi) - qd;
  const double p = 0.5 * (-bq + std::sqrt(bq * bq + 4 * qd * r));
  const double k_gain = p / (p + r);
  RecordingLogSink log;
  auto run = run_text(scalar_scenario("period = 0.1", "0.1"), &log);
  REQUIRE(run->result.status == piezosim::RunResult::Status::kCompleted);
  const auto& nu = log.signal("kf", "innovation");
  const auto& xh = log.signal("kf", "x_hat");
  const auto& y = log.signal("plant", "y");
  REQUIRE(nu.values.size() > 10);
  CHECK(nu.values[0] == doctest::Approx(1.0));  // e_0 = x(0) − 0
  for (std::size_t k = 0; k + 1 < 10; ++k) {
    CHECK(nu.values[k + 1] == doctest::Approx(phi * (1 - k_gain) * nu.values[k]).epsilon(1e-7));
    // The corrected estimate's error is (1 − K) e_k.
    CHECK(y.values[k] - xh.values[k] == doctest::Approx((1 - k_gain) * nu.values[k]).epsilon(1e-7));
  }
}
