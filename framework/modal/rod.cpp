#include "framework/modal/rod.hpp"

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

namespace piezosim::modal {

namespace {

// Eq. (5.13) multiplied by L/EA and written in θ = βL:
//   F(θ) = θ cos θ + (κ − μθ²) sin θ,   κ = kL/EA,  μ = m/(ρ_l L).
// On (jπ, (j+1)π) F/sin θ = θ (cot θ − (μθ − κ/θ)) falls monotonically from +∞ to −∞
// (cot θ falls, μθ − κ/θ rises), so there is exactly one root in every such interval and the
// r-th root lies in ((r−1)π, rπ): bracketing by these intervals skips none, for any m ≥ 0, k ≥ 0,
// including m → 0 (roots → (r − ½)π) and k → ∞ (roots → rπ).
double characteristic(double theta, double kappa, double mu) {
  return theta * std::cos(theta) + (kappa - mu * theta * theta) * std::sin(theta);
}

// ∫₀ᴸ sin(a x) sin(b x) dx and ∫₀ᴸ cos(a x) cos(b x) dx.
double sin_sin(double a, double b, double l) {
  if (a == b) return l / 2.0 - std::sin(2.0 * a * l) / (4.0 * a);
  return std::sin((a - b) * l) / (2.0 * (a - b)) - std::sin((a + b) * l) / (2.0 * (a + b));
}
double cos_cos(double a, double b, double l) {
  if (a == b) return l / 2.0 + std::sin(2.0 * a * l) / (4.0 * a);
  return std::sin((a - b) * l) / (2.0 * (a - b)) + std::sin((a + b) * l) / (2.0 * (a + b));
}

}  // namespace

RodModes::RodModes(const RodProperties& rod, int count) : rod_(rod) {
  if (!(rod.length > 0.0) || !(rod.mass_per_length > 0.0) || !(rod.axial_rigidity > 0.0)) {
    throw std::invalid_argument("rod: length, mass per length and EA must be positive");
  }
  if (rod.tip_mass < 0.0 || rod.tip_stiffness < 0.0 || count < 1) {
    throw std::invalid_argument("rod: tip mass and stiffness must be ≥ 0, at least one mode");
  }
  const double l = rod.length;
  const double kappa = rod.tip_stiffness * l / rod.axial_rigidity;
  const double mu = rod.tip_mass / (rod.mass_per_length * l);
  const auto f = [&](double theta) { return characteristic(theta, kappa, mu); };
  // Bisection-safe TOMS 748 to full double precision inside each bracket.
  const boost::math::tools::eps_tolerance<double> tolerance(52);
  beta_.reserve(static_cast<std::size_t>(count));
  amplitude_.reserve(static_cast<std::size_t>(count));
  // F at the bracket ends jπ, exactly: F(jπ) = jπ(−1)^j ≠ 0 for j ≥ 1. Evaluated in floating
  // point, sin(fl(jπ)) ≈ 1e-16·j is not 0, and with a stiff or heavy tip (κ or μθ² past ~1e16,
  // the limits k → ∞ and m → ∞ of §5.4) that rounding outweighs jπ(−1)^j and gives the end the
  // wrong sign: no bracket (a fuzz finding, tip_stiffness = 1e84). Near θ = 0 F is computed
  // accurately.
  const auto at_multiple_of_pi = [](int j) {
    return j * std::numbers::pi * (j % 2 == 0 ? 1.0 : -1.0);
  };
  // The first root lies near √((1 + κ)/μ) when the tip is heavy (m → ∞), below any fixed
  // lower end: halve it until F > 0 there (F ≈ (1 + κ)θ − μθ³ for small θ).
  double first_lo = 1e-9 * std::numbers::pi;
  while (f(first_lo) <= 0.0 && first_lo > 1e-300) first_lo *= 0.5;
  for (int r = 1; r <= count; ++r) {
    const double pi = std::numbers::pi;
    const double lo = r == 1 ? first_lo : (r - 1) * pi;
    const double hi = r * pi;
    const double f_lo = r == 1 ? f(lo) : at_multiple_of_pi(r - 1);
    std::uintmax_t iterations = 200;
    const auto [a, b] = boost::math::tools::toms748_solve(f, lo, hi, f_lo, at_multiple_of_pi(r),
                                                          tolerance, iterations);
    const double theta = 0.5 * (a + b);
    const double beta = theta / l;
    beta_.push_back(beta);
    // Eq. (5.16): C_r = [ρ_l ∫₀ᴸ sin²βx dx + m sin²βL]^(−1/2).
    const double s = std::sin(theta);
    amplitude_.push_back(
        1.0 / std::sqrt(rod.mass_per_length * sin_sin(beta, beta, l) + rod.tip_mass * s * s));
  }
}

double RodModes::omega(int r) const {
  // Eq. (5.9): β² = ρ_l ω² / EA.
  return beta(r) * std::sqrt(rod_.axial_rigidity / rod_.mass_per_length);
}

double RodModes::shape(int r, double x) const {
  return amplitude_[static_cast<std::size_t>(r)] * std::sin(beta(r) * x);
}

double RodModes::slope(int r, double x) const {
  return amplitude_[static_cast<std::size_t>(r)] * beta(r) * std::cos(beta(r) * x);
}

double RodModes::overlap(int r, int s) const {
  return amplitude_[static_cast<std::size_t>(r)] * amplitude_[static_cast<std::size_t>(s)] *
         sin_sin(beta(r), beta(s), rod_.length);
}

double RodModes::slope_overlap(int r, int s) const {
  return amplitude_[static_cast<std::size_t>(r)] * amplitude_[static_cast<std::size_t>(s)] *
         beta(r) * beta(s) * cos_cos(beta(r), beta(s), rod_.length);
}

ModalModel RodModes::model() const {
  const int k = count();
  ModalModel m;
  m.omega.resize(k);
  m.damping.resize(k, k);
  m.input.resize(k);
  m.output.resize(k);
  const double l = rod_.length;
  for (int r = 0; r < k; ++r) {
    m.omega(r) = omega(r);
    // Eqs. (5.25), (5.27), (5.30): f_r = φ_r(L) f and y = Σ φ_r(L) q_r.
    m.input(r) = shape(r, l);
    m.output(r) = shape(r, l);
    for (int s = 0; s < k; ++s) {
      m.damping(r, s) =
          rod_.distributed_damping * overlap(r, s) + rod_.tip_damping * shape(r, l) * shape(s, l);
    }
  }
  return m;
}

}  // namespace piezosim::modal
