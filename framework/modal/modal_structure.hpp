// What a structural block (plant.rod, plant.stepped_beam) tells `piezosim modal` and
// `piezosim mass-from-shift` besides being a Block: its modes.
#pragma once

#include <numbers>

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

/// The ModeTable of a mode set (RodModes, SteppedBeamModes: count(), omega(r), shape(r, x)),
/// sampled at `points` evenly spaced positions on [0, length].
template <class Modes>
ModeTable sample_modes(const Modes& modes, double length, int points) {
  ModeTable table;
  const int k = modes.count();
  table.frequencies.resize(k);
  table.x = Eigen::VectorXd::LinSpaced(points, 0.0, length);
  table.shapes.resize(k, points);
  for (int r = 0; r < k; ++r) {
    table.frequencies(r) = modes.omega(r) / (2.0 * std::numbers::pi);
    for (int j = 0; j < points; ++j) table.shapes(r, j) = modes.shape(r, table.x(j));
  }
  return table;
}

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
