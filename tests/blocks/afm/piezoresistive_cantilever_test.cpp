#include <doctest/doctest.h>

#include <Eigen/Dense>

#include <cmath>
#include <numbers>
#include <string>

#include "support/block_harness.hpp"
#include "support/run_scenario.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::run_text;

constexpr double kF = 5000.0;  // Hz
constexpr double kQ = 8.0;

BlockHarness lever(double noise_rms, std::int64_t seed = 1) {
  return BlockHarness("afm.piezoresistive_cantilever", {{"frequency", kF},
                                                        {"quality_factor", kQ},
                                                        {"sensitivity", 2e6},
                                                        {"noise_rms", noise_rms},
                                                        {"seed", seed}});
}
}  // namespace

TEST_CASE("afm.piezoresistive_cantilever: d'' + (ω/Q)d' + ω²d = ω²z, linear, no feedthrough") {
  BlockHarness h = lever(0.0);
  const double w = 2 * std::numbers::pi * kF;
  CHECK(h.block().continuous_state_size() == 2);
  CHECK_FALSE(h.block().inputs()[0].feedthrough);
  Eigen::MatrixXd a, b;
  REQUIRE(h.block().linear_dynamics(&a, &b));
  CHECK(a(1, 0) == doctest::Approx(-w * w).epsilon(1e-15));
  CHECK(a(1, 1) == doctest::Approx(-w / kQ).epsilon(1e-15));
  // Static: the tip follows the surface, d = z (−A⁻¹B = (1, 0)).
  const Eigen::VectorXd dc = -a.inverse() * b;
  CHECK(dc(0) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(std::abs(dc(1)) < 1e-12);
  // derivatives() agrees with (A, B).
  h.state() = {3e-9, -2e-4};
  h.set_input("z", 1e-7);
  const std::vector<double> d = h.derivatives(0.0);
  const Eigen::Vector2d x(3e-9, -2e-4);
  const Eigen::VectorXd expected = a * x + b * 1e-7;
  CHECK(d[0] == doctest::Approx(expected(0)).epsilon(1e-14));
  CHECK(d[1] == doctest::Approx(expected(1)).epsilon(1e-12));
  // Without noise the bridge reads sensitivity·d.
  h.eval(0.0);
  CHECK(h.out("d") == 3e-9);
  CHECK(h.out("v") == doctest::Approx(2e6 * 3e-9).epsilon(1e-15));
}

TEST_CASE("afm.piezoresistive_cantilever: advanced exactly, it rings as the closed-form step") {
  // A 100 nm step of the surface at t = 0: d(t) = z(1 − e^{−ζωt}(cos ω_d t + ζ/√(1−ζ²) sin ω_d t)).
  const std::string text = R"(
[simulation]
t_end = 0.000437
[[block]]
name = "surface"
type = "trajectory.constant"
value = 1e-7
[[block]]
name = "lever"
type = "afm.piezoresistive_cantilever"
frequency = 5000.0
quality_factor = 8.0
sensitivity = 2e6
[connections]
lever.z = "surface.y"
)";
  auto run = run_text(text);
  REQUIRE(run->result.status == piezosim::RunResult::Status::kCompleted);
  const auto exact = run->simulator->exact_block_names();
  CHECK(exact == std::vector<std::string>{"lever"});
  const double w = 2 * std::numbers::pi * kF, zeta = 1 / (2 * kQ), t = 0.000437;
  const double wd = w * std::sqrt(1 - zeta * zeta);
  const double closed =
      1e-7 * (1 - std::exp(-zeta * w * t) *
                      (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
  const double d = run->block("lever").outputs()[0].data[0];
  CHECK(d == doctest::Approx(closed).epsilon(1e-9));
  CHECK(std::abs(d - 1e-7) > 1e-9);  // still ringing: the value is not just the static one
}

TEST_CASE("afm.piezoresistive_cantilever: the noise is pure in t, white, of rms noise_rms") {
  BlockHarness h = lever(1e-3, 7);
  h.eval(0.125);
  const double first = h.out("v");
  h.eval(0.125);  // the same instant: the same sample (output() is pure)
  CHECK(h.out("v") == first);
  BlockHarness again = lever(1e-3, 7);
  again.eval(0.125);
  CHECK(again.out("v") == first);  // and the same in another run
  BlockHarness other = lever(1e-3, 8);
  other.eval(0.125);
  CHECK(other.out("v") != first);  // another seed, another sample
  // Samples at the instants of a 20 kHz DAQ: mean 0, rms 1 mV, neighbours uncorrelated (5σ).
  const int n = 100000;
  double sum = 0, squares = 0, lag = 0, previous = 0;
  for (int k = 0; k < n; ++k) {
    h.eval(50e-6 * k);
    const double v = h.out("v");
    sum += v;
    squares += v * v;
    lag += v * previous;
    previous = v;
  }
  const double rms = 1e-3;
  CHECK(std::abs(sum / n) < 5 * rms / std::sqrt(n));
  CHECK(std::abs(squares / n - rms * rms) < 5 * rms * rms * std::sqrt(2.0 / n));
  CHECK(std::abs(lag / n) < 5 * rms * rms / std::sqrt(n));
}
