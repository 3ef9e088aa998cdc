// Logging by dense output (issue #5): log times between hits and events are read from the
// solver's interpolant instead of being solver stops; `dense_output = false` restores the stops.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "output/hdf5_log.hpp"
#include "support/cli.hpp"
#include "support/h5_read.hpp"
#include "support/run_scenario.hpp"

using namespace piezosim;

namespace {

constexpr double kWn = 2700.0, kZeta = 0.3, kF = 100.0;

/// A sine force on a second-order stage, integrated by the solver (exact_linear = false: it
/// would otherwise be advanced exactly together with the sine's generator state).
std::string forced_stage(const std::string& solver, const std::string& method = "erk") {
  return R"(
[simulation]
t_end = 0.01
[solver]
method = ")" +
         method + R"("
rtol = 1e-9
atol = 1e-13
exact_linear = false
)" + solver +
         R"(
[[block]]
name = "force"
type = "trajectory.sine"
amplitude = 1.0
frequency = 100.0
[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
[connections]
stage.u = "force.y"
[log]
signals = ["stage.y"]
period = 1e-5
)";
}

/// y(t) of forced_stage from the exponential of the stage and the sine generator together:
/// z = [x, v, sin ωt, cos ωt], z(0) = [0, 0, 0, 1].
double exact_forced_y(double t) {
  const double w = 2 * M_PI * kF;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = 1;
  m(1, 0) = -kWn * kWn;
  m(1, 1) = -2 * kZeta * kWn;
  m(1, 2) = kWn * kWn;
  m(2, 3) = w;
  m(3, 2) = -w;
  const Eigen::Vector4d z0(0, 0, 0, 1);
  return (Eigen::Matrix4d(m * t).exp() * z0)(0);
}

struct Logged {
  testing::Dataset2 t;
  testing::Dataset2 y;
  RunStatistics stats;
};

Logged run_logged(const std::string& text, const testing::TempDir& dir, const std::string& name,
                  const std::string& signal) {
  const std::string out = dir.file(name);
  Logged r;
  {
    Hdf5Log log(out, text);
    auto run = testing::run_text(text, &log);
    CAPTURE(run->result.message);
    REQUIRE(run->result.status == RunResult::Status::kCompleted);
    r.stats = run->result.stats;
    log.close({}, {});
  }
  r.t = testing::read_dataset(out, "/time/log");
  r.y = testing::read_dataset(out, signal);
  REQUIRE(r.t.ok);
  REQUIRE(r.y.ok);
  return r;
}

}  // namespace

TEST_CASE("dense output: rows between instants match the exact solution, in fewer steps") {
  for (const std::string method : {"erk", "ark"}) {
    CAPTURE(method);
    testing::TempDir dir;
    const Logged dense = run_logged(forced_stage("", method), dir, "dense.h5", "/signals/stage/y");
    const Logged stops = run_logged(forced_stage("dense_output = false", method), dir, "stops.h5",
                                    "/signals/stage/y");
    REQUIRE(dense.t.rows == 1001);
    REQUIRE(stops.t.rows == 1001);
    // The rows are at the same (exact tick) times either way.
    for (hsize_t k = 0; k < dense.t.rows; ++k) CHECK(dense.t.data[k] == stops.t.data[k]);
    // Every row but those at the instants t = 0 and t_end comes from the interpolant.
    CHECK(dense.stats.dense_rows == 999);
    CHECK(stops.stats.dense_rows == 0);
    double peak = 0, err_dense = 0, err_stops = 0;
    for (hsize_t k = 0; k < dense.t.rows; ++k) {
      const double exact = exact_forced_y(dense.t.data[k]);
      peak = std::max(peak, std::abs(exact));
      err_dense = std::max(err_dense, std::abs(dense.y.data[k] - exact));
      err_stops = std::max(err_stops, std::abs(stops.y.data[k] - exact));
    }
    CAPTURE(err_dense / peak);
    CAPTURE(err_stops / peak);
    CHECK(err_dense / peak < 1e-6);
    CHECK(err_stops / peak < 1e-6);
    // Stopping at every log time costs at least a step per row; the interpolant does not.
    // (ERK's steps here are bounded by the stops, ARK's implicit ones mostly by accuracy.)
    CHECK(stops.stats.solver.steps >= 1000);
    CHECK(dense.stats.solver.steps < stops.stats.solver.steps / (method == "erk" ? 2 : 1));
  }
}

TEST_CASE("dense output: a linear block advanced exactly is advanced to each log time") {
  // 'held' sees a 1 kHz sample-and-hold: exact discretisation; 'stage' the force through a gain
  // (continuous, not a linear generator): integrated. Rows every 0.01 ms fall between the hits.
  const auto scenario = [](const std::string& dense) {
    return R"(
[simulation]
t_end = 0.01
[solver]
method = "erk"
rtol = 1e-9
atol = 1e-13
)" + dense +
           R"(
[[block]]
name = "force"
type = "trajectory.sine"
amplitude = 1.0
frequency = 100.0
[[block]]
name = "g"
type = "math.gain"
gain = 1.0
[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
[[block]]
name = "adc"
type = "daq.sample_hold"
period = 1e-3
[[block]]
name = "held"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
[connections]
g.u = "force.y"
stage.u = "g.y"
adc.u = "force.y"
held.u = "adc.y"
[log]
signals = ["stage.y", "held.y"]
period = 1e-5
)";
  };
  testing::TempDir dir;
  {
    auto run = testing::run_text(scenario(""));
    REQUIRE(run->result.status == RunResult::Status::kCompleted);
    const auto exact = run->simulator->exact_block_names();
    REQUIRE(exact.size() == 1);
    CHECK(exact[0] == "held");
  }
  const Logged dense = run_logged(scenario(""), dir, "dense.h5", "/signals/held/y");
  const Logged stops =
      run_logged(scenario("dense_output = false\n"), dir, "stops.h5", "/signals/held/y");
  REQUIRE(dense.y.rows == stops.y.rows);
  CHECK(dense.stats.dense_rows > 900);
  // Both are exact discretisations, over different interval splits: equal to round-off of
  // the matrix exponentials.
  double peak = 0, diff = 0;
  for (hsize_t k = 0; k < dense.y.rows; ++k) {
    peak = std::max(peak, std::abs(stops.y.data[k]));
    diff = std::max(diff, std::abs(dense.y.data[k] - stops.y.data[k]));
  }
  CAPTURE(diff / peak);
  CHECK(peak > 0.1);
  CHECK(diff / peak < 1e-9);  // a stale (unadvanced) value would be off by O(1)
}

TEST_CASE("dense output: rows across zero crossings follow the bounces") {
  // testing.bouncing_ball (tests/framework/engine/zero_crossing_test.cpp): h = 1 m, g = 9.81, e =
  // 0.8.
  const std::string text = R"(
[simulation]
t_end = 1.5
[solver]
method = "erk"
rtol = 1e-10
atol = 1e-12
[[block]]
name = "ball"
type = "testing.bouncing_ball"
height = 1.0
[log]
period = 1e-3
)";
  testing::TempDir dir;
  const Logged r = run_logged(text, dir, "ball.h5", "/signals/ball/x");
  REQUIRE(r.t.rows == 1501);
  CHECK(r.stats.dense_rows == 1499);
  // Two impacts (0.4515 s, 1.1740 s). Integrated exactly (a parabola), the steps would grow
  // past a whole flight and hide the second one: the engine bounds them to t_end/50.
  CHECK(r.stats.zero_crossings == 2);
  // The analytic height: free fall from 1 m, then parabolas between impacts.
  const double g = 9.81, e = 0.8;
  const auto height = [&](double t) {
    double t0 = 0, x0 = 1.0, v0 = 0.0;
    double impact = std::sqrt(2 * x0 / g);
    double v = -std::sqrt(2 * g * x0);
    while (t > impact) {
      t0 = impact;
      x0 = 0.0;
      v0 = -e * v;
      v = -v0;
      impact = t0 + 2 * v0 / g;
    }
    const double s = t - t0;
    return x0 + v0 * s - 0.5 * g * s * s;
  };
  double worst = 0;
  for (hsize_t k = 0; k < r.t.rows; ++k) {
    worst = std::max(worst, std::abs(r.y.data[k] - height(r.t.data[k])));
  }
  CAPTURE(worst);
  CHECK(worst < 1e-8);
}

TEST_CASE("dense output: fixed-step rk4 keeps a stop at every log time") {
  testing::TempDir dir;
  const Logged r =
      run_logged(forced_stage("max_step = 1e-6", "rk4"), dir, "rk4.h5", "/signals/stage/y");
  CHECK(r.stats.dense_rows == 0);
  CHECK(r.t.rows == 1001);
}
