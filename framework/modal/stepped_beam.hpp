// Transverse modes of a stepped Euler–Bernoulli beam of N uniform segments (Appendix B,
// Chapter 6), with classical end conditions and an optional tip mass (6.20)–(6.22).
#pragma once

#include <string>
#include <vector>

#include "framework/modal/modal_state_space.hpp"

namespace piezosim::modal {

enum class BeamEnd { kClamped, kPinned, kFree, kSliding };

/// "clamped", "pinned", "free", "sliding"; throws std::invalid_argument otherwise.
BeamEnd parse_beam_end(const std::string& name);
const char* beam_end_name(BeamEnd end);

/// Segment n spans x ∈ [l_{n−1}, l_n] from the left end (l_0 = 0).
struct SteppedBeamProperties {
  std::vector<double> lengths;            ///< h_n = l_n − l_{n−1}, m
  std::vector<double> mass_per_length;    ///< m_n, kg/m
  std::vector<double> flexural_rigidity;  ///< (EI)_n, N·m²
  BeamEnd left = BeamEnd::kClamped;       ///< end at x = 0
  BeamEnd right = BeamEnd::kFree;         ///< end at x = L
  double tip_mass = 0.0;                  ///< m_e at x = L, kg (Eqs. 6.20–6.22)

  double total_length() const;
};

/// The first `count` non-rigid modes: roots of det J(β) = 0 and the shapes normalised by
/// ∫ m φ_r φ_s dx + m_e φ_r(L) φ_s(L) = δ_rs (B.34, 6.20).
///
/// J is built from the boundary conditions and the continuity conditions (B.12)–(B.15) in local
/// coordinates ξ = x − l_{n−1} of each segment (ERRATA 17, 18), in the basis
/// (sin β_nξ, cos β_nξ, e^{−β_nξ}, e^{−β_n(h_n−ξ)}) whose entries stay within [−1, 1] at any β
/// (the same span as B.9's sinh, cosh). The determinant of the row-equilibrated J changes sign
/// at every simple root; roots are bracketed on a grid in the phase s = Σ β_n h_n (roots are
/// about π apart in s) and refined by TOMS 748.
class SteppedBeamModes {
 public:
  SteppedBeamModes(SteppedBeamProperties beam, int count);

  int count() const { return static_cast<int>(omega_.size()); }
  const SteppedBeamProperties& beam() const { return beam_; }
  int segments() const { return static_cast<int>(beam_.lengths.size()); }
  /// ω_r, rad/s.
  double omega(int r) const { return omega_[static_cast<std::size_t>(r)]; }
  /// β_r of the first segment (B.23: β = β_1), 1/m.
  double beta(int r) const;
  /// d^order φ_r / dx^order at x (0 ≤ order ≤ 3), mass-normalised.
  double shape(int r, double x, int order = 0) const;
  /// ∫₀ᴸ w(x) φ_r^(p) φ_s^(p) dx with w = 1, m(x) or EI(x) per segment (Gauss–Legendre).
  enum class Weight { kOne, kMass, kRigidity };
  double overlap(int r, int s, Weight weight, int order = 0) const;

  /// Scaled characteristic determinant at phase s = Σ β_n h_n (for tests and plots).
  double scaled_determinant(double phase) const;

 private:
  struct Segment {
    double start;   // l_{n−1}
    double length;  // h_n
    double alpha;   // β_n / s: β_n h_n summed over segments is s
    double mass;    // m_n
    double rigidity;
  };
  Eigen::MatrixXd characteristic_matrix(double phase) const;
  Eigen::MatrixXd equilibrated_matrix(double phase) const;
  int segment_at(double x) const;
  double omega_at(double phase) const;

  SteppedBeamProperties beam_;
  std::vector<Segment> segments_;
  std::vector<double> phase_;                  // s_r
  std::vector<double> omega_;                  // ω_r
  std::vector<Eigen::VectorXd> coefficients_;  // 4N per mode, normalised
};

/// Damping of the k-mode model: uniform c (c_rs = c ∫φ_rφ_s dx, Eq. 6.10) or modal ratios ζ_r
/// (d_rs = 2ζ_rω_r δ_rs).
struct BeamDamping {
  double distributed = 0.0;         ///< c, N·s/m²
  std::vector<double> modal_ratio;  ///< ζ_r (one value for all modes, or one per mode)
};

/// The k-mode state space (B.43)–(B.48), (6.15)–(6.17): input weights `input` (one per mode),
/// output the deflection at x = L.
ModalModel stepped_beam_model(const SteppedBeamModes& modes, const BeamDamping& damping,
                              const Eigen::VectorXd& input);

}  // namespace piezosim::modal
