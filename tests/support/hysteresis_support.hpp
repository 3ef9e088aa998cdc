// Helpers shared by the hysteresis tests: reference data copied from the dissertation's tables
// (Table 2.1) and from the project's reference values, and small drivers for BlockHarness.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "support/block_harness.hpp"

namespace piezosim::testing::hyst {

using Values = std::map<std::string, ParamValue>;

// ---- Table 2.1 (w_i in µm/V, r_i in V, η_i), as printed. ----
inline const std::vector<double> kTable21Weights = {
    0.0824, 0.0178, 0.0071, 0.0048, 0.0041, 0.0025, 0.0012, 0.0022, 0.0010,
    0.0007, 0.0011, 0.0003, 0.0033, 0.0018, 0.0011, 0.0009, 0.0031, 0.0023,
    0.0038, 0.0012, 0.0043, 0.0101, 0.0009, 0.0006, 0.0004, 0.0079};
inline const std::vector<double> kTable21Thresholds = {
    0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30, 35, 40, 45, 50, 55};
inline const std::vector<double> kTable21Eta = {
    0.35, 1.04, 1.74, 1.87, 3.13, 0.97, 2.27, 0.69, 0.75, 0.51, 0.54, 0.31, 0.49,
    0.26, 0.18, 0.19, 0.17, 0.15, 0.15, 0.07, 0.29, 0.16, 0.35, 0.35, 0.35, 0.35};

inline Values table21_values() {
  return {{"thresholds", kTable21Thresholds}, {"weights", kTable21Weights}, {"eta", kTable21Eta}};
}

// ---- The reference cubics of the memory-model definition (µm, V). ----
inline const std::vector<double> kCubicAscending = {0.0, 0.10, 6.0e-4, -2.0e-6};
inline const std::vector<double> kCubicDescending = {0.0, 0.18, -2.0e-4, -2.0e-6};
inline double horner(const std::vector<double>& c, double v) {
  double s = 0.0;
  for (std::size_t k = c.size(); k-- > 0;) s = s * v + c[k];
  return s;
}
inline double cubic_fa(double v) { return horner(kCubicAscending, v); }
inline double cubic_fd(double v) { return horner(kCubicDescending, v); }
/// f_a(100) in binary64 (14.000000000000002), the upper threshold output.
inline double cubic_x_max() { return cubic_fa(100.0); }

// ---- Drivers. ----

/// Feeds `inputs` to `port` one major step each (t = 0, 1, 2, …) and returns output `out`.
inline std::vector<double> drive(BlockHarness& h, const std::vector<double>& inputs,
                                 const std::string& port = "u", const std::string& out = "y") {
  std::vector<double> y;
  y.reserve(inputs.size());
  double t = 0.0;
  for (double u : inputs) {
    h.set_input(port, u);
    h.hit(t);
    y.push_back(h.out(out));
    t += 1.0;
  }
  return y;
}

/// Piecewise-linear path through `knots` with at most `step` between samples (knots included,
/// first knot included once).
inline std::vector<double> path(const std::vector<double>& knots, double step) {
  std::vector<double> v{knots.front()};
  for (std::size_t k = 1; k < knots.size(); ++k) {
    const double a = knots[k - 1];
    const double b = knots[k];
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(b - a) / step - 1e-12)));
    for (int i = 1; i <= n; ++i) v.push_back(i == n ? b : a + (b - a) * i / n);
  }
  return v;
}

inline double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

}  // namespace piezosim::testing::hyst

namespace piezosim::testing::hyst {

/// One classical Runge–Kutta step of a continuous block's state; `set_inputs(t)` sets the
/// block's inputs at time t.
template <class SetInputs>
void rk4_step(BlockHarness& h, double t, double dt, SetInputs set_inputs) {
  std::vector<double>& x = h.state();
  const std::vector<double> x0 = x;
  const auto stage = [&](double ts, const std::vector<double>& xs) {
    x = xs;
    set_inputs(ts);
    return h.derivatives(ts);
  };
  const std::size_t n = x0.size();
  std::vector<double> xs(n);
  const std::vector<double> k1 = stage(t, x0);
  for (std::size_t i = 0; i < n; ++i) xs[i] = x0[i] + 0.5 * dt * k1[i];
  const std::vector<double> k2 = stage(t + 0.5 * dt, xs);
  for (std::size_t i = 0; i < n; ++i) xs[i] = x0[i] + 0.5 * dt * k2[i];
  const std::vector<double> k3 = stage(t + 0.5 * dt, xs);
  for (std::size_t i = 0; i < n; ++i) xs[i] = x0[i] + dt * k3[i];
  const std::vector<double> k4 = stage(t + dt, xs);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = x0[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  set_inputs(t + dt);
}

}  // namespace piezosim::testing::hyst
