#include "blocks/hysteresis/pi_identification.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "blocks/hysteresis/play_operator.hpp"
#include "framework/tune/optimizer.hpp"

namespace piezosim::hysteresis {

namespace {

/// The subproblem solver of the active-set method: least squares on the passive variables.
using PassiveSolver = std::function<Eigen::VectorXd(const std::vector<int>& passive)>;
/// The negative gradient w = Aᵀ(b − A x).
using Gradient = std::function<Eigen::VectorXd(const Eigen::VectorXd& x)>;

NnlsResult lawson_hanson(int n, const PassiveSolver& solve, const Gradient& gradient,
                         double tolerance, int max_iterations) {
  NnlsResult r;
  r.x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(static_cast<std::size_t>(n), false);
  const int budget = max_iterations > 0 ? max_iterations : 3 * std::max(n, 1);
  Eigen::VectorXd w = gradient(r.x);
  std::vector<bool> blocked(static_cast<std::size_t>(n), false);  // per outer step
  while (true) {
    // The active variable with the largest gradient (KKT: all w_j ≤ tol for active j).
    int j = -1;
    double w_max = tolerance;
    for (int i = 0; i < n; ++i) {
      if (!passive[static_cast<std::size_t>(i)] && !blocked[static_cast<std::size_t>(i)] &&
          w[i] > w_max) {
        j = i;
        w_max = w[i];
      }
    }
    if (j < 0) {
      // KKT holds; candidates blocked by rounding are within rounding of optimal.
      r.converged = true;
      break;
    }
    if (r.iterations >= budget) break;
    ++r.iterations;
    passive[static_cast<std::size_t>(j)] = true;
    bool first = true;
    while (true) {
      std::vector<int> p;
      for (int i = 0; i < n; ++i) {
        if (passive[static_cast<std::size_t>(i)]) p.push_back(i);
      }
      const Eigen::VectorXd s_p = solve(p);
      Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
      for (std::size_t k = 0; k < p.size(); ++k) s[p[k]] = s_p[static_cast<Eigen::Index>(k)];
      if (first && s[j] <= 0.0) {
        // Rounding made the released variable infeasible at once: keep it at zero and look for
        // another candidate (the classical guard against cycling).
        passive[static_cast<std::size_t>(j)] = false;
        blocked[static_cast<std::size_t>(j)] = true;
        --r.iterations;
        break;
      }
      first = false;
      bool feasible = true;
      for (int i : p) feasible = feasible && s[i] > 0.0;
      if (feasible) {
        r.x = s;
        std::fill(blocked.begin(), blocked.end(), false);
        break;
      }
      // Step from x toward s until the first passive variable reaches zero.
      double alpha = 1.0;
      int hit = -1;
      for (int i : p) {
        if (s[i] <= 0.0) {
          const double a = r.x[i] / (r.x[i] - s[i]);
          if (a < alpha) {
            alpha = a;
            hit = i;
          }
        }
      }
      r.x += alpha * (s - r.x);
      if (hit >= 0) r.x[hit] = 0.0;
      for (int i : p) {
        if (r.x[i] <= 0.0) {
          r.x[i] = 0.0;
          passive[static_cast<std::size_t>(i)] = false;
        }
      }
    }
    w = gradient(r.x);
  }
  return r;
}

double default_tolerance(double a_norm, double b_norm, int m, int n) {
  return 10.0 * std::numeric_limits<double>::epsilon() * std::max(a_norm, 1e-300) *
         std::max(b_norm, 1e-300) * std::max(m, n);
}

}  // namespace

NnlsResult nnls(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, double tolerance,
                int max_iterations) {
  const int n = static_cast<int>(a.cols());
  const double tol =
      tolerance > 0.0 ? tolerance
                      : default_tolerance(a.cwiseAbs().colwise().sum().maxCoeff(),
                                          b.cwiseAbs().maxCoeff(), static_cast<int>(a.rows()), n);
  const PassiveSolver solve = [&](const std::vector<int>& p) {
    Eigen::MatrixXd ap(a.rows(), static_cast<Eigen::Index>(p.size()));
    for (std::size_t k = 0; k < p.size(); ++k) ap.col(static_cast<Eigen::Index>(k)) = a.col(p[k]);
    return Eigen::VectorXd(ap.colPivHouseholderQr().solve(b));
  };
  const Gradient gradient = [&](const Eigen::VectorXd& x) {
    return Eigen::VectorXd(a.transpose() * (b - a * x));
  };
  NnlsResult r = n > 0 ? lawson_hanson(n, solve, gradient, tol, max_iterations) : NnlsResult{};
  if (n == 0) r.converged = true;
  r.residual_norm = (a * r.x - b).norm();
  return r;
}

NnlsResult nnls_normal(const Eigen::MatrixXd& g, const Eigen::VectorXd& h, double b_norm2,
                       double tolerance, int max_iterations) {
  const int n = static_cast<int>(g.cols());
  const double tol = tolerance > 0.0
                         ? tolerance
                         : 10.0 * std::numeric_limits<double>::epsilon() *
                               std::max(g.cwiseAbs().colwise().sum().maxCoeff(), 1e-300) * n;
  const PassiveSolver solve = [&](const std::vector<int>& p) {
    const auto k = static_cast<Eigen::Index>(p.size());
    Eigen::MatrixXd gp(k, k);
    Eigen::VectorXd hp(k);
    for (Eigen::Index r = 0; r < k; ++r) {
      hp[r] = h[p[static_cast<std::size_t>(r)]];
      for (Eigen::Index c = 0; c < k; ++c) {
        gp(r, c) = g(p[static_cast<std::size_t>(r)], p[static_cast<std::size_t>(c)]);
      }
    }
    return Eigen::VectorXd(gp.ldlt().solve(hp));
  };
  const Gradient gradient = [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(h - g * x); };
  NnlsResult r = lawson_hanson(n, solve, gradient, tol, max_iterations);
  r.residual_norm = std::sqrt(std::max(0.0, b_norm2 - 2.0 * h.dot(r.x) + r.x.dot(g * r.x)));
  return r;
}

Eigen::MatrixXd pi_regressors(const std::vector<double>& u, const std::vector<double>& thresholds,
                              const std::vector<double>& eta,
                              const std::vector<double>& initial_states) {
  const auto m = static_cast<Eigen::Index>(u.size());
  const auto n = static_cast<Eigen::Index>(thresholds.size());
  if (eta.size() != thresholds.size() ||
      (!initial_states.empty() && initial_states.size() != thresholds.size())) {
    throw std::invalid_argument("pi_regressors: eta/initial_states must match thresholds");
  }
  Eigen::MatrixXd a(m, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto si = static_cast<std::size_t>(i);
    double z = initial_states.empty() ? 0.0 : initial_states[si];
    for (Eigen::Index k = 0; k < m; ++k) {
      z = modified_play(u[static_cast<std::size_t>(k)], thresholds[si], eta[si], z);
      a(k, i) = z;
    }
  }
  return a;
}

FitErrors fit_errors(const std::vector<double>& y, const Eigen::VectorXd& y_model) {
  FitErrors e;
  double y_max = 0.0, sum_abs = 0.0, sum_sq = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double d = std::abs(y[k] - y_model[static_cast<Eigen::Index>(k)]);
    e.max_abs = std::max(e.max_abs, d);
    y_max = std::max(y_max, std::abs(y[k]));
    sum_abs += d;
    sum_sq += d * d;
  }
  const double n = std::max<double>(1.0, static_cast<double>(y.size()));
  e.mean_abs = sum_abs / n;
  e.rms = std::sqrt(sum_sq / n);
  e.max_percent = y_max > 0.0 ? 100.0 * e.max_abs / y_max : 0.0;
  return e;
}

namespace {

Eigen::VectorXd to_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

/// NNLS for y ≈ A w (+ c): the free offset c is eliminated by centring the columns and y
/// (c = ȳ − ā·w), which keeps the problem a plain NNLS.
struct WeightSolve {
  Eigen::VectorXd w;
  double offset = 0.0;
  double residual = 0.0;
};

WeightSolve solve_weights(const Eigen::MatrixXd& a, const Eigen::VectorXd& y, bool fit_offset,
                          bool normal_equations) {
  WeightSolve s;
  Eigen::MatrixXd ac = a;
  Eigen::VectorXd yc = y;
  Eigen::RowVectorXd mean_a = Eigen::RowVectorXd::Zero(a.cols());
  double mean_y = 0.0;
  if (fit_offset) {
    mean_a = a.colwise().mean();
    mean_y = y.mean();
    ac.rowwise() -= mean_a;
    yc.array() -= mean_y;
  }
  if (normal_equations) {
    const Eigen::MatrixXd g = ac.transpose() * ac;
    const Eigen::VectorXd h = ac.transpose() * yc;
    s.w = nnls_normal(g, h, yc.squaredNorm()).x;
  } else {
    s.w = nnls(ac, yc).x;
  }
  s.offset = fit_offset ? mean_y - mean_a.dot(s.w) : 0.0;
  s.residual = (ac * s.w - yc).norm();
  return s;
}

PiFit make_fit(const std::vector<double>& u, const std::vector<double>& y,
               const std::vector<double>& thresholds, const std::vector<double>& eta,
               bool fit_offset) {
  const Eigen::MatrixXd a = pi_regressors(u, thresholds, eta);
  const Eigen::VectorXd yv = to_vector(y);
  const WeightSolve s = solve_weights(a, yv, fit_offset, /*normal_equations=*/false);
  PiFit f;
  f.thresholds = thresholds;
  f.eta = eta;
  f.weights.assign(s.w.data(), s.w.data() + s.w.size());
  f.offset = s.offset;
  const Eigen::VectorXd model = (a * s.w).array() + s.offset;
  f.errors = fit_errors(y, model);
  f.residual_norm = (model - yv).norm();
  return f;
}

/// Minimises f on [lo, hi]: the best of a uniform grid (the bounds included: the conventional
/// operator, η = 0, is a bound), then the optimiser layer's local method
/// (framework/tune/optimizer.hpp) on the two grid cells around it, down to `tolerance` on η.
/// Returns the argument.
double minimise_1d(const std::function<double(double)>& f, double lo, double hi, int grid,
                   double tolerance) {
  grid = std::max(grid, 3);
  double best_x = lo, best_f = std::numeric_limits<double>::infinity();
  int best_k = 0;
  for (int k = 0; k < grid; ++k) {
    const double x = lo + (hi - lo) * k / (grid - 1);
    const double fx = f(x);
    if (fx < best_f) {
      best_f = fx;
      best_x = x;
      best_k = k;
    }
  }
  OptimizerProblem problem;
  problem.names = {"eta"};
  problem.lower = {lo + (hi - lo) * std::max(best_k - 1, 0) / (grid - 1)};
  problem.upper = {lo + (hi - lo) * std::min(best_k + 1, grid - 1) / (grid - 1)};
  problem.start = {best_x};
  problem.evaluate = [&f](const std::vector<double>& x, int /*worker*/) {
    Evaluation e;
    e.objective = f(x[0]);
    e.ok = std::isfinite(e.objective);
    return e;
  };
  OptimizerOptions local;
  local.method = "local";
  local.max_evals = 400;
  local.xtol_rel = std::max(tolerance / std::max(std::abs(best_x), 1e-3), 1e-15);
  const OptimizerResult fine = optimize(problem, local);
  return fine.found && fine.best_objective <= best_f ? fine.best_x[0] : best_x;
}

/// The joint refinement of every free η (r_i ≠ 0) after the coordinate search: the coordinates
/// are coupled through the shared weight fit, so all η move together, on the optimiser layer's
/// bounded local method LN_BOBYQA (framework/tune/optimizer.hpp) within [eta_min, eta_max].
/// The weights and the offset are not variables of the search: at each η they are the NNLS
/// solution (variable projection), so the layer minimises ‖y − A(η) w*(η) − c*(η)‖² over η
/// alone, a smooth function wherever the set of zero weights does not change. Returns the
/// refined η (the start when the layer finds nothing better).
std::vector<double> refine_eta(const std::vector<double>& u, const Eigen::VectorXd& y,
                               const std::vector<double>& thresholds, std::vector<double> eta,
                               const EtaSearchOptions& options) {
  std::vector<std::size_t> free_eta;
  for (std::size_t i = 0; i < thresholds.size(); ++i) {
    if (thresholds[i] != 0.0) free_eta.push_back(i);
  }
  if (free_eta.empty() || !(options.eta_max > options.eta_min)) return eta;
  OptimizerProblem problem;
  for (const std::size_t i : free_eta) {
    problem.names.push_back("eta_" + std::to_string(i));
    problem.lower.push_back(options.eta_min);
    problem.upper.push_back(options.eta_max);
    problem.start.push_back(eta[i]);
  }
  const auto residual2 = [&](const std::vector<double>& e) {
    const WeightSolve ws = solve_weights(pi_regressors(u, thresholds, e), y, options.fit_offset,
                                         /*normal_equations=*/true);
    return ws.residual * ws.residual;
  };
  const double start = residual2(eta);
  if (!(start > 0.0)) return eta;  // already exact
  problem.objective_scale = start;
  std::vector<double> trial = eta;
  problem.evaluate = [&](const std::vector<double>& x, int /*worker*/) {
    for (std::size_t k = 0; k < free_eta.size(); ++k) trial[free_eta[k]] = x[k];
    Evaluation e;
    e.objective = residual2(trial);
    e.ok = std::isfinite(e.objective);
    return e;
  };
  OptimizerOptions local;
  local.method = "LN_BOBYQA";
  local.max_evals = 200 * static_cast<int>(free_eta.size() + 1);
  local.xtol_rel = 1e-12;
  const OptimizerResult fine = optimize(problem, local);
  if (fine.found && fine.best_objective < start) {
    for (std::size_t k = 0; k < free_eta.size(); ++k) eta[free_eta[k]] = fine.best_x[k];
  }
  return eta;
}

}  // namespace

PiFit fit_pi_weights(const std::vector<double>& u, const std::vector<double>& y,
                     const std::vector<double>& thresholds, const std::vector<double>& eta,
                     bool fit_offset) {
  if (u.size() != y.size()) throw std::invalid_argument("fit_pi_weights: u and y differ in length");
  return make_fit(u, y, thresholds, eta, fit_offset);
}

PiFit fit_modified_pi(const std::vector<double>& u, const std::vector<double>& y,
                      const std::vector<double>& thresholds, EtaSearch mode,
                      const EtaSearchOptions& options) {
  if (u.size() != y.size())
    throw std::invalid_argument("fit_modified_pi: u and y differ in length");
  const std::size_t n = thresholds.size();
  const Eigen::VectorXd yv = to_vector(y);
  std::vector<double> eta(n, 1.0);
  // Residual of the weight fit for a given η vector, on the normal equations (fast).
  Eigen::MatrixXd a = pi_regressors(u, thresholds, eta);
  const auto residual = [&](const Eigen::MatrixXd& regressors) {
    return solve_weights(regressors, yv, options.fit_offset, /*normal_equations=*/true).residual;
  };
  // Common η.
  const auto common = [&](double e) {
    std::vector<double> all(n, e);
    for (std::size_t i = 0; i < n; ++i) all[i] = thresholds[i] == 0.0 ? 1.0 : e;
    return all;
  };
  const double eta_common =
      minimise_1d([&](double e) { return residual(pi_regressors(u, thresholds, common(e))); },
                  options.eta_min, options.eta_max, options.grid_points, options.tolerance);
  eta = common(eta_common);
  if (mode == EtaSearch::kPerOperator) {
    a = pi_regressors(u, thresholds, eta);
    for (int sweep = 0; sweep < options.sweeps; ++sweep) {
      for (std::size_t i = 0; i < n; ++i) {
        if (thresholds[i] == 0.0) continue;
        const auto column = [&](double e) {
          Eigen::VectorXd col(static_cast<Eigen::Index>(u.size()));
          double z = 0.0;
          for (std::size_t k = 0; k < u.size(); ++k) {
            z = modified_play(u[k], thresholds[i], e, z);
            col[static_cast<Eigen::Index>(k)] = z;
          }
          return col;
        };
        const auto ci = static_cast<Eigen::Index>(i);
        const double best = minimise_1d(
            [&](double e) {
              a.col(ci) = column(e);
              return residual(a);
            },
            options.eta_min, options.eta_max, options.grid_points, options.tolerance);
        eta[i] = best;
        a.col(ci) = column(best);
      }
    }
    // The coordinates are coupled: finish with a joint refinement of every η on the layer.
    eta = refine_eta(u, yv, thresholds, eta, options);
  }
  return make_fit(u, y, thresholds, eta, options.fit_offset);
}

ReferenceCurveFit fit_reference_curves(const std::vector<double>& u, const std::vector<double>& y,
                                       int degree) {
  if (u.size() != y.size()) {
    throw std::invalid_argument("fit_reference_curves: u and y differ in length");
  }
  if (degree < 0) throw std::invalid_argument("fit_reference_curves: degree must be >= 0");
  ReferenceCurveFit fit;
  for (int dir : {+1, -1}) {
    std::vector<std::size_t> rows;
    for (std::size_t k = 1; k < u.size(); ++k) {
      const double du = u[k] - u[k - 1];
      if ((dir > 0 && du > 0) || (dir < 0 && du < 0)) rows.push_back(k);
    }
    Eigen::MatrixXd v(static_cast<Eigen::Index>(rows.size()), degree + 1);
    Eigen::VectorXd x(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t r = 0; r < rows.size(); ++r) {
      double p = 1.0;
      for (int c = 0; c <= degree; ++c) {
        v(static_cast<Eigen::Index>(r), c) = p;
        p *= u[rows[r]];
      }
      x[static_cast<Eigen::Index>(r)] = y[rows[r]];
    }
    const Eigen::VectorXd coef = v.colPivHouseholderQr().solve(x);
    const double rms =
        rows.empty() ? 0.0 : (v * coef - x).norm() / std::sqrt(static_cast<double>(rows.size()));
    std::vector<double> c(coef.data(), coef.data() + coef.size());
    if (dir > 0) {
      fit.ascending = c;
      fit.rms_ascending = rms;
    } else {
      fit.descending = c;
      fit.rms_descending = rms;
    }
  }
  return fit;
}

}  // namespace piezosim::hysteresis
