#include "blocks/observer/observer_design.hpp"

#include <cmath>
#include <stdexcept>

#include "framework/balancing.hpp"

namespace piezosim::blocks::observer_design {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;

double condition_number(const MatrixXd& m) {
  const Eigen::JacobiSVD<MatrixXd> svd(m);
  const auto& sv = svd.singularValues();
  if (sv.size() == 0) return 1;
  const double smallest = sv(sv.size() - 1);
  return smallest > 0 ? sv(0) / smallest : std::numeric_limits<double>::infinity();
}

MatrixXd observability(const MatrixXd& a, const MatrixXd& c) {
  const Index n = a.rows();
  const Index p = c.rows();
  MatrixXd o(n * p, n);
  MatrixXd row = c;
  for (Index k = 0; k < n; ++k) {
    o.middleRows(k * p, p) = row;
    row = row * a;
  }
  return o;
}

/// Ã = S⁻¹AS/ω₀ and C̃ = CS.
void scale(const Scaling& sc, const MatrixXd& a, const MatrixXd& c, MatrixXd* as, MatrixXd* cs) {
  const Eigen::VectorXd& s = sc.s;
  *as = s.cwiseInverse().asDiagonal() * a * s.asDiagonal() / sc.omega0;
  *cs = c * s.asDiagonal();
}

/// Every eigenvalue in the open left half-plane.
bool stable(const MatrixXd& m) { return (balanced_eigenvalues(m).real().array() < 0.0).all(); }

}  // namespace

Eigen::VectorXcd balanced_eigenvalues(const MatrixXd& m) {
  const Eigen::VectorXd d = balancing_scale(m);
  const MatrixXd mb = d.cwiseInverse().asDiagonal() * m * d.asDiagonal();
  const Eigen::EigenSolver<MatrixXd> es(mb, false);
  return es.eigenvalues();
}

Scaling scaling_for(const MatrixXd& a, const MatrixXd& c) {
  Scaling sc;
  const Index n = a.rows();
  const Eigen::VectorXcd eig = balanced_eigenvalues(a);
  double log_sum = 0;
  int count = 0;
  for (Index i = 0; i < n; ++i) {
    const double m = std::abs(eig(i));
    if (m > 0 && std::isfinite(m)) {
      log_sum += std::log(m);
      ++count;
    }
  }
  sc.omega0 = count > 0 ? std::exp(log_sum / count) : 1.0;
  // Balance [A/ω₀ 0; C 0]: the output row takes part in each state's column norm, so that a
  // state C reads strongly is not scaled away from the measurement.
  MatrixXd m = MatrixXd::Zero(n + c.rows(), n + c.rows());
  m.topLeftCorner(n, n) = a / sc.omega0;
  m.bottomLeftCorner(c.rows(), n) = c;
  sc.s = balancing_scale(m).head(n);
  return sc;
}

Conditioning observability_conditioning(const MatrixXd& a, const MatrixXd& c) {
  Conditioning k;
  k.raw = condition_number(observability(a, c));
  const Scaling sc = scaling_for(a, c);
  MatrixXd as, cs;
  scale(sc, a, c, &as, &cs);
  k.scaled = condition_number(observability(as, cs));
  return k;
}

MatrixXd place_observer(const MatrixXd& a, const MatrixXd& c,
                        const std::vector<std::complex<double>>& poles) {
  const Index n = a.rows();
  if (c.rows() != 1) throw std::invalid_argument("pole placement needs one output");
  if (static_cast<Index>(poles.size()) != n) {
    throw std::invalid_argument("needs " + std::to_string(n) + " poles, one per state");
  }
  const Scaling sc = scaling_for(a, c);
  MatrixXd as, cs;
  scale(sc, a, c, &as, &cs);
  // Ackermann, dual form: L̃ = φ(Ã) Õ⁻¹ eₙ with φ(s) = Π (s − pᵢ/ω₀).
  Eigen::MatrixXcd phi = Eigen::MatrixXcd::Identity(n, n);
  for (const auto& p : poles) {
    phi = phi *
          (as.cast<std::complex<double>>() - (p / sc.omega0) * Eigen::MatrixXcd::Identity(n, n));
  }
  const MatrixXd o = observability(as, cs);
  const Eigen::FullPivLU<MatrixXd> lu(o);
  if (lu.rank() < n) {
    throw std::invalid_argument("the model is unobservable even in scaled coordinates (rank " +
                                std::to_string(lu.rank()) + " of " + std::to_string(n) + ")");
  }
  Eigen::VectorXd en = Eigen::VectorXd::Zero(n);
  en(n - 1) = 1;
  const Eigen::VectorXd lt = phi.real() * lu.solve(en);
  // A − LC = ω₀ S (Ã − L̃ C̃) S⁻¹, so L = ω₀ S L̃.
  return sc.omega0 * (sc.s.asDiagonal() * lt);
}

MatrixXd continuous_kalman_gain(const MatrixXd& a, const MatrixXd& c, const MatrixXd& w,
                                const MatrixXd& r) {
  const Index n = a.rows();
  const Scaling sc = scaling_for(a, c);
  MatrixXd as, cs;
  scale(sc, a, c, &as, &cs);
  const Eigen::VectorXd si = sc.s.cwiseInverse();
  // In z, τ: Ã P̃ + P̃ Ãᵀ − P̃ C̃ᵀ (ω₀R)⁻¹ C̃ P̃ + S⁻¹WS⁻ᵀ/ω₀ = 0 with P = S P̃ Sᵀ; and P̃ = γP̂
  // with γ balancing the two constant terms of the Hamiltonian.
  const MatrixXd ws = si.asDiagonal() * w * si.asDiagonal() / sc.omega0;
  const MatrixXd crc = cs.transpose() * (sc.omega0 * r).inverse() * cs;
  const double gamma = (ws.norm() > 0 && crc.norm() > 0) ? std::sqrt(ws.norm() / crc.norm()) : 1;
  MatrixXd z(2 * n, 2 * n);
  z << as.transpose(), -gamma * crc, -ws / gamma, -as;
  // Matrix sign by Newton's iteration with determinant scaling.
  for (int it = 0; it < 100; ++it) {
    const Eigen::PartialPivLU<MatrixXd> lu(z);
    double log_det = 0;
    const MatrixXd& packed = lu.matrixLU();
    for (Index i = 0; i < 2 * n; ++i) log_det += std::log(std::abs(packed(i, i)));
    const double mu = std::exp(-log_det / static_cast<double>(2 * n));
    const MatrixXd next = 0.5 * (mu * z + lu.inverse() / mu);
    const double change = (next - z).lpNorm<1>();
    z = next;
    if (change <= 1e-13 * z.lpNorm<1>()) break;
  }
  // The stable invariant subspace [I; P̂] is the null space of sign(H) + I.
  MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << z.topRightCorner(n, n), z.bottomRightCorner(n, n) + MatrixXd::Identity(n, n);
  rhs << -(z.topLeftCorner(n, n) + MatrixXd::Identity(n, n)), -z.bottomLeftCorner(n, n);
  MatrixXd ph = lhs.colPivHouseholderQr().solve(rhs);
  ph = 0.5 * (ph + ph.transpose());
  const MatrixXd p = sc.s.asDiagonal() * (gamma * ph) * sc.s.asDiagonal();
  MatrixXd l = p * c.transpose() * r.inverse();
  if (!l.allFinite() || !stable(a - l * c)) {
    throw std::invalid_argument("no stabilising Riccati solution (is (A, C) detectable?)");
  }
  return l;
}

MatrixXd discrete_kalman_gain(const MatrixXd& phi, const MatrixXd& c, const MatrixXd& qd,
                              const MatrixXd& r, const Eigen::VectorXd& s) {
  const Index n = phi.rows();
  const Eigen::VectorXd si = s.cwiseInverse();
  const MatrixXd ps = si.asDiagonal() * phi * s.asDiagonal();
  const MatrixXd cs = c * s.asDiagonal();
  const MatrixXd qs = si.asDiagonal() * qd * si.asDiagonal();
  const MatrixXd crc = cs.transpose() * r.inverse() * cs;
  const double gamma = (qs.norm() > 0 && crc.norm() > 0) ? std::sqrt(qs.norm() / crc.norm()) : 1;
  // SDA for X = AᵀX(I + GX)⁻¹A + H with A = Φ̃ᵀ, G = γC̃ᵀR⁻¹C̃, H = Q̃d/γ: H_k → X = P̃/γ.
  MatrixXd ak = ps.transpose();
  MatrixXd gk = gamma * crc;
  MatrixXd hk = qs / gamma;
  const MatrixXd id = MatrixXd::Identity(n, n);
  for (int it = 0; it < 80; ++it) {
    const Eigen::PartialPivLU<MatrixXd> lu(id + gk * hk);
    const MatrixXd w1 = lu.solve(ak);  // (I + GH)⁻¹ A
    const MatrixXd w2 = lu.solve(gk);  // (I + GH)⁻¹ G
    const MatrixXd h_next = hk + ak.transpose() * hk * w1;
    gk = gk + ak * w2 * ak.transpose();
    ak = ak * w1;
    const double change = (h_next - hk).norm();
    hk = h_next;
    if (change <= 1e-14 * hk.norm()) break;
  }
  const MatrixXd p = s.asDiagonal() * (gamma * 0.5 * (hk + hk.transpose())) * s.asDiagonal();
  MatrixXd k = p * c.transpose() * (c * p * c.transpose() + r).inverse();
  if (!k.allFinite() || !(balanced_eigenvalues(phi - phi * k * c).array().abs() < 1.0).all()) {
    throw std::invalid_argument("no stabilising Riccati solution (is (Φ, C) detectable?)");
  }
  return k;
}

MatrixXd discrete_process_noise(const MatrixXd& a, const MatrixXd& w, double period) {
  const Index n = a.rows();
  MatrixXd m = MatrixXd::Zero(2 * n, 2 * n);
  m << -a, w, MatrixXd::Zero(n, n), a.transpose();
  const MatrixXd e = balanced_exp(m * period);
  const MatrixXd phi = e.bottomRightCorner(n, n).transpose();
  const MatrixXd qd = phi * e.topRightCorner(n, n);
  return 0.5 * (qd + qd.transpose());
}

}  // namespace piezosim::blocks::observer_design
