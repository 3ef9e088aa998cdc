// A k-mode modal model of the C3 rod of Table 5.1 (tip force in, tip displacement out), built
// from the reference values (natural frequencies and φ_r(L), ../shared/reference/VALUES.md):
// dq̈_r + 2ζω_r q̇_r + ω_r² q_r = φ_r(L) f, y = Σ φ_r(L) q_r (Eqs. 5.26–5.30 with a diagonal
// modal damping ζ in place of the full d_rs). For observer and frequency-response tests that
// need the rod's scales without the plant.rod block.
#pragma once

#include <Eigen/Dense>
#include <numbers>

namespace piezosim::testing {

struct ModalRod {
  Eigen::MatrixXd a, b, c;
};

inline ModalRod c3_rod(int modes, double zeta = 0.01) {
  const double f_khz[4] = {7.3117, 24.0907, 43.0451, 62.7911};
  const double phi_l[4] = {5.067837, -3.298623, 2.132826, -1.525118};
  const int n = 2 * modes;
  ModalRod m;
  m.a = Eigen::MatrixXd::Zero(n, n);
  m.b = Eigen::MatrixXd::Zero(n, 1);
  m.c = Eigen::MatrixXd::Zero(1, n);
  for (int r = 0; r < modes; ++r) {
    const double w = 2 * std::numbers::pi * f_khz[r] * 1e3;
    m.a(r, modes + r) = 1.0;
    m.a(modes + r, r) = -w * w;
    m.a(modes + r, modes + r) = -2 * zeta * w;
    m.b(modes + r, 0) = phi_l[r];
    m.c(0, r) = phi_l[r];
  }
  return m;
}

}  // namespace piezosim::testing
