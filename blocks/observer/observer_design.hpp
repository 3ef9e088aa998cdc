// Gain design for the observers (observer.luenberger, observer.kalman), in scaled
// coordinates. A rod's or a beam's model mixes rates of 1e4–1e6 rad/s with modal coordinates
// of very different sizes: its observability matrix [C; CA; …; CA^{n−1}] spans ~40 orders of
// magnitude, so a naive numerical rank calls the C3 rod unobservable (ERRATA 13). In the
// coordinates z = S⁻¹x, τ = ω₀t (S a balancing of [A; C], ω₀ the geometric mean of |eig A|)
// the same matrix is well conditioned, and the gains are computed there (docs/state-tracking.md).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <vector>

namespace piezosim::blocks::observer_design {

/// z = S⁻¹x, τ = ω₀t: A = ω₀ S Ã S⁻¹, C̃ = C S, G̃ = S⁻¹ G.
struct Scaling {
  Eigen::VectorXd s;  ///< the diagonal of S (powers of two)
  double omega0 = 1;  ///< rad/s
};
Scaling scaling_for(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c);

/// The eigenvalues of `m` computed after a balancing D⁻¹MD (Eigen's EigenSolver does not
/// balance): an observer's A − LC for a rod mixes entries of 1e-5 and 1e16, and the unbalanced
/// QR iteration returns eigenvalues wrong by 50 % where the balanced one is exact to 1e-10.
Eigen::VectorXcd balanced_eigenvalues(const Eigen::MatrixXd& m);

/// 2-norm condition numbers of the observability matrix, raw and in the scaled coordinates.
struct Conditioning {
  double raw = 0;
  double scaled = 0;
};
Conditioning observability_conditioning(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c);

/// L (n×1) with eig(A − L C) = `poles` (complex ones in conjugate pairs), one output (Ackermann's
/// formula in the scaled coordinates). @throws std::invalid_argument when the pair is
/// unobservable even there.
Eigen::MatrixXd place_observer(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c,
                               const std::vector<std::complex<double>>& poles);

/// The steady-state Kalman–Bucy gain L = P Cᵀ R⁻¹ of dx/dt = A x + B u + w, y = C x + v, with
/// w of intensity W (n×n) and v of intensity R (p×p): P solves A P + P Aᵀ − P Cᵀ R⁻¹ C P + W = 0
/// (the matrix-sign method on its Hamiltonian, in the scaled coordinates).
/// @throws std::invalid_argument when no stabilising solution is found.
Eigen::MatrixXd continuous_kalman_gain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c,
                                       const Eigen::MatrixXd& w, const Eigen::MatrixXd& r);

/// The discrete filter x(k+1) = Φ x(k) + Γ u(k) + w(k), y(k) = C x(k) + v(k), cov w = Qd,
/// cov v = R: the prior covariance P solves P = Φ P Φᵀ − Φ P Cᵀ (C P Cᵀ + R)⁻¹ C P Φᵀ + Qd
/// (structure-preserving doubling); the measurement-update gain is K = P Cᵀ (C P Cᵀ + R)⁻¹.
Eigen::MatrixXd discrete_kalman_gain(const Eigen::MatrixXd& phi, const Eigen::MatrixXd& c,
                                     const Eigen::MatrixXd& qd, const Eigen::MatrixXd& r,
                                     const Eigen::VectorXd& s);

/// Van Loan: Qd = ∫₀ᵀ e^{Aτ} W e^{Aᵀτ} dτ, the covariance one period T accumulates from white
/// noise of intensity W.
Eigen::MatrixXd discrete_process_noise(const Eigen::MatrixXd& a, const Eigen::MatrixXd& w,
                                       double period);

}  // namespace piezosim::blocks::observer_design
