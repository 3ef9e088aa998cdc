// Diagonal balancing of plant matrices, and the matrix exponential through it. Plant matrices
// mix entries of 1 and ωn² ~ 1e7 — with a generator's coupling, ωn²·Aω² ~ 1e13, and a rod's
// modal model up to ω² ~ 1e11 — and scaling-and-squaring or a rank test on the raw matrix
// loses digits to that spread. Used by the exact discretisation (exact_step.cpp) and the
// observers' gain design (blocks/observer/observer_design.cpp).
#pragma once

#include <Eigen/Dense>

namespace piezosim {

/// The diagonal D of a Parlett–Reinsch balancing of the square matrix `m` (as LAPACK's gebal,
/// with powers of two, so without rounding): D⁻¹ M D has each row's and column's off-diagonal
/// norms equalised.
Eigen::VectorXd balancing_scale(Eigen::MatrixXd m);

/// e^M computed as D e^{D⁻¹ M D} D⁻¹ with D = balancing_scale(M) (a sine's ddy fed to a
/// 2.7 krad/s stage: 1e-13 relative instead of 6e-8 on the raw matrix).
Eigen::MatrixXd balanced_exp(Eigen::MatrixXd m);

}  // namespace piezosim
