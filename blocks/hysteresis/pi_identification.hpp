// Identification of (modified) Prandtl–Ishlinskii operators from logged input/output samples
// (dissertation §2.2.4): non-negative least squares for the weights with the thresholds given,
// and an outer search over η for the modified operator. The core of `piezosim identify pi`.
// Also a least-squares fit of the memory_polynomial reference curves from a major loop.
// Not a block.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace piezosim::hysteresis {

// ---- Non-negative least squares. ----

struct NnlsResult {
  Eigen::VectorXd x;           ///< the minimiser of ‖A x − b‖ subject to x ≥ 0
  double residual_norm = 0.0;  ///< ‖A x − b‖₂
  int iterations = 0;          ///< outer iterations (variables released)
  bool converged = false;      ///< the KKT conditions hold to the tolerance
};

/// Lawson–Hanson active-set NNLS (Solving Least Squares Problems, 1974, ch. 23): variables
/// are moved from the active (zero) set to the passive set by the largest gradient
/// w = Aᵀ(b − A x); each passive subproblem is solved by column-pivoting QR on the passive
/// columns, with the interpolation step back to feasibility when a passive variable would turn
/// negative. `tolerance` ≤ 0 picks 10·ε·‖A‖₁·‖b‖∞·max(m, n); `max_iterations` ≤ 0 picks 3n.
NnlsResult nnls(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, double tolerance = 0.0,
                int max_iterations = 0);

/// The same on the normal equations (G = AᵀA, h = Aᵀb, `b_norm2` = ‖b‖² for the residual):
/// cheaper for tall A and repeated solves (the η search), less accurate (cond(G) = cond(A)²).
NnlsResult nnls_normal(const Eigen::MatrixXd& g, const Eigen::VectorXd& h, double b_norm2,
                       double tolerance = 0.0, int max_iterations = 0);

// ---- PI regressors and fits. ----

/// Column i: the state z_i(k) of the modified play (r_i, η_i) along input u from the initial
/// state (0 when `initial_states` is empty), Eq. (2.3) with ERRATA 1. Then y = A w.
Eigen::MatrixXd pi_regressors(const std::vector<double>& u, const std::vector<double>& thresholds,
                              const std::vector<double>& eta,
                              const std::vector<double>& initial_states = {});

/// Fit errors as the paper reports them (§2.2.4): e_max/x_max in % and the mean of |e|.
struct FitErrors {
  double max_abs = 0.0;      ///< max |e|
  double max_percent = 0.0;  ///< 100 · max |e| / max |y|
  double mean_abs = 0.0;     ///< (1/T)∫|e| dt for uniform samples: the mean of |e|
  double rms = 0.0;          ///< sqrt(mean e²)
};
FitErrors fit_errors(const std::vector<double>& y, const Eigen::VectorXd& y_model);

struct PiFit {
  std::vector<double> thresholds;
  std::vector<double> weights;  ///< ≥ 0
  std::vector<double> eta;      ///< 1 for the classical operator
  double offset = 0.0;          ///< added constant (when fitted), any sign
  FitErrors errors;
  double residual_norm = 0.0;  ///< ‖y − y_model‖₂
};

/// Non-negative weights for given thresholds and η (all 1 = classical). `fit_offset` adds a
/// free constant (the paper's "adjustable offset" of its conventional model).
PiFit fit_pi_weights(const std::vector<double>& u, const std::vector<double>& y,
                     const std::vector<double>& thresholds, const std::vector<double>& eta,
                     bool fit_offset = false);

enum class EtaSearch {
  kCommon,       ///< one η for every operator (1-D search)
  kPerOperator,  ///< η_i per operator: coordinate descent from the best common η
};

struct EtaSearchOptions {
  double eta_min = 0.0;
  double eta_max = 4.0;
  int grid_points = 41;     ///< coarse grid before each local refinement (the optimiser layer)
  double tolerance = 1e-9;  ///< on η, of the local refinement
  int sweeps = 4;           ///< coordinate-descent sweeps (kPerOperator)
  bool fit_offset = false;
};

/// The modified PI operator: weights by NNLS inside an outer search over η minimising the
/// residual ‖y − A(η) w‖. Operators with r_i = 0 do not depend on η (η_i is reported as 1).
PiFit fit_modified_pi(const std::vector<double>& u, const std::vector<double>& y,
                      const std::vector<double>& thresholds, EtaSearch mode,
                      const EtaSearchOptions& options = {});

// ---- Reference curves of the memory_polynomial model. ----

struct ReferenceCurveFit {
  std::vector<double> ascending;   ///< coefficients in increasing powers
  std::vector<double> descending;  ///< coefficients in increasing powers
  double rms_ascending = 0.0;
  double rms_descending = 0.0;
};

/// Least-squares polynomials of `degree` through the rising samples (u increasing) and the
/// falling samples (u decreasing) of a major loop; samples of zero increment are skipped.
ReferenceCurveFit fit_reference_curves(const std::vector<double>& u, const std::vector<double>& y,
                                       int degree);

}  // namespace piezosim::hysteresis
