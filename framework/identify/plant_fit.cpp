#include "framework/identify/plant_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>

#include "framework/error.hpp"
#include "framework/identify/fit_scenario.hpp"
#include "framework/tune/optimizer.hpp"

namespace piezosim::identify {

namespace {

using Values = std::vector<std::pair<std::string, ParamValue>>;

/// A fitted quantity in physical units; the optimiser sees ξ ∈ [0, 1] (logarithmic between the
/// bounds for a scale such as ωn, linear otherwise), so every coordinate is of one size.
struct Variable {
  std::string name;
  std::string unit;
  double lower;
  double upper;
  double start;
  bool logarithmic;
  double scale_floor;  ///< the smallest |value| the relative sensitivity is taken against

  double physical(double xi) const {
    return logarithmic ? lower * std::pow(upper / lower, xi) : lower + xi * (upper - lower);
  }
  double coordinate(double x) const {
    const double c =
        logarithmic ? std::log(x / lower) / std::log(upper / lower) : (x - lower) / (upper - lower);
    return std::clamp(c, 0.0, 1.0);
  }
};

/// A model to fit: the block, its variables, and the block parameters of a point.
struct Model {
  std::string type;
  std::vector<Variable> variables;
  std::function<Values(const std::vector<double>&)> params;
};

[[noreturn]] void fail(const LoggedPair& pair, std::string what, std::string hint = {}) {
  throw UserError(SourceLocation{pair.file, 0, 0}, std::move(what), std::move(hint));
}

struct Window {
  std::size_t first = 0;
  std::size_t last = 0;  ///< inclusive
  double dt = 0.0;       ///< the record's sample period
  double length = 0.0;   ///< s, of the whole record
};

Window window_of(const LoggedPair& pair, double from, double to) {
  Window w;
  const std::size_t n = pair.t.size();
  while (w.first < n && pair.t[w.first] < from) ++w.first;
  w.last = n - 1;
  while (w.last > w.first && pair.t[w.last] > to) --w.last;
  w.dt = (pair.t.back() - pair.t.front()) / static_cast<double>(n - 1);
  w.length = pair.t.back() - pair.t.front();
  return w;
}

/// The least-squares ARX(order, order) model y_k + Σ a_i y_{k−i} = Σ b_i u_{k−i} of the window:
/// its continuous poles s = ln z / Δt (unstable ones mirrored into the left half plane) and its
/// static gain Σb / (1 + Σa). A start point, not the fit.
struct ArxEstimate {
  std::vector<std::complex<double>> poles;
  double gain = 0.0;
  bool ok = false;
};

ArxEstimate arx_estimate(const LoggedPair& pair, const Window& w, int order) {
  ArxEstimate est;
  const auto n = static_cast<Eigen::Index>(order);
  const auto first = static_cast<Eigen::Index>(w.first) + n;
  const auto rows = static_cast<Eigen::Index>(w.last) + 1 - first;
  if (rows < 4 * n) return est;
  Eigen::MatrixXd phi(rows, 2 * n);
  Eigen::VectorXd target(rows);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const auto k = static_cast<std::size_t>(first + r);
    target(r) = pair.y[k];
    for (Eigen::Index i = 0; i < n; ++i) {
      phi(r, i) = -pair.y[k - static_cast<std::size_t>(i) - 1];
      phi(r, n + i) = pair.u[k - static_cast<std::size_t>(i) - 1];
    }
  }
  const Eigen::VectorXd theta = phi.colPivHouseholderQr().solve(target);
  if (!theta.allFinite()) return est;
  // z^n + a1 z^{n−1} + … + an: the companion matrix's eigenvalues.
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) companion(0, i) = -theta(i);
  for (Eigen::Index i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  const Eigen::VectorXcd z = companion.eigenvalues();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (std::abs(z(i)) < 1e-12) return est;
    std::complex<double> s = std::log(z(i)) / w.dt;
    s.real(-std::max(std::abs(s.real()), 1e-6 / w.dt));
    est.poles.push_back(s);
  }
  const double den = 1.0 + theta.head(n).sum();
  if (std::abs(den) < 1e-12) return est;
  est.gain = theta.tail(n).sum() / den;
  est.ok = std::isfinite(est.gain) && est.gain != 0.0;
  return est;
}

/// The least-squares static gain y ≈ g·u, the start when the ARX estimate fails.
double plain_gain(const LoggedPair& pair, const Window& w) {
  double uu = 0.0, uy = 0.0;
  for (std::size_t k = w.first; k <= w.last; ++k) {
    uu += pair.u[k] * pair.u[k];
    uy += pair.u[k] * pair.y[k];
  }
  return uu > 0.0 && uy != 0.0 ? uy / uu : 1.0;
}

/// ωn from 2π/T to the Nyquist π/Δt: the frequencies the record can show.
struct Band {
  double low;
  double high;
};
Band band_of(const Window& w) {
  return {2.0 * std::numbers::pi / w.length, std::numbers::pi / w.dt};
}

/// Fits `model` to the pair: the layer minimises the mean square error (err.rms_error²: the
/// same minimiser as the RMS, and smooth there, as the model-building methods want), then the
/// conditioning is taken from the residual Jacobian at the optimum.
PlantFit run_fit(const LoggedPair& pair, const Model& model, const PlantFitOptions& options,
                 double from, double to) {
  const std::size_t nv = model.variables.size();
  std::vector<double> start(nv);
  for (std::size_t j = 0; j < nv; ++j) start[j] = model.variables[j].start;
  Parameters start_params;
  for (const auto& [name, value] : model.params(start)) start_params.set(name, value);
  FitScenario scenario(pair, model.type, start_params, from, to, options.hold_input);

  const auto physical = [&](const std::vector<double>& xi) {
    std::vector<double> x(nv);
    for (std::size_t j = 0; j < nv; ++j) x[j] = model.variables[j].physical(xi[j]);
    return x;
  };
  OptimizerProblem problem;
  // The mean square error relative to the output's: NLopt's tolerances then read alike for a
  // stage in µm and a plant in V.
  const double y_ms = scenario.output_scale() * scenario.output_scale();
  if (y_ms > 0.0) problem.objective_scale = y_ms;
  for (const Variable& v : model.variables) {
    problem.names.push_back(v.name);
    problem.lower.push_back(0.0);
    problem.upper.push_back(1.0);
    problem.start.push_back(v.coordinate(v.start));
  }
  problem.evaluate = [&](const std::vector<double>& xi, int /*worker*/) {
    Evaluation e;
    const double rms = scenario.rms_error(model.params(physical(xi)));
    e.ok = std::isfinite(rms);
    e.objective = rms * rms;
    e.status = e.ok ? "completed" : "failed";
    return e;
  };
  OptimizerOptions opt;
  opt.method = options.method;
  opt.max_evals = options.max_evals;
  opt.xtol_rel = options.xtol_rel;
  const OptimizerResult result = optimize(problem, opt);
  if (!result.found) {
    fail(pair, "no model of the search box could be run on the record",
         "check that --input drives --output and that the record is not all zeros");
  }

  PlantFit fit;
  fit.type = model.type;
  fit.start = start;
  fit.evaluations = result.evaluations;
  fit.return_code = result.return_code;
  for (const StartOutcome& s : result.starts) {
    if (s.start == 0) fit.algorithm = s.algorithm;
  }
  const std::vector<double> best = physical(result.best_x);
  fit.params = model.params(best);
  fit.rms_residual = std::sqrt(result.best_objective);

  // Conditioning: J_ij = ∂r_i/∂ln p_j by central differences (relative step 1e-4, far above the
  // solver's 1e-9 tolerance), r the residual at the sample times of the window.
  const std::vector<double> r0 = scenario.residuals(model.params(best));
  fit.samples = r0.size();
  double y2 = 0.0;
  std::size_t ny = 0;
  const Window w = window_of(pair, from, to);
  for (std::size_t k = w.first; k <= w.last; ++k, ++ny) y2 += pair.y[k] * pair.y[k];
  fit.output_rms = ny > 0 ? std::sqrt(y2 / static_cast<double>(ny)) : 0.0;
  const auto m = static_cast<Eigen::Index>(r0.size());
  Eigen::MatrixXd jac(m, static_cast<Eigen::Index>(nv));
  bool jacobian_ok = m > static_cast<Eigen::Index>(nv);
  for (std::size_t j = 0; j < nv && jacobian_ok; ++j) {
    const Variable& v = model.variables[j];
    const double scale = std::max(std::abs(best[j]), v.scale_floor);
    const double h = 1e-4 * scale;
    std::vector<double> plus = best, minus = best;
    plus[j] += h;
    minus[j] -= h;
    const std::vector<double> rp = scenario.residuals(model.params(plus));
    const std::vector<double> rm = scenario.residuals(model.params(minus));
    if (rp.size() != r0.size() || rm.size() != r0.size()) {
      jacobian_ok = false;
      break;
    }
    for (Eigen::Index i = 0; i < m; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      jac(i, static_cast<Eigen::Index>(j)) = (rp[ui] - rm[ui]) / (2.0 * h) * scale;
    }
  }
  fit.condition_number = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < nv; ++j) {
    const Variable& v = model.variables[j];
    fit.values.push_back({v.name, v.unit, best[j], 0.0, std::numeric_limits<double>::infinity()});
  }
  if (!jacobian_ok) return fit;
  const Eigen::MatrixXd jtj = jac.transpose() * jac;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(jtj);
  const double lmin = eig.eigenvalues().minCoeff();
  const double lmax = eig.eigenvalues().maxCoeff();
  if (lmin > 0.0) fit.condition_number = lmax / lmin;
  double rr = 0.0;
  for (const double e : r0) rr += e * e;
  const double dof = static_cast<double>(m) - static_cast<double>(nv);
  const double s2 = rr / dof;
  const double y_norm = fit.output_rms * std::sqrt(static_cast<double>(m));
  const Eigen::MatrixXd cov =
      lmin > 0.0
          ? Eigen::MatrixXd(jtj.ldlt().solve(Eigen::MatrixXd::Identity(jtj.rows(), jtj.cols())))
          : Eigen::MatrixXd();
  for (std::size_t j = 0; j < nv; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    FittedValue& fv = fit.values[j];
    fv.sensitivity = y_norm > 0.0 ? jac.col(jj).norm() / y_norm : 0.0;
    if (lmin > 0.0) fv.uncertainty = std::sqrt(std::max(s2 * cov(jj, jj), 0.0));
  }
  return fit;
}

double window_end(const LoggedPair& pair, const PlantFitOptions& o) {
  return o.to > o.from ? std::min(o.to, pair.t.back()) : pair.t.back();
}

void check_record(const LoggedPair& pair) {
  if (pair.t.size() < 8) {
    fail(pair, "the record has " + std::to_string(pair.t.size()) + " samples; a fit needs more",
         "log the response at a rate well above its bandwidth");
  }
  const auto [u_min, u_max] = std::minmax_element(pair.u.begin(), pair.u.end());
  if (!(*u_max > *u_min)) fail(pair, "the input " + pair.input + " is constant; nothing to fit");
}

}  // namespace

PlantFit fit_second_order(const LoggedPair& pair, const PlantFitOptions& options) {
  check_record(pair);
  const double to = window_end(pair, options);
  const Window w = window_of(pair, options.from, to);
  const Band band = band_of(w);
  double wn0 = std::sqrt(band.low * band.high);
  double zeta0 = 0.5;
  double gain0 = plain_gain(pair, w);
  const ArxEstimate arx = arx_estimate(pair, w, 2);
  if (arx.ok) {
    // s1·s2 = ωn², −(s1 + s2) = 2ζωn for a complex pair and for two real poles alike.
    const std::complex<double> prod = arx.poles[0] * arx.poles[1];
    const std::complex<double> sum = arx.poles[0] + arx.poles[1];
    if (prod.real() > 0.0) {
      wn0 = std::sqrt(prod.real());
      zeta0 = -sum.real() / (2.0 * wn0);
    }
    gain0 = arx.gain;
  }
  wn0 = std::clamp(wn0, band.low * 1.01, band.high * 0.99);
  zeta0 = std::clamp(zeta0, 1e-3, 5.0);
  const double g_lo = gain0 > 0.0 ? gain0 / 20.0 : gain0 * 20.0;
  const double g_hi = gain0 > 0.0 ? gain0 * 20.0 : gain0 / 20.0;
  Model model;
  model.type = "plant.second_order";
  model.variables = {{"wn", "rad/s", band.low, band.high, wn0, true, 0.0},
                     {"zeta", "1", 1e-4, 10.0, zeta0, true, 0.0},
                     {"gain", "m/V", g_lo, g_hi, gain0, false, 0.0}};
  model.params = [](const std::vector<double>& x) {
    return Values{{"wn", x[0]}, {"zeta", x[1]}, {"gain", x[2]}};
  };
  return run_fit(pair, model, options, options.from, to);
}

PlantFit fit_transfer_function(const LoggedPair& pair, int order, const PlantFitOptions& options) {
  check_record(pair);
  if (order < 1 || order > 8) {
    fail(pair, "--order must be from 1 to 8 (got " + std::to_string(order) + ")");
  }
  const double to = window_end(pair, options);
  const Window w = window_of(pair, options.from, to);
  const Band band = band_of(w);
  const int sections = order / 2;
  const bool real_pole = order % 2 == 1;
  // Start: the ARX poles, conjugate pairs and pairs of real poles as sections, an odd real pole
  // as the first-order factor.
  std::vector<double> wn(static_cast<std::size_t>(sections), std::sqrt(band.low * band.high));
  std::vector<double> zeta(static_cast<std::size_t>(sections), 0.5);
  double w0 = std::sqrt(band.low * band.high);
  double gain0 = plain_gain(pair, w);
  const ArxEstimate arx = arx_estimate(pair, w, order);
  if (arx.ok) {
    gain0 = arx.gain;
    std::vector<std::complex<double>> complex_poles;
    std::vector<double> real_poles;
    for (const auto& s : arx.poles) {
      if (std::abs(s.imag()) > 1e-9 * std::abs(s)) {
        if (s.imag() > 0.0) complex_poles.push_back(s);
      } else {
        real_poles.push_back(-s.real());
      }
    }
    std::sort(real_poles.begin(), real_poles.end());
    std::size_t next = 0;
    for (const auto& s : complex_poles) {
      if (next >= wn.size()) break;
      wn[next] = std::abs(s);
      zeta[next] = -s.real() / std::abs(s);
      ++next;
    }
    std::size_t ri = 0;
    if (real_pole && !real_poles.empty()) w0 = real_poles[ri++];
    for (; next < wn.size() && ri + 1 < real_poles.size(); ++next, ri += 2) {
      wn[next] = std::sqrt(real_poles[ri] * real_poles[ri + 1]);
      zeta[next] = (real_poles[ri] + real_poles[ri + 1]) / (2.0 * wn[next]);
    }
  }
  double log_mean = 0.0;
  Model model;
  model.type = "plant.transfer_function";
  for (int i = 0; i < sections; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const double wi = std::clamp(wn[si], band.low * 1.01, band.high * 0.99);
    log_mean += std::log(wi);
    const std::string k = std::to_string(i + 1);
    model.variables.push_back({"wn" + k, "rad/s", band.low, band.high, wi, true, 0.0});
    model.variables.push_back(
        {"zeta" + k, "1", 1e-4, 10.0, std::clamp(zeta[si], 1e-3, 5.0), true, 0.0});
  }
  if (real_pole) {
    const double wi = std::clamp(w0, band.low * 1.01, band.high * 0.99);
    log_mean += std::log(wi);
    model.variables.push_back({"w0", "rad/s", band.low, band.high, wi, true, 0.0});
  }
  const double w_ref = std::exp(log_mean / (sections + (real_pole ? 1 : 0)));
  const double c_bound = 20.0 * std::abs(gain0);
  for (int k = 0; k < order; ++k) {
    model.variables.push_back({"c" + std::to_string(k), "", -c_bound, c_bound, k == 0 ? gain0 : 0.0,
                               false, 1e-3 * std::abs(gain0)});
  }
  model.params = [sections, real_pole, order, w_ref](const std::vector<double>& x) {
    // den(s) = Π (s² + 2ζω s + ω²) (s + ω_0), descending powers.
    std::vector<double> den{1.0};
    const auto multiply = [&den](const std::vector<double>& f) {
      std::vector<double> out(den.size() + f.size() - 1, 0.0);
      for (std::size_t i = 0; i < den.size(); ++i) {
        for (std::size_t j = 0; j < f.size(); ++j) out[i + j] += den[i] * f[j];
      }
      den = std::move(out);
    };
    std::size_t j = 0;
    for (int i = 0; i < sections; ++i, j += 2) {
      multiply({1.0, 2.0 * x[j + 1] * x[j], x[j] * x[j]});
    }
    if (real_pole) multiply({1.0, x[j++]});
    // num(s) = den(0)·Σ c_k (s/ω_ref)^k, descending powers: degree order − 1.
    const double d0 = den.back();
    std::vector<double> num(static_cast<std::size_t>(order));
    for (int k = 0; k < order; ++k) {
      num[static_cast<std::size_t>(order - 1 - k)] =
          d0 * x[j + static_cast<std::size_t>(k)] / std::pow(w_ref, k);
    }
    return Values{{"num", num}, {"den", den}};
  };
  return run_fit(pair, model, options, options.from, to);
}

}  // namespace piezosim::identify
