// control.state_tracking: the laws (5.34), (5.44), (5.51) against their closed forms.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "support/block_harness.hpp"
#include "support/recording_log_sink.hpp"
#include "support/run_scenario.hpp"

using piezosim::testing::BlockHarness;
using piezosim::testing::RecordingLogSink;
using piezosim::testing::run_text;

namespace {

constexpr double kWn = 2700.0;  // rad/s, the stage of the quickstart
constexpr double kZeta = 0.3;
constexpr double kGain = 1e-6;

/// A second-order stage, its state x = (y, dy) joined by a mux, tracked by the law built on
/// the stage itself (`model = "stage"`).
std::string loop(const std::string& law_params, double t_end) {
  return R"(
[simulation]
t_end = )" +
         std::to_string(t_end) +
         R"(
[solver]
method = "erk"
rtol = 1e-11
atol = 1e-18
[[block]]
name = "ref"
type = "trajectory.sine"
amplitude = 1e-6
frequency = 500.0
phase = 1.0
[[block]]
name = "law"
type = "control.state_tracking"
model = "stage"
)" + law_params +
         R"(
[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
gain = 1e-6
[[block]]
name = "x"
type = "math.mux"
inputs = 2
[connections]
law.r = "ref.y"
law.dr = "ref.dy"
law.ddr = "ref.ddy"
law.x = "x.y"
x.u1 = "stage.y"
x.u2 = "stage.dy"
stage.u = "law.u"
[log]
signals = ["ref.y", "stage.y", "law.u"]
period = 1e-5
)";
}

}  // namespace

TEST_CASE(
    "state_tracking: the linear law (5.34) on the exact model leaves e'' + k1 e' + k2 e = 0") {
  // Critically damped at w = 1e4 rad/s: e(t) = (e0 + (de0 + w e0) t) e^{−wt} (5.35), with
  // e0 = A sin φ and de0 = A ω cos φ since the stage starts at rest.
  const double w = 1e4;
  RecordingLogSink log;
  auto run = run_text(
      loop("k1 = " + std::to_string(2 * w) + "\nk2 = " + std::to_string(w * w), 2e-3), &log);
  REQUIRE(run->result.status == piezosim::RunResult::Status::kCompleted);
  const auto& r = log.signal("ref", "y");
  const auto& y = log.signal("stage", "y");
  const auto& t = log.axis_of(r).times;
  const double a = 1e-6;
  const double om = 2 * std::numbers::pi * 500.0;
  const double e0 = a * std::sin(1.0);
  const double de0 = a * om * std::cos(1.0);
  double worst = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double expected = (e0 + (de0 + w * e0) * t[k]) * std::exp(-w * t[k]);
    worst = std::max(worst, std::abs(r.values[k] - y.values[k] - expected));
  }
  CHECK(t.size() > 100);
  CHECK(worst < 1e-6 * a);
}

TEST_CASE("state_tracking: the law's value is {CAB}^-1 (r'' − CA²x + k1 e' + k2 e)") {
  // A = [0 1; −wn² −2ζwn], B = [0; wn²g], C = [1 0]: CA = [0 1], CA² = [−wn² −2ζwn],
  // CAB = wn²g.
  const double wn2 = kWn * kWn;
  BlockHarness h("control.state_tracking",
                 {{"A", Eigen::MatrixXd{{0.0, 1.0}, {-wn2, -2 * kZeta * kWn}}},
                  {"B", Eigen::MatrixXd{{0.0}, {wn2 * kGain}}},
                  {"C", Eigen::MatrixXd{{1.0, 0.0}}},
                  {"k1", 3.0},
                  {"k2", 5.0}});
  CHECK(h.block().inputs()[3].width == 2);
  const double x0 = 2e-7, x1 = -3e-4, r = 1e-6, dr = 2e-3, ddr = 7.0;
  h.set_input("r", r);
  h.set_input("dr", dr);
  h.set_input("ddr", ddr);
  h.set_input("x", std::vector<double>{x0, x1});
  h.eval(0.0);
  const double e = r - x0, de = dr - x1;
  const double ca2x = -wn2 * x0 - 2 * kZeta * kWn * x1;
  CHECK(h.out("u") == doctest::Approx((ddr - ca2x + 3.0 * de + 5.0 * e) / (wn2 * kGain)));
}

TEST_CASE("state_tracking: sliding and soft_sliding switch on s = e' + σe") {
  const double wn2 = kWn * kWn;
  const std::map<std::string, piezosim::ParamValue> model{
      {"A", Eigen::MatrixXd{{0.0, 1.0}, {-wn2, -2 * kZeta * kWn}}},
      {"B", Eigen::MatrixXd{{0.0}, {wn2 * kGain}}},
      {"C", Eigen::MatrixXd{{1.0, 0.0}}}};
  auto with = [&](std::map<std::string, piezosim::ParamValue> extra) {
    auto p = model;
    p.insert(extra.begin(), extra.end());
    return p;
  };
  const double sigma = 100.0, eta1 = 10.0, eta2 = 4.0, eps = 1e-3;
  BlockHarness hard(
      "control.state_tracking",
      with({{"law", std::string("sliding")}, {"sigma", sigma}, {"eta1", eta1}, {"eta2", eta2}}));
  BlockHarness soft("control.state_tracking", with({{"law", std::string("soft_sliding")},
                                                    {"sigma", sigma},
                                                    {"eta1", eta1},
                                                    {"eta2", eta2},
                                                    {"epsilon", eps}}));
  // x = 0, r'' = 0: u·CAB = σė + η₁s + η₂·switch(s), with e = r, ė = ṙ.
  for (const double dr : {1e-4, -1e-4, 2e-7}) {
    const double r = 0.0;
    const double s = dr + sigma * r;
    for (BlockHarness* h : {&hard, &soft}) {
      h->set_input("r", r);
      h->set_input("dr", dr);
      h->set_input("ddr", 0.0);
      h->set_input("x", std::vector<double>{0.0, 0.0});
      h->eval(0.0);
    }
    const double base = sigma * dr + eta1 * s;
    CHECK(hard.out("u") * wn2 * kGain == doctest::Approx(base + eta2 * (s > 0 ? 1 : -1)));
    const double sat = std::abs(s / eps) < 1 ? s / eps : (s > 0 ? 1.0 : -1.0);
    CHECK(soft.out("u") * wn2 * kGain == doctest::Approx(base + eta2 * sat));
  }
}

TEST_CASE(
    "state_tracking: the soft-sliding error stays within the bound (5.53) under a 5 % model "
    "error") {
  // The law's model has wn 5 % too high; |e| at steady state ≤ η₂ε / (σ(η₁ε + η₂)) once η₂
  // exceeds what the mismatch feeds into s (5.45).
  const double sigma = 2e4, eta1 = 2e4, eta2 = 5.0, eps = 1e-3;
  const double wn = 1.05 * kWn;
  const std::string law = "law = \"soft_sliding\"\nsigma = " + std::to_string(sigma) +
                          "\neta1 = " + std::to_string(eta1) + "\neta2 = " + std::to_string(eta2) +
                          "\nepsilon = " + std::to_string(eps);
  std::string text = loop(law, 10e-3);
  // Replace the law's model by matrices of the perturbed stage.
  const std::string matrices = "A = [[0.0, 1.0], [" + std::to_string(-wn * wn) + ", " +
                               std::to_string(-2 * kZeta * wn) + "]]\nB = [[0.0], [" +
                               std::to_string(wn * wn * kGain) + "]]\nC = [[1.0, 0.0]]";
  text.replace(text.find("model = \"stage\""), std::string("model = \"stage\"").size(), matrices);
  RecordingLogSink log;
  auto run = run_text(text, &log);
  REQUIRE(run->result.status == piezosim::RunResult::Status::kCompleted);
  const auto& r = log.signal("ref", "y");
  const auto& y = log.signal("stage", "y");
  const auto& t = log.axis_of(r).times;
  const double bound = eta2 * eps / (sigma * (eta1 * eps + eta2));
  double worst = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] > 5e-3) worst = std::max(worst, std::abs(r.values[k] - y.values[k]));
  }
  MESSAGE("steady |e| = " << worst << " m, bound (5.53) " << bound << " m");
  CHECK(worst > 0);
  CHECK(worst <= bound);
}

TEST_CASE("state_tracking: a model with CB ≠ 0 or several outputs is a parameter error") {
  CHECK_THROWS_WITH_AS((BlockHarness("control.state_tracking", {{"A", Eigen::MatrixXd{{-1.0}}},
                                                                {"B", Eigen::MatrixXd{{1.0}}},
                                                                {"C", Eigen::MatrixXd{{1.0}}},
                                                                {"k1", 1.0},
                                                                {"k2", 1.0}})),
                       doctest::Contains("CB"), piezosim::ParameterError);
  CHECK_THROWS_AS(
      (BlockHarness("control.state_tracking", {{"A", Eigen::MatrixXd{{0.0, 1.0}, {-1.0, 0.0}}},
                                               {"B", Eigen::MatrixXd{{0.0}, {1.0}}},
                                               {"C", Eigen::MatrixXd{{1.0, 0.0}}},
                                               {"law", std::string("sliding")},
                                               {"k1", 1.0},
                                               {"k2", 1.0}})),
      piezosim::ParameterError);
}

TEST_CASE("state_tracking: model names an unknown or a nonlinear block: error at its line") {
  std::string text = loop("k1 = 1.0\nk2 = 1.0", 1e-3);
  const std::string bad = text;
  text.replace(text.find("model = \"stage\""), 15, "model = \"stag\"");
  CHECK_THROWS_WITH_AS(run_text(text), doctest::Contains("did you mean 'stage'"),
                       piezosim::ScenarioError);
  std::string nonlinear = bad;
  nonlinear.replace(nonlinear.find("model = \"stage\""), 15, "model = \"ref\"");
  CHECK_THROWS_WITH_AS(run_text(nonlinear), doctest::Contains("no linear dynamics"),
                       piezosim::ScenarioError);
}
