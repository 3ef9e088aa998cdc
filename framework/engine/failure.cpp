// The engine's failure reports: which block's state or output is not finite, or which block
// drove the solver to give up (engine.hpp, "Failures").
#include <cmath>
#include <cstdio>
#include <exception>

#include "framework/engine/parts.hpp"

namespace piezosim {

std::string engine_detail::seconds_text(double s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", s);
  return buf;
}

std::string engine_detail::count_text(double n) {
  char buf[64];
  std::snprintf(buf, sizeof buf, n < 1e15 ? "%.0f" : "%.3g", n);
  return buf;
}

std::string engine_detail::limit_text(double n) {
  if (n < 1e15) return count_text(std::ceil(n));
  const double unit = std::pow(10.0, std::floor(std::log10(n)) - 2.0);  // the third digit's
  return count_text(std::ceil(n / unit) * unit);
}

using engine_detail::seconds_text;

void engine_detail::rethrow_naming_block(const Block& b, double t) {
  const std::string who = "block '" + b.name() + "' (" + b.type() + ") threw ";
  try {
    throw;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw RunError(t, who + "at t = " + seconds_text(t) + " s: " + e.what());
  } catch (...) {
    throw RunError(
        t, who + "an exception that is not a std::exception at t = " + seconds_text(t) + " s");
  }
}

std::string Simulator::non_finite_block(const double* x) const {
  for (int v : diagram_.order()) {
    const Block& b = diagram_.block(v);
    for (int k = 0; x != nullptr && k < b.continuous_state_size(); ++k) {
      const double val = x[b.state_offset() + k];
      if (!std::isfinite(val)) {
        return "block '" + b.name() + "' (" + b.type() + "): state " + std::to_string(k) + " = " +
               seconds_text(val);
      }
    }
    for (const auto& o : b.outputs()) {
      for (int k = 0; k < o.width; ++k) {
        if (!std::isfinite(o.data[k])) {
          return "block '" + b.name() + "' (" + b.type() + "): output " + o.name + "[" +
                 std::to_string(k) + "] = " + seconds_text(o.data[k]);
        }
      }
    }
  }
  return {};
}

std::string Simulator::failure_culprit() {
  const double* x = integrator_ ? integrator_->state() : x_.data();
  std::string culprit = non_finite_block(x);
  if (!culprit.empty()) return "first non-finite value: " + culprit;
  if (!integrator_ || diagram_.state_size() == 0) return {};
  // The solver gave up before anything overflowed: look at the derivatives at the last
  // state, then at the largest state, to say which block drove it there.
  std::vector<double> dxdt(x_.size(), 0.0);
  try {
    rhs(integrator_->time(), x, dxdt.data(), Partition::kAll);
  } catch (const std::exception&) {
    return {};
  }
  int worst = -1;
  double worst_value = -1.0;
  for (int v : diagram_.state_blocks()) {
    const Block& b = diagram_.block(v);
    for (int k = 0; k < b.continuous_state_size(); ++k) {
      const double d =
          dxdt[static_cast<std::size_t>(b.state_offset()) + static_cast<std::size_t>(k)];
      if (!std::isfinite(d)) {
        return "first non-finite value: block '" + b.name() + "' (" + b.type() +
               "): derivative of state " + std::to_string(k) + " = " + seconds_text(d);
      }
      const double mag = std::abs(x[b.state_offset() + k]);
      if (mag > worst_value) {
        worst_value = mag;
        worst = v;
      }
    }
  }
  if (worst < 0) return {};
  const Block& b = diagram_.block(worst);
  return "largest state: block '" + b.name() + "' (" + b.type() +
         ") at |x| = " + seconds_text(worst_value);
}

void Simulator::throw_non_finite(double t, const double* x) const {
  // The culprit is searched only when something is not finite.
  throw RunError(
      t, "a value became non-finite at t = " + seconds_text(t) + " s: " + non_finite_block(x));
}

}  // namespace piezosim
