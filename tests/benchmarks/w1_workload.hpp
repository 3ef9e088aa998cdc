// W1 of bench/peers (RESULTS.md), shared by piezosim-bench and its W2 (bench_w2.cpp): the
// scenario as TOML, the exact ZOH discretisation of the stage and the hand-written fused loop.
//
// x'' + 2ζωn x' + ωn² x = ωn² a u, discrete PID at 50 µs with ZOH, r = 15 µm sin(2π·50 t),
// 0..1 s, (x, u, e) logged at every sample: 20001 rows. RMS(e) = 5.434e-6 m (RESULTS.md).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "support/pid_loop_fixture.hpp"

namespace piezosim::bench {

constexpr double kWn = 2700, kZeta = 0.3, kA = 1e-6, kTs = 5e-5, kAr = 15e-6, kFr = 50;
constexpr double kKp = 2e5, kKi = 5e8, kKd = 20;
constexpr int kN = 20001;

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// The W1 scenario with `solver` as the body of [solver]; `blocks` are appended to the blocks,
/// `connections` to [connections], `rest` after [log].
inline std::string w1_scenario(const std::string& solver, const std::string& blocks = "",
                               const std::string& connections = "", const std::string& rest = "") {
  return testing::PidLoop{
      .t_end = "1.0",
      .solver = solver,
      .reference = "amplitude = 15e-6\nfrequency = 50.0",
      .gains = "kp = 2e5\nki = 5e8\nkd = 20.0",
      .stage = "wn = 2700.0\nzeta = 0.3\ngain = 1e-6",
      .blocks = testing::pid_loop_block("e", "math.sum", "signs = \"+-\"") + blocks,
      .connections = "e.u1 = \"ref.y\"\ne.u2 = \"stage.y\"\n" + connections,
      .log = "signals = [\"stage.y\", \"pid.u\", \"e.y\"]\nperiod = 50e-6\n" + rest}
      .text();
}

/// The stage over one sample with the input held: x ← [a11 a12; a21 a22] x + [b1; b2] u.
struct Disc {
  double a11, a12, a21, a22, b1, b2;
};

/// Exact ZOH discretisation of the stage: exp([A B; 0 0]·Ts).
inline Disc w1_discretise() {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 1) = kTs;
  m(1, 0) = -kWn * kWn * kTs;
  m(1, 1) = -2 * kZeta * kWn * kTs;
  m(1, 2) = kWn * kWn * kA * kTs;
  const Eigen::Matrix3d e = m.exp();
  return {e(0, 0), e(0, 1), e(1, 0), e(1, 1), e(0, 2), e(1, 2)};
}

/// The hand-written fused loop (exact ZOH, or RK4 with 10 substeps); returns RMS(e).
/// log: 3 values (x, u, e) per sample.
template <bool kRk4>
double w1_hand(const Disc& d, double kp, double* log) {
  const double w = 2 * M_PI * kFr, w2 = kWn * kWn, c = 2 * kZeta * kWn, g = w2 * kA,
               kdT = kKd / kTs, h = kTs / 10;
  double x = 0, v = 0, integral = 0, ep = 0, se2 = 0;
  for (int k = 0; k < kN; ++k) {
    const double t = k * kTs;
    const double r = kAr * std::sin(w * t);
    const double e = r - x;
    integral += kTs * e;
    const double u = kp * e + kKi * integral + kdT * (e - ep);
    ep = e;
    se2 += e * e;
    log[3 * k] = x;
    log[3 * k + 1] = u;
    log[3 * k + 2] = e;
    if (!kRk4) {
      const double xn = d.a11 * x + d.a12 * v + d.b1 * u;
      v = d.a21 * x + d.a22 * v + d.b2 * u;
      x = xn;
    } else {
      const double gu = g * u;
      for (int s = 0; s < 10; ++s) {
        const double k1x = v, k1v = gu - w2 * x - c * v;
        const double x2 = x + 0.5 * h * k1x, v2 = v + 0.5 * h * k1v;
        const double k2x = v2, k2v = gu - w2 * x2 - c * v2;
        const double x3 = x + 0.5 * h * k2x, v3 = v + 0.5 * h * k2v;
        const double k3x = v3, k3v = gu - w2 * x3 - c * v3;
        const double x4 = x + h * k3x, v4 = v + h * k3v;
        const double k4x = v4, k4v = gu - w2 * x4 - c * v4;
        x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      }
    }
  }
  return std::sqrt(se2 / kN);
}

}  // namespace piezosim::bench
