// ODEs with known solutions for the solver tests, and small helpers to build integrators.
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

#include "solvers/integrator.hpp"

namespace piezosim::testing {

/// An OdeProblem made of two functions (roots optional).
class LambdaProblem : public OdeProblem {
 public:
  using Rhs = std::function<void(double, const double*, double*, Partition)>;
  using Roots = std::function<void(double, const double*, double*)>;

  explicit LambdaProblem(Rhs rhs, Roots roots = {})
      : rhs_(std::move(rhs)), roots_(std::move(roots)) {}
  void rhs(double t, const double* x, double* dxdt, Partition part) override {
    ++rhs_calls;
    rhs_(t, x, dxdt, part);
  }
  void roots(double t, const double* x, double* g) override { roots_(t, x, g); }

  long rhs_calls = 0;

 private:
  Rhs rhs_;
  Roots roots_;
};

/// x'' = -ω² x as x' = v (slow partition), v' = -ω² x (fast partition).
class Oscillator : public OdeProblem {
 public:
  explicit Oscillator(double omega) : omega_(omega) {}
  void rhs(double, const double* x, double* dxdt, Partition part) override {
    dxdt[0] = part == Partition::kFast ? 0.0 : x[1];
    dxdt[1] = part == Partition::kSlow ? 0.0 : -omega_ * omega_ * x[0];
  }
  void roots(double, const double* x, double* g) override { g[0] = x[0]; }

  /// Exact (x, v) at t from x(0) = x0, v(0) = v0.
  std::vector<double> exact(double t, double x0, double v0) const {
    const double c = std::cos(omega_ * t), s = std::sin(omega_ * t);
    return {x0 * c + v0 / omega_ * s, -x0 * omega_ * s + v0 * c};
  }

 private:
  double omega_;
};

/// A ball dropped from `height`: x' = v, v' = -gravity; root function g = x (the floor).
class FallingBall : public OdeProblem {
 public:
  static constexpr double kGravity = 9.81;
  void rhs(double, const double* x, double* dxdt, Partition part) override {
    dxdt[0] = part == Partition::kFast ? 0.0 : x[1];
    dxdt[1] = part == Partition::kSlow ? 0.0 : -kGravity;
  }
  void roots(double, const double* x, double* g) override { g[0] = x[0]; }
};

/// Settings for `method` that reach ~1e-10 accuracy on the smooth test problems.
inline SolverSettings accurate_settings(const std::string& method) {
  SolverSettings s;
  s.method = method;
  s.rtol = 1e-10;
  s.atol = 1e-12;
  if (method == "rk4") s.max_step = 1e-3;
  if (method == "mri") s.max_step = 1e-3;
  return s;
}

inline const std::vector<std::string>& all_methods() {
  static const std::vector<std::string> methods{"erk", "ark", "mri", "rk4"};
  return methods;
}

/// Max-norm distance between a state and a reference, relative to the reference's max norm.
inline double relative_error(const double* x, const std::vector<double>& ref) {
  double diff = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    diff = std::max(diff, std::abs(x[i] - ref[i]));
    scale = std::max(scale, std::abs(ref[i]));
  }
  return diff / scale;
}

}  // namespace piezosim::testing
