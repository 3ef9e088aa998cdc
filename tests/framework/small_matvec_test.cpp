#include "framework/small_matvec.hpp"

#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

namespace {

/// y = M v by the definition: Σⱼ column_j·v_j from zero, j ascending (small_matvec.hpp).
Eigen::VectorXd reference(const Eigen::MatrixXd& m, const Eigen::VectorXd& v) {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m.rows());
  for (Eigen::Index j = 0; j < m.cols(); ++j) y += m.col(j) * v(j);
  return y;
}

}  // namespace

TEST_CASE("small_matvec::multiply equals the column sums bit for bit on random sizes") {
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> value(-10.0, 10.0);
  // Every fixed case (1×2, 2×3, 2×4, 3×4, 4×5), every row count with a kernel (1–12), and the
  // generic loop beyond it (13–20 rows, 16+ columns).
  for (int n = 1; n <= 20; ++n) {
    for (int cols = 1; cols <= 18; ++cols) {
      Eigen::MatrixXd m(n, cols);
      Eigen::VectorXd v(cols);
      for (Eigen::Index k = 0; k < m.size(); ++k) m.data()[k] = value(rng);
      for (Eigen::Index k = 0; k < v.size(); ++k) v(k) = value(rng);
      std::vector<double> y(static_cast<std::size_t>(n), -1.0);
      piezosim::small_matvec::multiply(n, cols, m.data(), v.data(), y.data());
      const Eigen::VectorXd expected = reference(m, v);
      const Eigen::VectorXd eigen = m * v;
      CAPTURE(n);
      CAPTURE(cols);
      for (int i = 0; i < n; ++i) {
        CHECK(y[static_cast<std::size_t>(i)] == expected(i));
        CHECK(y[static_cast<std::size_t>(i)] == doctest::Approx(eigen(i)).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("small_matvec::multiply_fixed equals multiply") {
  const Eigen::MatrixXd m =
      (Eigen::MatrixXd(3, 4) << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12).finished();
  const Eigen::VectorXd v = (Eigen::VectorXd(4) << 1, -1, 0.5, 2).finished();
  double fixed[3] = {};
  double dynamic[3] = {};
  piezosim::small_matvec::multiply_fixed<3, 4>(m.data(), v.data(), fixed);
  piezosim::small_matvec::multiply(3, 4, m.data(), v.data(), dynamic);
  // Row 0: 1 − 2 + 1.5 + 8 = 8.5; row 1: 5 − 6 + 3.5 + 16 = 18.5; row 2: 9 − 10 + 5.5 + 24.
  CHECK(fixed[0] == 8.5);
  CHECK(fixed[1] == 18.5);
  CHECK(fixed[2] == 28.5);
  for (int i = 0; i < 3; ++i) CHECK(dynamic[i] == fixed[i]);
}
