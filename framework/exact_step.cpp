#include "framework/exact_step.hpp"

#include <unsupported/Eigen/MatrixFunctions>

namespace piezosim {

ExactLinearStep::ExactLinearStep(Block& block) : block_(block) {
  block_.linear_dynamics(&a_, &b_);
  u_.resize(b_.cols());
  next_.resize(a_.rows());
}

const ExactLinearStep::Transition& ExactLinearStep::transition(std::int64_t ticks,
                                                               double seconds) {
  for (const Transition& tr : cache_) {
    if (tr.ticks == ticks) return tr;
  }
  const Eigen::Index n = a_.rows(), m = b_.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = a_ * seconds;
  augmented.topRightCorner(n, m) = b_ * seconds;
  const Eigen::MatrixXd e = augmented.exp();
  cache_.push_back(Transition{ticks, e.topLeftCorner(n, n), e.topRightCorner(n, m)});
  return cache_.back();
}

void ExactLinearStep::advance(double* x, std::int64_t ticks, double seconds) {
  const Transition& tr = transition(ticks, seconds);
  Eigen::Index k = 0;
  for (std::size_t p = 0; p < block_.inputs().size(); ++p) {
    const auto& port = block_.inputs()[p];
    for (int i = 0; i < port.width; ++i) u_(k++) = port.data[i];
  }
  Eigen::Map<Eigen::VectorXd> state(x + block_.state_offset(), a_.rows());
  next_.noalias() = tr.phi * state;
  next_.noalias() += tr.gamma * u_;
  state = next_;
}

}  // namespace piezosim
