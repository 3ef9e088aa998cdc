#include "framework/modal/modal_state_space.hpp"

namespace piezosim::modal {

Eigen::MatrixXd ModalModel::state_matrix() const {
  const Eigen::Index k = omega.size();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * k, 2 * k);
  // Eq. (5.29) with M = I (mass-normalised shapes, Eq. 5.15): −M⁻¹K = −Ω², −M⁻¹D = −D.
  a.topRightCorner(k, k).setIdentity();
  a.bottomLeftCorner(k, k) = (-omega.array().square()).matrix().asDiagonal();
  a.bottomRightCorner(k, k) = -damping;
  return a;
}

Eigen::MatrixXd ModalModel::input_matrix() const {
  const Eigen::Index k = omega.size();
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(2 * k, 1);
  b.bottomRows(k) = input;
  return b;
}

Eigen::RowVectorXd ModalModel::displacement_row() const {
  const Eigen::Index k = omega.size();
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(2 * k);
  c.head(k) = output.transpose();
  return c;
}

Eigen::RowVectorXd ModalModel::velocity_row() const {
  const Eigen::Index k = omega.size();
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(2 * k);
  c.tail(k) = output.transpose();
  return c;
}

}  // namespace piezosim::modal
