// control.notch: the frequency response H(e^{jωT}) = Σ h_k e^{−jωkT} from the block's impulse
// response h (run until it has decayed below 1e-17), against the design of its doc comment.
#include <doctest/doctest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;

constexpr double kPeriod = 1e-4;  // s: 10 kHz
constexpr double kF0 = 500.0;     // Hz
constexpr double kWidth = 100.0;  // Hz

std::vector<double> impulse_response(double depth) {
  BlockHarness h("control.notch",
                 {{"frequency", kF0}, {"width", kWidth}, {"depth", depth}, {"period", kPeriod}});
  std::vector<double> r(20000);
  for (std::size_t k = 0; k < r.size(); ++k) {
    h.set_input("u", k == 0 ? 1.0 : 0.0);
    h.hit(kPeriod * static_cast<double>(k));
    r[k] = h.out("y");
  }
  return r;
}

double gain(const std::vector<double>& h, double f) {
  std::complex<long double> sum = 0;
  const long double w = 2 * std::numbers::pi_v<long double> * f * kPeriod;
  for (std::size_t k = 0; k < h.size(); ++k) {
    sum += static_cast<long double>(h[k]) * std::polar(1.0L, -w * static_cast<long double>(k));
  }
  return static_cast<double>(std::abs(sum));
}

/// The midway points of the doc comment: f_{1,2} = (acos(cos β·cos ω_0T) ∓ β)/(2πT).
void midway_points(double* f1, double* f2) {
  const double beta = std::numbers::pi * kWidth * kPeriod;
  const double s = std::acos(std::cos(beta) * std::cos(2 * std::numbers::pi * kF0 * kPeriod));
  *f1 = (s - beta) / (2 * std::numbers::pi * kPeriod);
  *f2 = (s + beta) / (2 * std::numbers::pi * kPeriod);
}
}  // namespace

TEST_CASE("control.notch: full notch, DC gain 1, zero at the frequency, −3 dB width exact") {
  const std::vector<double> h = impulse_response(0.0);
  CHECK(std::abs(h.back()) < 1e-17);  // decayed: the truncated sum is H
  CHECK(gain(h, 0.0) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(gain(h, kF0) < 1e-12);
  double f1 = 0, f2 = 0;
  midway_points(&f1, &f2);
  CHECK(f2 - f1 == doctest::Approx(kWidth).epsilon(1e-12));
  CHECK(gain(h, f1) == doctest::Approx(std::sqrt(0.5)).epsilon(1e-9));
  CHECK(gain(h, f2) == doctest::Approx(std::sqrt(0.5)).epsilon(1e-9));
  // f_0 ∓ w/2 approximately: the points sit 2.4 Hz above (√(f_0² + w²/4) − f_0 = 2.49 Hz analog).
  CHECK(std::abs(f1 - (kF0 - kWidth / 2)) < 3.0);
  CHECK(std::abs(f2 - (kF0 + kWidth / 2)) < 3.0);
  CHECK(gain(h, kF0 - kWidth / 2) == doctest::Approx(std::sqrt(0.5)).epsilon(0.05));
  // Far from the notch the gain returns to 1.
  CHECK(gain(h, 4000.0) == doctest::Approx(1.0).epsilon(1e-3));
}

TEST_CASE("control.notch: depth 0.1 is the gain at the frequency") {
  const std::vector<double> h = impulse_response(0.1);
  CHECK(gain(h, 0.0) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(gain(h, kF0) == doctest::Approx(0.1).epsilon(1e-9));
  double f1 = 0, f2 = 0;
  midway_points(&f1, &f2);
  const double midway = std::sqrt((1 + 0.1 * 0.1) / 2);
  CHECK(gain(h, f1) == doctest::Approx(midway).epsilon(1e-9));
  CHECK(gain(h, f2) == doctest::Approx(midway).epsilon(1e-9));
}

TEST_CASE("control.notch: frequency and width must lie below Nyquist") {
  CHECK(parameter_error("control.notch",
                        {{"frequency", 5000.0}, {"width", 10.0}, {"period", kPeriod}})
            .parameter() == "frequency");
  CHECK(parameter_error("control.notch",
                        {{"frequency", 50.0}, {"width", 6000.0}, {"period", kPeriod}})
            .parameter() == "width");
}
