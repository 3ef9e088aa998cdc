#include "framework/balancing.hpp"

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace piezosim {

Eigen::VectorXd balancing_scale(Eigen::MatrixXd m) {
  const Eigen::Index n = m.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  for (bool changed = true; changed;) {
    changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0, r = 0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs(m(j, i));
        r += std::abs(m(i, j));
      }
      if (c == 0 || r == 0) continue;
      double f = 1;
      const double total = c + r;
      while (c < r / 2) {
        c *= 2;
        r /= 2;
        f *= 2;
      }
      while (c >= r * 2) {
        c /= 2;
        r *= 2;
        f /= 2;
      }
      if ((c + r) < 0.95 * total) {
        changed = true;
        d(i) *= f;
        m.row(i) /= f;
        m.col(i) *= f;
      }
    }
  }
  return d;
}

Eigen::MatrixXd balanced_exp(Eigen::MatrixXd m) {
  const Eigen::Index n = m.rows();
  const Eigen::VectorXd d = balancing_scale(m);
  for (Eigen::Index i = 0; i < n; ++i) {
    m.row(i) /= d(i);
    m.col(i) *= d(i);
  }
  Eigen::MatrixXd e = m.exp();  // e^{D⁻¹ M D}
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) e(i, j) *= d(i) / d(j);
  }
  return e;
}

}  // namespace piezosim
