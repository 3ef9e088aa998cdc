// What a structural block (plant.rod, plant.stepped_beam) tells `piezosim modal` and
// `piezosim mass-from-shift` besides being a Block: its modes.
#pragma once

#include <Eigen/Dense>

#include "framework/modal/modal_state_space.hpp"
#include "framework/modal/stepped_beam.hpp"

namespace piezosim::modal {

/// Undamped natural frequencies and mass-normalised shapes sampled along the structure.
struct ModeTable {
  Eigen::VectorXd frequencies;  ///< f_r = ω_r / 2π, Hz (k)
  Eigen::VectorXd x;            ///< sample positions from the fixed end, m (points)
  Eigen::MatrixXd shapes;       ///< φ_r(x_j), modes × points
};

class ModalStructure {
 public:
  virtual ~ModalStructure() = default;
  /// The kept modes, shapes sampled at `points` equally spaced positions (points ≥ 2).
  virtual ModeTable mode_table(int points) const = 0;
  /// The k-mode model the block integrates.
  virtual const ModalModel& modal_model() const = 0;
  /// A stepped beam's modes (nullptr for other structures), for `mass-from-shift`.
  virtual const SteppedBeamModes* beam_modes() const { return nullptr; }
  /// Whether the masses are absolute (kg/m) or only relative (a ratio-form stepped beam).
  virtual bool absolute_masses() const { return true; }
};

}  // namespace piezosim::modal
