#include "blocks/hysteresis/memory_model.hpp"

#include <sstream>

#include "framework/error.hpp"

namespace piezosim::hysteresis {

namespace {
// The shared parameters' names, typed once: the specs below declare them, and
// read_memory_parameters reads and names them in its errors.
constexpr const char* kRange = "range";
constexpr const char* kOutputRange = "output_range";
constexpr const char* kMemoryUnits = "memory_units";
constexpr const char* kAllocation = "allocation";
// The most turning points one memory may store: each is a few doubles, and a model needs
// one per extremum of its input it still remembers (tens in the paper's experiments).
constexpr std::int64_t kMaxMemoryUnits = 1'000'000;

std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}
}  // namespace

ParamSpec range_param_spec(const std::string& unit, const std::string& doc) {
  return Param::numbers(kRange, unit, doc).of_length(2).required();
}

ParamSpec output_range_param_spec(const std::string& unit, const std::string& doc) {
  return Param::numbers(kOutputRange, unit, doc).of_length(2).required();
}

ParamSpec memory_units_param_spec() {
  return Param::integer(kMemoryUnits, "1",
                        "turning points the memory can store (threshold points not counted); "
                        "omitted = unlimited")
      .at_least(1)
      .at_most(static_cast<double>(kMaxMemoryUnits));
}

ParamSpec allocation_param_spec() {
  return Param::string(kAllocation,
                       "when the memory is full: \"open\" drops the most distant target, "
                       "\"closed\" refuses the new turning point (§2.3.4)")
      .one_of({"open", "closed"})
      .defaults_to(std::string("closed"));
}

MemoryParameters read_memory_parameters(const Parameters& params, bool has_output_range) {
  MemoryParameters p;
  const std::vector<double>& range = params.numbers(kRange);
  p.v_min = range[0];
  p.v_max = range[1];
  if (!(p.v_min < p.v_max)) {
    throw ParameterError(kRange, "must be [min, max] with min < max, got [" + num(p.v_min) + ", " +
                                     num(p.v_max) + "]");
  }
  if (has_output_range) {
    const std::vector<double>& out = params.numbers(kOutputRange);
    p.x_min = out[0];
    p.x_max = out[1];
    if (!(p.x_min < p.x_max)) {
      throw ParameterError(kOutputRange, "must be [min, max] with min < max, got [" + num(p.x_min) +
                                             ", " + num(p.x_max) + "]");
    }
  }
  if (params.has(kMemoryUnits)) {
    const std::int64_t n = params.integer(kMemoryUnits);
    if (n < 1 || n > kMaxMemoryUnits) {
      throw ParameterError(kMemoryUnits, "must be a whole number in [1, " +
                                             std::to_string(kMaxMemoryUnits) + "], got " +
                                             std::to_string(n));
    }
    p.units = static_cast<int>(n);
  }
  p.allocation = params.string(kAllocation) == "open" ? Allocation::kOpen : Allocation::kClosed;
  return p;
}

void check_exponential_shape(const std::string& a_name, double a, double tau, double width,
                             int direction, const std::string& width_unit) {
  // d/dΔ [(1 + a e^{−τΔ})Δ] = 1 + a e^{−τΔ}(1 − τΔ) must stay > 0 on the interval.
  constexpr int kSamples = 2000;
  for (int k = 0; k <= kSamples; ++k) {
    const double d = direction * width * k / kSamples;
    const double slope = 1.0 + a * std::exp(-tau * d) * (1.0 - tau * d);
    if (!(slope > 0.0)) {
      throw ParameterError(
          a_name,
          "the exponential curve shape (1 + a e^{-tau d}) d with a = " + num(a) +
              ", tau = " + num(tau) + " stops rising at d = " + num(d) + " " + width_unit +
              ", inside the range width " + num(width) + " " + width_unit,
          "fit a and tau to this range: every curve must be monotone between its end points");
    }
  }
}

void check_increasing_polynomial(const std::string& name, const std::vector<double>& coeffs,
                                 double v_min, double v_max) {
  const auto f = [&](double v) {
    double s = 0.0;
    for (std::size_t k = coeffs.size(); k-- > 0;) s = s * v + coeffs[k];
    return s;
  };
  constexpr int kSamples = 2000;
  double prev = f(v_min);
  for (int k = 1; k <= kSamples; ++k) {
    const double v = v_min + (v_max - v_min) * k / kSamples;
    const double cur = f(v);
    if (!(cur > prev)) {
      throw ParameterError(
          name, "the reference curve does not rise strictly over the range (at v = " + num(v) + ")",
          "reference curves must be monotonically increasing on [v_min, v_max]");
    }
    prev = cur;
  }
}

std::string outside_range_message(const std::string& block, const std::string& port, double value,
                                  const std::string& unit, double lo, double hi) {
  return block + ": input " + port + " = " + num(value) + " " + unit + " is outside range [" +
         num(lo) + ", " + num(hi) + "]";
}

}  // namespace piezosim::hysteresis
