#include "framework/modal/stepped_beam.hpp"

#include <algorithm>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

namespace piezosim::modal {

namespace {

constexpr int kColumns = 4;  // unknowns per segment

// The basis of one uniform segment in its local ξ ∈ [0, h] (the span of B.9):
// (sin bξ, cos bξ, e^{−bξ}, e^{−b(h−ξ)}), and their derivatives of order k.
void basis(double b, double h, double xi, int order, double* out) {
  const double bk = std::pow(b, order);
  const double s = std::sin(b * xi);
  const double c = std::cos(b * xi);
  // d^k sin = b^k (s, c, −s, −c)[k mod 4]; d^k cos = b^k (c, −s, −c, s)[k mod 4].
  const double sin_cycle[4] = {s, c, -s, -c};
  const double cos_cycle[4] = {c, -s, -c, s};
  out[0] = bk * sin_cycle[order % 4];
  out[1] = bk * cos_cycle[order % 4];
  out[2] = (order % 2 == 0 ? bk : -bk) * std::exp(-b * xi);
  out[3] = bk * std::exp(-b * (h - xi));
}

}  // namespace

BeamEnd parse_beam_end(const std::string& name) {
  if (name == "clamped") return BeamEnd::kClamped;
  if (name == "pinned") return BeamEnd::kPinned;
  if (name == "free") return BeamEnd::kFree;
  if (name == "sliding") return BeamEnd::kSliding;
  throw std::invalid_argument("unknown beam end '" + name +
                              "' (expected clamped, pinned, free or sliding)");
}

const char* beam_end_name(BeamEnd end) {
  switch (end) {
    case BeamEnd::kClamped:
      return "clamped";
    case BeamEnd::kPinned:
      return "pinned";
    case BeamEnd::kFree:
      return "free";
    case BeamEnd::kSliding:
      return "sliding";
  }
  return "?";
}

double SteppedBeamProperties::total_length() const {
  double l = 0.0;
  for (double h : lengths) l += h;
  return l;
}

SteppedBeamModes::SteppedBeamModes(SteppedBeamProperties beam, int count) : beam_(std::move(beam)) {
  const std::size_t n = beam_.lengths.size();
  if (n == 0 || beam_.mass_per_length.size() != n || beam_.flexural_rigidity.size() != n) {
    throw std::invalid_argument("stepped beam: one length, mass and rigidity per segment");
  }
  if (count < 1 || beam_.tip_mass < 0.0) {
    throw std::invalid_argument("stepped beam: at least one mode, tip mass ≥ 0");
  }
  // (B.7), (B.23)–(B.24): β_n⁴ = ω² m_n/(EI)_n, so β_n = √ω q_n^{1/4} with q_n = m_n/(EI)_n.
  // With s = Σ β_n h_n = √ω Q, Q = Σ q_n^{1/4} h_n, every β_n = s q_n^{1/4} / Q.
  double q_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(beam_.lengths[i] > 0.0) || !(beam_.mass_per_length[i] > 0.0) ||
        !(beam_.flexural_rigidity[i] > 0.0)) {
      throw std::invalid_argument("stepped beam: lengths, masses and rigidities must be > 0");
    }
    q_sum +=
        std::pow(beam_.mass_per_length[i] / beam_.flexural_rigidity[i], 0.25) * beam_.lengths[i];
  }
  double start = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double q = beam_.mass_per_length[i] / beam_.flexural_rigidity[i];
    segments_.push_back(Segment{start, beam_.lengths[i], std::pow(q, 0.25) / q_sum,
                                beam_.mass_per_length[i], beam_.flexural_rigidity[i]});
    start += beam_.lengths[i];
  }

  // Bracket on a grid of π/64 in s (roots are about π apart), refine by TOMS 748.
  const double step = std::numbers::pi / 64.0;
  const double s_max = 8.0 * std::numbers::pi * (count + 4);
  const boost::math::tools::eps_tolerance<double> tolerance(50);
  const auto f = [this](double s) { return scaled_determinant(s); };
  double s_lo = 1e-3;
  double f_lo = f(s_lo);
  while (static_cast<int>(phase_.size()) < count) {
    const double s_hi = s_lo + step;
    if (s_hi > s_max) throw std::runtime_error("stepped beam: fewer roots than modes requested");
    const double f_hi = f(s_hi);
    if (f_lo == 0.0) {
      phase_.push_back(s_lo);
    } else if (f_lo * f_hi < 0.0) {
      std::uintmax_t iterations = 200;
      const auto [a, b] =
          boost::math::tools::toms748_solve(f, s_lo, s_hi, f_lo, f_hi, tolerance, iterations);
      phase_.push_back(0.5 * (a + b));
    }
    s_lo = s_hi;
    f_lo = f_hi;
  }

  const double l = beam_.total_length();
  for (double s : phase_) {
    omega_.push_back(omega_at(s));
    // Mode shape: the null vector of J(s), the last right singular vector.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(equilibrated_matrix(s), Eigen::ComputeFullV);
    coefficients_.push_back(svd.matrixV().col(svd.matrixV().cols() - 1));
    const int r = static_cast<int>(coefficients_.size()) - 1;
    // (B.34) / (6.20): ∫ m φ² dx + m_e φ(L)² = 1.
    const double tip = shape(r, l);
    const double norm = overlap(r, r, Weight::kMass) + beam_.tip_mass * tip * tip;
    // Sign: positive deflection at x = L (or slope, where the end does not move).
    const double at_end = std::abs(tip) > 1e-9 * std::sqrt(norm / l) ? tip : shape(r, l, 1);
    coefficients_.back() *= (at_end < 0.0 ? -1.0 : 1.0) / std::sqrt(norm);
  }
}

double SteppedBeamModes::omega_at(double phase) const {
  // s = √ω Q with β_1 = s α_1 and ω = β_1² √((EI)_1/m_1) (B.33).
  const Segment& first = segments_.front();
  const double beta1 = phase * first.alpha;
  return beta1 * beta1 * std::sqrt(first.rigidity / first.mass);
}

double SteppedBeamModes::beta(int r) const {
  return phase_[static_cast<std::size_t>(r)] * segments_.front().alpha;
}

Eigen::MatrixXd SteppedBeamModes::characteristic_matrix(double phase) const {
  const int n = segments();
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(kColumns * n, kColumns * n);
  int row = 0;
  // One condition: weight · d^order φ_n at ξ into segment n's four columns.
  const auto put = [&](int segment, double xi, int order, double weight) {
    const Segment& g = segments_[static_cast<std::size_t>(segment)];
    double values[kColumns];
    basis(phase * g.alpha, g.length, xi, order, values);
    for (int c = 0; c < kColumns; ++c) j(row, kColumns * segment + c) += weight * values[c];
  };
  // The two conditions of an end: displacement/slope fixed or moment/shear free.
  const auto end_orders = [](BeamEnd end) -> std::pair<int, int> {
    switch (end) {
      case BeamEnd::kClamped:
        return {0, 1};  // φ = φ' = 0 (B.10)
      case BeamEnd::kPinned:
        return {0, 2};  // φ = φ'' = 0
      case BeamEnd::kFree:
        return {2, 3};  // φ'' = φ''' = 0 (B.20)
      case BeamEnd::kSliding:
        return {1, 3};  // φ' = φ''' = 0
    }
    return {0, 1};
  };

  const auto [left_a, left_b] = end_orders(beam_.left);
  put(0, 0.0, left_a, 1.0);
  ++row;
  put(0, 0.0, left_b, 1.0);
  ++row;

  // (B.12)–(B.15) at l_n: φ, φ', EIφ'', EIφ''' continuous (B.19 with β³, ERRATA 15).
  for (int seg = 0; seg + 1 < n; ++seg) {
    const Segment& a = segments_[static_cast<std::size_t>(seg)];
    const Segment& b = segments_[static_cast<std::size_t>(seg) + 1];
    for (int order = 0; order < 4; ++order) {
      const double wa = order < 2 ? 1.0 : a.rigidity / b.rigidity;  // γ_n = (EI)_n/(EI)_{n+1}
      put(seg, a.length, order, wa);
      put(seg + 1, 0.0, order, -1.0);
      ++row;
    }
  }

  const int last = n - 1;
  const Segment& tip = segments_.back();
  const auto [right_a, right_b] = end_orders(beam_.right);
  put(last, tip.length, right_a, 1.0);
  ++row;
  put(last, tip.length, right_b, 1.0);
  if (right_b == 3 && beam_.tip_mass > 0.0) {
    // ERRATA 20: EI φ'''(L) = −m_e ω² φ(L); divided by (EI)_N with ω² (EI)_N/m_N... = β_N⁴:
    // φ''' + (m_e/m_N) β_N⁴ φ = 0 (the + M terms of 6.21–6.22).
    const double beta_n = phase * tip.alpha;
    put(last, tip.length, 0, beam_.tip_mass / tip.mass * std::pow(beta_n, 4));
  }
  return j;
}

Eigen::MatrixXd SteppedBeamModes::equilibrated_matrix(double phase) const {
  Eigen::MatrixXd j = characteristic_matrix(phase);
  // Row equilibration by positive, continuous factors keeps the sign, the roots and the null
  // vectors of J while its raw entries span β^0…β^3 and the rigidity ratios (ERRATA 17).
  for (Eigen::Index i = 0; i < j.rows(); ++i) j.row(i) /= j.row(i).cwiseAbs().maxCoeff();
  return j;
}

double SteppedBeamModes::scaled_determinant(double phase) const {
  return equilibrated_matrix(phase).partialPivLu().determinant();
}

int SteppedBeamModes::segment_at(double x) const {
  for (int i = segments() - 1; i > 0; --i) {
    if (x >= segments_[static_cast<std::size_t>(i)].start) return i;
  }
  return 0;
}

double SteppedBeamModes::shape(int r, double x, int order) const {
  const int seg = segment_at(x);
  const Segment& g = segments_[static_cast<std::size_t>(seg)];
  const double xi = std::clamp(x - g.start, 0.0, g.length);
  double values[kColumns];
  basis(phase_[static_cast<std::size_t>(r)] * g.alpha, g.length, xi, order, values);
  const Eigen::VectorXd& p = coefficients_[static_cast<std::size_t>(r)];
  double sum = 0.0;
  for (int c = 0; c < kColumns; ++c) sum += p(kColumns * seg + c) * values[c];
  return sum;
}

double SteppedBeamModes::overlap(int r, int s, Weight weight, int order) const {
  using Gauss = boost::math::quadrature::gauss<double, 20>;
  double sum = 0.0;
  const double phase =
      std::max(phase_[static_cast<std::size_t>(r)], phase_[static_cast<std::size_t>(s)]);
  for (int seg = 0; seg < segments(); ++seg) {
    const Segment& g = segments_[static_cast<std::size_t>(seg)];
    const double w = weight == Weight::kOne ? 1.0 : weight == Weight::kMass ? g.mass : g.rigidity;
    // Panels of at most one radian of β_nξ: 20 Gauss points integrate each to round-off.
    const int panels = 1 + static_cast<int>(phase * g.alpha * g.length);
    const double width = g.length / panels;
    for (int p = 0; p < panels; ++p) {
      const double a = g.start + p * width;
      const auto integrand = [&](double x) {
        // Evaluate inside this segment even at its shared end points.
        const double xi = std::clamp(x - g.start, 0.0, g.length);
        double vr[kColumns];
        double vs[kColumns];
        basis(phase_[static_cast<std::size_t>(r)] * g.alpha, g.length, xi, order, vr);
        basis(phase_[static_cast<std::size_t>(s)] * g.alpha, g.length, xi, order, vs);
        const Eigen::VectorXd& pr = coefficients_[static_cast<std::size_t>(r)];
        const Eigen::VectorXd& ps = coefficients_[static_cast<std::size_t>(s)];
        double fr = 0.0;
        double fs = 0.0;
        for (int c = 0; c < kColumns; ++c) {
          fr += pr(kColumns * seg + c) * vr[c];
          fs += ps(kColumns * seg + c) * vs[c];
        }
        return fr * fs;
      };
      sum += w * Gauss::integrate(integrand, a, a + width);
    }
  }
  return sum;
}

ModalModel stepped_beam_model(const SteppedBeamModes& modes, const BeamDamping& damping,
                              const Eigen::VectorXd& input) {
  const int k = modes.count();
  ModalModel m;
  m.omega.resize(k);
  m.output.resize(k);
  m.damping = Eigen::MatrixXd::Zero(k, k);
  m.input = input;
  const double l = modes.beam().total_length();
  for (int r = 0; r < k; ++r) {
    m.omega(r) = modes.omega(r);
    m.output(r) = modes.shape(r, l);  // Eq. (6.15): y = w(L, t)
  }
  if (!damping.modal_ratio.empty()) {
    for (int r = 0; r < k; ++r) {
      const double zeta = damping.modal_ratio.size() == 1
                              ? damping.modal_ratio.front()
                              : damping.modal_ratio[static_cast<std::size_t>(r)];
      m.damping(r, r) = 2.0 * zeta * m.omega(r);
    }
  } else if (damping.distributed != 0.0) {
    for (int r = 0; r < k; ++r) {
      for (int s = r; s < k; ++s) {
        // Eq. (6.10): c_rs = c ∫ φ_r φ_s dx (uniform c; not mass-weighted, so not diagonal).
        const double c = damping.distributed * modes.overlap(r, s, SteppedBeamModes::Weight::kOne);
        m.damping(r, s) = c;
        m.damping(s, r) = c;
      }
    }
  }
  return m;
}

}  // namespace piezosim::modal
