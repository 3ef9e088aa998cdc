#include "blocks/hysteresis/play_operator.hpp"

#include <cmath>

#include "framework/error.hpp"

namespace piezosim::hysteresis {

PiInverseParameters pi_inverse_parameters(const std::vector<double>& thresholds,
                                          const std::vector<double>& weights) {
  const std::size_t n = thresholds.size();
  PiInverseParameters inv;
  inv.weights.resize(n);
  inv.thresholds.resize(n);
  // Eq. (2.5): W_i = Σ_{j≤i} w_j is the slope of the virgin curve y = Σ w_j (x − r_j)^+ on
  // [r_i, r_{i+1}]; the inverse has slope 1/W_i there, so Σ_{j≤i} w'_j = 1/W_i.
  double partial = 0.0;       // W_i
  double partial_prev = 0.0;  // W_{i−1}
  for (std::size_t i = 0; i < n; ++i) {
    partial_prev = partial;
    partial += weights[i];
    inv.weights[i] = (i == 0) ? 1.0 / weights[0] : -weights[i] / (partial * partial_prev);
    double r_prime = 0.0;
    for (std::size_t j = 0; j <= i; ++j) r_prime += weights[j] * (thresholds[i] - thresholds[j]);
    inv.thresholds[i] = r_prime;
  }
  return inv;
}

std::vector<double> pi_inverse_descending_factors(const std::vector<double>& thresholds,
                                                  const std::vector<double>& weights,
                                                  const std::vector<double>& eta) {
  const std::size_t n = thresholds.size();
  const PiInverseParameters inv = pi_inverse_parameters(thresholds, weights);
  std::vector<double> eta_prime(n, 1.0);
  for (std::size_t i = 1; i < n; ++i) {
    const double d_i = (1.0 + eta[i]) * thresholds[i];
    double big_d = 0.0;  // the output drop of the first descent at Δx = d_i
    for (std::size_t j = 0; j <= i; ++j)
      big_d += weights[j] * (d_i - (1.0 + eta[j]) * thresholds[j]);
    eta_prime[i] = big_d / inv.thresholds[i] - 1.0;
  }
  return eta_prime;
}

std::vector<double> pi_inverse_initial_states(const std::vector<double>& weights,
                                              const std::vector<double>& initial_states) {
  const std::size_t n = weights.size();
  std::vector<double> z(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double head = 0.0;
    for (std::size_t j = 0; j <= i; ++j) head += weights[j];
    double tail = 0.0;
    for (std::size_t j = i + 1; j < n; ++j) tail += weights[j] * initial_states[j];
    z[i] = head * initial_states[i] + tail;
  }
  return z;
}

PlayBank::PlayBank(std::vector<double> thresholds, std::vector<double> eta,
                   std::vector<double> weights, std::vector<double> initial_states)
    : r_(std::move(thresholds)),
      eta_(std::move(eta)),
      w_(std::move(weights)),
      z0_(std::move(initial_states)),
      z_(z0_),
      breaks_(2 * r_.size(), 0.0) {}

double PlayBank::solve_input(double y) const {
  const std::size_t n = r_.size();
  double slope = 0.0;  // Σ w_i: the slope outside all break points
  for (std::size_t i = 0; i < n; ++i) {
    breaks_[2 * i] = z_[i] + r_[i];                // above: the play follows x − r_i
    breaks_[2 * i + 1] = z_[i] - eta_[i] * r_[i];  // below: the play follows x + η_i r_i
    slope += w_[i];
  }
  std::sort(breaks_.begin(), breaks_.end());
  const double f_first = output(breaks_.front());
  if (y <= f_first) return breaks_.front() + (y - f_first) / slope;
  const double f_last = output(breaks_.back());
  if (y >= f_last) return breaks_.back() + (y - f_last) / slope;
  // Invariant: F(b_lo) ≤ y < F(b_hi); F is linear between consecutive break points.
  std::size_t lo = 0;
  std::size_t hi = breaks_.size() - 1;
  double f_lo = f_first;
  double f_hi = f_last;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    const double f_mid = output(breaks_[mid]);
    if (f_mid <= y) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
      f_hi = f_mid;
    }
  }
  return breaks_[lo] + (y - f_lo) * (breaks_[hi] - breaks_[lo]) / (f_hi - f_lo);
}

const NumbersParam& thresholds_param() {
  static const NumbersParam handle =
      Param::numbers("thresholds", "V", "operator thresholds r_i (input units)")
          .non_negative()
          .non_empty()
          .required();
  return handle;
}

const NumbersParam& weights_param() {
  static const NumbersParam handle =
      Param::numbers("weights", "m/V",
                     "operator weights w_i (output unit per input unit; the paper's µm/V "
                     "give y in µm)")
          .non_empty()
          .required();
  return handle;
}

const NumbersParam& eta_param() {
  static const NumbersParam handle =
      Param::numbers("eta", "1",
                     "descending-threshold factors η_i, one per operator or one common value "
                     "(η = 1: classical play; η = 0: one-sided play)")
          .non_negative()
          .non_empty()
          .required();
  return handle;
}

const NumbersParam& initial_states_param() {
  static const NumbersParam handle =
      Param::numbers("initial_states", "V",
                     "initial operator states z_i(0), one per operator or one common value "
                     "(omitted: 0)")
          .non_empty();
  return handle;
}

namespace {

std::vector<double> broadcast(const Parameters& params, const NumbersParam& param, std::size_t n,
                              double fallback) {
  const std::string& name = param.name;
  if (!params.has(name)) return std::vector<double>(n, fallback);
  const std::vector<double>& v = param.read(params);
  if (v.size() == 1) return std::vector<double>(n, v[0]);
  if (v.size() != n) {
    throw ParameterError(
        name,
        "has " + std::to_string(v.size()) + " values but `thresholds` has " + std::to_string(n),
        "give one value per operator, or a single value for all of them");
  }
  return v;
}

}  // namespace

PiParameters read_pi_parameters(const Parameters& params, bool has_eta) {
  PiParameters p;
  p.thresholds = thresholds_param().read(params);
  p.weights = weights_param().read(params);
  const std::size_t n = p.thresholds.size();
  if (p.weights.size() != n) {
    throw ParameterError(weights_param().name,
                         "has " + std::to_string(p.weights.size()) +
                             " values but `thresholds` has " + std::to_string(n),
                         "give one weight per threshold");
  }
  p.eta = has_eta ? broadcast(params, eta_param(), n, 1.0) : std::vector<double>(n, 1.0);
  p.initial_states = broadcast(params, initial_states_param(), n, 0.0);
  return p;
}

}  // namespace piezosim::hysteresis
