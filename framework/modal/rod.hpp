// Longitudinal modes of a rod fixed at x = 0 with a mass, spring and damper at x = L
// (Chapter 5, §5.2–5.4, Appendix A).
#pragma once

#include <vector>

#include "framework/modal/modal_state_space.hpp"

namespace piezosim::modal {

/// The rod of Fig. 5.1. ρ of the dissertation is the mass per length ρ_l = density × area
/// (ERRATA item 9).
struct RodProperties {
  double length = 0.0;               ///< L, m
  double mass_per_length = 0.0;      ///< ρ_l = ρA, kg/m
  double axial_rigidity = 0.0;       ///< EA, N
  double tip_mass = 0.0;             ///< m, kg
  double tip_stiffness = 0.0;        ///< k, N/m
  double tip_damping = 0.0;          ///< C, N·s/m
  double distributed_damping = 0.0;  ///< B, N·s/m²
};

/// The first `count` modes of a rod: roots β_r of (5.13) and the mass-normalised shapes
/// φ_r(x) = C_r sin β_r x of (5.14)–(5.16).
class RodModes {
 public:
  RodModes(const RodProperties& rod, int count);

  int count() const { return static_cast<int>(beta_.size()); }
  const RodProperties& rod() const { return rod_; }
  /// β_r, 1/m, and ω_r = β_r √(EA/ρ_l), rad/s (Eq. 5.9).
  double beta(int r) const { return beta_[static_cast<std::size_t>(r)]; }
  double omega(int r) const;
  /// φ_r(x) and φ_r'(x), mass-normalised by (5.15).
  double shape(int r, double x) const;
  double slope(int r, double x) const;
  /// ∫₀ᴸ φ_r φ_s dx in closed form (for d_rs, Eq. 5.25, and the checks of 5.15 / 5.22).
  double overlap(int r, int s) const;
  /// ∫₀ᴸ φ_r' φ_s' dx in closed form.
  double slope_overlap(int r, int s) const;

  /// The k-mode state space (5.24)–(5.30): input the tip force f, output the tip displacement,
  /// damping d_rs = B ∫φ_rφ_s + C φ_r(L)φ_s(L) in full (Eq. 5.25).
  ModalModel model() const;

 private:
  RodProperties rod_;
  std::vector<double> beta_;
  std::vector<double> amplitude_;  // C_r of (5.16)
};

}  // namespace piezosim::modal
