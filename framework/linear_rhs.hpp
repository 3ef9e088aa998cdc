// dx/dt = A x + B u of a linear block with continuous state, in the form an integrator calls at
// every stage: one small product [A B]·[x; u] (framework/small_matvec.hpp) up to kMaxGathered
// states plus inputs, Eigen's product beyond. plant.state_space, plant.rod and
// plant.stepped_beam evaluate their derivatives through it and hand A, B to the engine's exact
// discretisation (Block::linear_dynamics) from it.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <utility>

#include "framework/small_matvec.hpp"

namespace piezosim {

class LinearRhs {
 public:
  LinearRhs() = default;
  LinearRhs(Eigen::MatrixXd a, Eigen::MatrixXd b) : a_(std::move(a)), b_(std::move(b)) {
    ab_.resize(a_.rows(), a_.cols() + b_.cols());
    ab_ << a_, b_;
  }

  const Eigen::MatrixXd& a() const { return a_; }
  const Eigen::MatrixXd& b() const { return b_; }
  int states() const { return static_cast<int>(a_.rows()); }
  int inputs() const { return static_cast<int>(b_.cols()); }

  /// dxdt = A x + B u: `x` has states() values, `u` inputs().
  void evaluate(const double* x, const double* u, double* dxdt) const {
    const int n = states();
    const int m = inputs();
    if (n + m <= kMaxGathered) {
      // One small product (an integrator calls this at every stage: W3's ERKStep 49 000 times,
      // where Eigen's dynamic-size product took 520 instructions, this 270).
      double xu[kMaxGathered];
      std::copy_n(x, n, xu);
      std::copy_n(u, m, xu + n);
      small_matvec::multiply(n, n + m, ab_.data(), xu, dxdt);
      return;
    }
    Eigen::Map<Eigen::VectorXd> dx(dxdt, n);
    dx.noalias() = a_ * Eigen::Map<const Eigen::VectorXd>(x, n);
    dx.noalias() += b_ * Eigen::Map<const Eigen::VectorXd>(u, m);
  }

  /// Block::linear_dynamics of the block that owns it.
  bool write(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const {
    *a = a_;
    *b = b_;
    return true;
  }

  static constexpr int kMaxGathered = 32;

 private:
  Eigen::MatrixXd a_;
  Eigen::MatrixXd b_;
  Eigen::MatrixXd ab_;  // [A B], column-major as Eigen stores it
};

}  // namespace piezosim
