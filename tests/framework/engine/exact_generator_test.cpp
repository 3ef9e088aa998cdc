// Exact discretisation with a linear generator at the input (issue #5): a plant driven straight
// by trajectory.sine is advanced exactly, the sine's state [sin θ, cos θ, 1] joining the
// exponential, instead of being integrated.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>

#include "output/hdf5_log.hpp"
#include "support/cli.hpp"
#include "support/compare.hpp"
#include "support/h5_read.hpp"
#include "support/run_scenario.hpp"

using namespace piezosim;

namespace {

constexpr double kWn = 2700.0, kZeta = 0.3, kF = 100.0, kAmp = 2.0, kPhase = 0.4, kOffset = 0.5;

std::string scenario(const std::string& port, const std::string& solver) {
  return R"(
[simulation]
t_end = 0.02
[solver]
)" + solver +
         R"(
[[block]]
name = "force"
type = "trajectory.sine"
amplitude = 2.0
frequency = 100.0
phase = 0.4
offset = 0.5
[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
[connections]
stage.u = "force.)" +
         port + R"("
[log]
signals = ["stage.y"]
period = 1e-4
)";
}

struct Trace {
  std::vector<double> t, y;
  std::vector<std::string> exact_blocks;
  long steps = 0;
};

Trace run_trace(const std::string& text) {
  testing::TempDir dir;
  const std::string out = dir.file("run.h5");
  Trace tr;
  {
    Hdf5Log log(out, text);
    auto run = testing::run_text(text, &log);
    CAPTURE(run->result.message);
    REQUIRE(run->result.status == RunResult::Status::kCompleted);
    tr.exact_blocks = run->simulator->exact_block_names();
    tr.steps = run->result.stats.solver.steps;
    log.close({}, {});
  }
  tr.t = testing::read_dataset(out, "/time/log").data;
  tr.y = testing::read_dataset(out, "/signals/stage/y").data;
  return tr;
}

/// The stage's y at t in closed form, for the input u = P sin θ + Q cos θ + R (θ = ωt + φ)
/// from rest: the particular solution Re[G(iω)(Q − iP)e^{iθ}] + R, G(s) = ωn²/(s² + 2ζωn s +
/// ωn²), plus the damped homogeneous one that cancels it and its slope at t = 0.
double exact_y(double t, double p, double q, double r) {
  using C = std::complex<double>;
  const double w = 2 * M_PI * kF;
  const C g = kWn * kWn / C(kWn * kWn - w * w, 2 * kZeta * kWn * w);
  const C amp = g * C(q, -p);
  const auto particular = [&](double time) {
    return (amp * std::exp(C(0, w * time + kPhase))).real() + r;
  };
  const auto slope = [&](double time) {
    return (C(0, w) * amp * std::exp(C(0, w * time + kPhase))).real();
  };
  const double sigma = kZeta * kWn, wd = kWn * std::sqrt(1 - kZeta * kZeta);
  const double c1 = -particular(0), c2 = (-slope(0) + sigma * c1) / wd;
  return particular(t) + std::exp(-sigma * t) * (c1 * std::cos(wd * t) + c2 * std::sin(wd * t));
}

}  // namespace

TEST_CASE("exact generator: a plant fed by a sine is advanced exactly, for y, dy and ddy") {
  const double w = 2 * M_PI * kF;
  // The input each port gives, as (P, Q, R) of P sin θ + Q cos θ + R.
  const std::pair<const char*, Eigen::RowVector3d> ports[] = {
      {"y", Eigen::RowVector3d(kAmp, 0, kOffset)},
      {"dy", Eigen::RowVector3d(0, kAmp * w, 0)},
      {"ddy", Eigen::RowVector3d(-kAmp * w * w, 0, 0)},
  };
  for (const auto& [port, h] : ports) {
    const auto& port_of_case = port;  // clang 14 (asan preset) cannot capture a structured binding
    CAPTURE(port_of_case);
    const Trace tr = run_trace(scenario(port, "method = \"erk\""));
    REQUIRE(tr.exact_blocks.size() == 1);
    CHECK(tr.exact_blocks[0] == "stage");
    CHECK(tr.steps == 0);  // nothing left to integrate
    REQUIRE(tr.t.size() == 201);
    double peak = 0, err = 0;
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      const double exact = exact_y(tr.t[k], h(0), h(1), h(2));
      peak = std::max(peak, std::abs(exact));
      err = std::max(err, std::abs(tr.y[k] - exact));
    }
    CAPTURE(err / peak);
    CHECK(peak > 0.1);
    CHECK(err / peak < 1e-11);
  }
}

TEST_CASE("exact generator: agrees with the integrated plant to the solver tolerance") {
  const Trace a = run_trace(scenario("y", "method = \"erk\""));
  const Trace b = run_trace(scenario("y",
                                     "method = \"erk\"\nrtol = 1e-10\natol = 1e-12\n"
                                     "exact_linear = false"));
  CHECK(b.exact_blocks.empty());
  CHECK(b.steps > 0);
  REQUIRE(a.t.size() == b.t.size());
  double peak = 0, diff = 0;
  for (std::size_t k = 0; k < a.t.size(); ++k) {
    CHECK(a.t[k] == b.t[k]);
    peak = std::max(peak, std::abs(a.y[k]));
    diff = std::max(diff, std::abs(a.y[k] - b.y[k]));
  }
  CAPTURE(diff / peak);
  CHECK(diff / peak < 1e-7);
}

TEST_CASE("exact generator: through a gain the input is not a generator, and is integrated") {
  std::string text = scenario("y", "method = \"erk\"");
  text.replace(text.find("stage.u = \"force.y\""), 19, "g.u = \"force.y\"\nstage.u = \"g.y\"");
  text += "[[block]]\nname = \"g\"\ntype = \"math.gain\"\ngain = 1.0\n";
  const Trace tr = run_trace(text);
  CHECK(tr.exact_blocks.empty());
  CHECK(tr.steps > 0);
}

TEST_CASE("exact generator: with feedthrough the plant still reads the sine's value") {
  // plant.state_space of the same stage with D = 0.5: y = x + 0.5·u needs u at every instant,
  // so the sine keeps being evaluated while its state drives the exponential.
  std::string text = scenario("y", "method = \"erk\"");
  const std::string stage = "type = \"plant.second_order\"\nwn = 2700.0\nzeta = 0.3";
  text.replace(text.find(stage), stage.size(),
               "type = \"plant.state_space\"\nA = [[0, 1], [-7290000.0, -1620.0]]\n"
               "B = [[0], [7290000.0]]\nC = [[1, 0]]\nD = [[0.5]]");
  const Trace tr = run_trace(text);
  REQUIRE(tr.exact_blocks.size() == 1);
  REQUIRE(tr.t.size() == 201);
  double peak = 0, err = 0;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    const double u = kAmp * std::sin(2 * M_PI * kF * tr.t[k] + kPhase) + kOffset;
    const double exact = exact_y(tr.t[k], kAmp, 0, kOffset) + 0.5 * u;
    peak = std::max(peak, std::abs(exact));
    err = std::max(err, std::abs(tr.y[k] - exact));
  }
  CAPTURE(err / peak);
  CHECK(err / peak < 1e-11);
}

TEST_CASE("exact generator: its state carried across 200 000 intervals stays on the closed form") {
  // Between resyncs (ExactLinearStep::kResyncIntervals) the sine's state is rotated on by
  // e^{ST} instead of read from sin and cos; rounding must not build up over a long run.
  std::string text = scenario("y", "method = \"erk\"");
  text = testing::replace(testing::replace(text, "t_end = 0.02", "t_end = 2.0"), "period = 1e-4",
                          "period = 1e-5");
  const Trace tr = run_trace(text);
  REQUIRE(tr.exact_blocks.size() == 1);
  REQUIRE(tr.t.size() == 200001);
  double peak = 0, err = 0;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    const double exact = exact_y(tr.t[k], kAmp, 0, kOffset);
    peak = std::max(peak, std::abs(exact));
    err = std::max(err, std::abs(tr.y[k] - exact));
  }
  CAPTURE(err / peak);
  CHECK(err / peak < 1e-11);
}

TEST_CASE("exact generator: a second run of the same simulator gives the same bits") {
  // The carried state belongs to one run: nothing of it leaks into the next.
  const std::string text = scenario("y", "method = \"erk\"");
  testing::TempDir dir;
  auto run = testing::run_text(text);
  std::vector<double> first, second;
  for (std::vector<double>* y : {&first, &second}) {
    const std::string out = dir.file(y == &first ? "a.h5" : "b.h5");
    {
      Hdf5Log log(out, text);
      REQUIRE(run->simulator->run(&log).status == RunResult::Status::kCompleted);
      log.close({}, {});
    }
    *y = testing::read_dataset(out, "/signals/stage/y").data;
  }
  CHECK(testing::same_bits(first, second));
}
