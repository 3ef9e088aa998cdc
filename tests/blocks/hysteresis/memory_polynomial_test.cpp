// hysteresis.memory_polynomial: the linear-mapping memory model, Eq. (2.11)–(2.24), built to
// the project's exact definition of the memory machine (docs/hysteresis.md).
#include <doctest/doctest.h>

#include "blocks/hysteresis/memory_polynomial.hpp"
#include "framework/error.hpp"
#include "support/memory_properties.hpp"

using piezosim::ParameterError;
using piezosim::blocks::MemoryPolynomial;
using piezosim::testing::BlockHarness;
using namespace piezosim::testing::hyst;

namespace {

/// Eq. (2.13), written independently of the block.
double linear_map(double v1, double x1, double v2, double x2, double v) {
  const auto f = v2 > v1 ? cubic_fa : cubic_fd;
  return x1 + (x2 - x1) / (f(v2) - f(v1)) * (f(v) - f(v1));
}

MemoryModelUnderTest polynomial_model() {
  MemoryModelUnderTest m;
  m.type = "hysteresis.memory_polynomial";
  m.params = {{"ascending", kCubicAscending},
              {"descending", kCubicDescending},
              {"range", std::vector<double>{0.0, 100.0}}};
  m.lo = 0.0;
  m.hi = 100.0;
  m.x_lo = 0.0;
  m.x_hi = cubic_x_max();
  m.map = linear_map;
  m.peak_turning_points = [](BlockHarness& h) {
    return dynamic_cast<MemoryPolynomial&>(h.block()).machine().peak_turning_points();
  };
  return m;
}

const MemoryPolynomial& machine_of(BlockHarness& h) {
  return dynamic_cast<const MemoryPolynomial&>(h.block());
}

}  // namespace

TEST_CASE("memory_polynomial: property tests") { check_memory_properties(polynomial_model()); }

TEST_CASE("memory_polynomial: agrees with a plain transcription of the definition") {
  // U(v; P1, r) = x1 + f_r(v) − f_r(v1).
  check_against_reference(polynomial_model(),
                          [](double v1, double x1, double dir, double, double v) {
                            const auto f = dir > 0 ? cubic_fa : cubic_fd;
                            return x1 + f(v) - f(v1);
                          });
}

TEST_CASE("memory_polynomial: reference curves are f_a and f_d of the example cubics") {
  const MemoryModelUnderTest m = polynomial_model();
  BlockHarness h = m.make();
  CHECK(cubic_x_max() == 14.000000000000002);
  // Up to 100 V the output is f_a, and down again f_d (the cubics meet at both ends).
  const std::vector<double> u = path({0, 100, 0}, 1.0);
  const std::vector<double> x = m.run(h, u);
  double worst = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    worst = std::max(worst, std::abs(x[k] - (k <= 100 ? cubic_fa(u[k]) : cubic_fd(u[k]))));
  }
  CHECK(worst < 1e-12);
  CHECK(std::abs((x[150] - x[50]) - 2.0) < 1e-12);  // 2.0 µm wide at 50 V
  CHECK(machine_of(h).machine().turning_points() == 0);
}

TEST_CASE("memory_polynomial: Theorem 2.16 - restarting at the passed point is the same curve") {
  // For the linear mapping, a curve restarted at a point of curve 1→2 toward 2 is curve 1→2.
  const double v1 = 20, v0 = 45, v2 = 80;
  const double x1 = 3.0, x2 = 10.5;
  const double x0 = linear_map(v1, x1, v2, x2, v0);
  double worst = 0.0;
  for (double v = v0; v <= v2; v += 0.5) {
    worst =
        std::max(worst, std::abs(linear_map(v0, x0, v2, x2, v) - linear_map(v1, x1, v2, x2, v)));
  }
  CHECK(worst < 1e-13);
}

TEST_CASE("memory_polynomial: open allocation, one unit (traced by hand)") {
  // 0 → 80 → 20 → 60 → 10 with N = 1 (3 places): at 20 T_max is dropped, at 60 T_min; on the
  // way down the target 20 is reached with no older point left, so the trajectory keeps to the
  // curve 60 → 20, extrapolated (it leaves the band).
  const MemoryModelUnderTest m = polynomial_model();
  BlockHarness h = m.make(1, "open");
  const std::vector<double> u = path({0, 80, 20, 60, 10}, 1.0);
  const std::vector<double> x = m.run(h, u);
  const double x80 = cubic_fa(80);
  const double x20 = linear_map(80, x80, 0, 0, 20);
  const double x60 = linear_map(20, x20, 80, x80, 60);
  CHECK(std::abs(x.back() - linear_map(60, x60, 20, x20, 10)) < 1e-12);
  const auto& mem = machine_of(h).machine().memory();
  REQUIRE(mem.size() == 1);
  CHECK(mem[0].v == 80);
}

TEST_CASE("memory_polynomial: closed allocation, one unit (traced by hand)") {
  // Same input, N = 1 closed: 80 is stored; 20 and 60 are refused but start new curves toward
  // the newest stored point of the right kind (80, then T_min).
  const MemoryModelUnderTest m = polynomial_model();
  BlockHarness h = m.make(1, "closed");
  const std::vector<double> u = path({0, 80, 20, 60, 10}, 1.0);
  const std::vector<double> x = m.run(h, u);
  const double x80 = cubic_fa(80);
  const double x20 = linear_map(80, x80, 0, 0, 20);
  const double x60 = linear_map(20, x20, 80, x80, 60);
  CHECK(std::abs(x.back() - linear_map(60, x60, 0, 0, 10)) < 1e-12);
  const auto& mem = machine_of(h).machine().memory();
  REQUIRE(mem.size() == 3);
  CHECK((mem[0].threshold && mem[1].threshold && mem[2].v == 80));
}

TEST_CASE("memory_polynomial: parameter errors") {
  const auto make = [](const Values& v) { return BlockHarness("hysteresis.memory_polynomial", v); };
  Values ok = polynomial_model().params;
  CHECK_NOTHROW(make(ok));
  Values bad = ok;
  bad["ascending"] = std::vector<double>{0.0, 0.1, -0.002};  // falls after 25 V
  CHECK_THROWS_AS(make(bad), ParameterError);
  bad = ok;
  bad["range"] = std::vector<double>{50.0, 10.0};
  CHECK_THROWS_AS(make(bad), ParameterError);
  bad = ok;
  bad["range"] = std::vector<double>{0.0};
  CHECK_THROWS_AS(make(bad), ParameterError);
  bad = ok;
  bad["memory_units"] = std::int64_t{0};
  CHECK_THROWS_AS(make(bad), ParameterError);
  bad = ok;
  bad["allocation"] = std::string("half-open");
  CHECK_THROWS_AS(make(bad), ParameterError);
  // Any degree: a line and a quadratic.
  Values linear = ok;
  linear["ascending"] = std::vector<double>{0.0, 0.14};
  linear["descending"] = std::vector<double>{0.0, 0.2, -6e-4};
  CHECK_NOTHROW(make(linear));
}
