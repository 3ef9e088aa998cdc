#include "framework/exact_step.hpp"

#include <unsupported/Eigen/MatrixFunctions>

namespace piezosim {

ExactLinearStep::ExactLinearStep(Block& block) : block_(block) {
  block_.linear_dynamics(&a_, &b_);
  n_ = static_cast<int>(a_.rows());
  m_ = static_cast<int>(b_.cols());
  xu_.assign(static_cast<std::size_t>(n_ + m_), 0.0);
  for (const auto& port : block_.inputs()) {
    for (int i = 0; i < port.width; ++i) u_sources_.push_back(port.data + i);
  }
}

const ExactLinearStep::Transition& ExactLinearStep::transition(std::int64_t ticks,
                                                               double seconds) {
  for (std::size_t k = 0; k < cache_.size(); ++k) {
    if (cache_[k].ticks == ticks) {
      last_ = k;
      return cache_[k];
    }
  }
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n_ + m_, n_ + m_);
  augmented.topLeftCorner(n_, n_) = a_ * seconds;
  augmented.topRightCorner(n_, m_) = b_ * seconds;
  const Eigen::MatrixXd e = augmented.exp();  // [Φ Γ; 0 I]
  Transition tr{ticks, std::vector<double>(static_cast<std::size_t>(n_ * (n_ + m_)))};
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_ + m_; ++j) tr.phi_gamma[static_cast<std::size_t>(i * (n_ + m_) + j)] = e(i, j);
  }
  cache_.push_back(std::move(tr));
  last_ = cache_.size() - 1;
  return cache_.back();
}

namespace {

/// state = [Φ Γ]·xu for compile-time sizes: fully unrolled.
template <int N, int Cols>
void multiply_fixed(const double* phi_gamma, const double* xu, double* state) {
  for (int i = 0; i < N; ++i) {
    double sum = 0.0;
    for (int j = 0; j < Cols; ++j) sum += phi_gamma[i * Cols + j] * xu[j];
    state[i] = sum;
  }
}

void multiply(int n, int cols, const double* phi_gamma, const double* xu, double* state) {
  // The shapes of the plant blocks (1–4 states, 1–2 inputs) get unrolled kernels.
  switch (n < 16 && cols < 16 ? n * 16 + cols : -1) {
    case 1 * 16 + 2: return multiply_fixed<1, 2>(phi_gamma, xu, state);
    case 2 * 16 + 3: return multiply_fixed<2, 3>(phi_gamma, xu, state);
    case 2 * 16 + 4: return multiply_fixed<2, 4>(phi_gamma, xu, state);
    case 3 * 16 + 4: return multiply_fixed<3, 4>(phi_gamma, xu, state);
    case 4 * 16 + 5: return multiply_fixed<4, 5>(phi_gamma, xu, state);
    default: break;
  }
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int j = 0; j < cols; ++j) sum += phi_gamma[i * cols + j] * xu[j];
    state[i] = sum;
  }
}

}  // namespace

void ExactLinearStep::apply(const Transition& tr, double* state) {
  double* xu = xu_.data();
  for (int i = 0; i < n_; ++i) xu[i] = state[i];
  for (int i = 0; i < m_; ++i) xu[n_ + i] = *u_sources_[static_cast<std::size_t>(i)];
  multiply(n_, n_ + m_, tr.phi_gamma.data(), xu, state);
}

}  // namespace piezosim
