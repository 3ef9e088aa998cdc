// The k-mode state space shared by the rod (5.24)–(5.30) and the stepped beam (B.43)–(B.48).
#pragma once

#include <Eigen/Dense>

namespace piezosim::modal {

/// Mass-normalised modal coordinates q of one structure, truncated to k modes:
///   q̈ + D q̇ + diag(ω²) q = b u,   y = cᵀ q   (Eqs. 5.24–5.27, B.43–B.46).
struct ModalModel {
  Eigen::VectorXd omega;    ///< undamped natural frequencies ω_r, rad/s (k)
  Eigen::MatrixXd damping;  ///< full modal damping matrix d_rs, 1/s (k×k, Eq. 5.25 / B.44)
  Eigen::VectorXd input;    ///< modal input vector, one entry per mode (F of Eq. 5.27)
  Eigen::VectorXd output;   ///< mode shapes at the output point, φ_r(x_out) (C of Eq. 5.30)

  int modes() const { return static_cast<int>(omega.size()); }

  /// The state x = (q_1 … q_k, q̇_1 … q̇_k) and its matrices, Eq. (5.29):
  /// A = [0 I; −Ω² −D], B = [0; F].
  Eigen::MatrixXd state_matrix() const;
  Eigen::MatrixXd input_matrix() const;
  /// Displacement y = [φ(L)ᵀ 0] x (Eq. 5.30) and velocity ẏ = [0 φ(L)ᵀ] x.
  Eigen::RowVectorXd displacement_row() const;
  Eigen::RowVectorXd velocity_row() const;
};

}  // namespace piezosim::modal
