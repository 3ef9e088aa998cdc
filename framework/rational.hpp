// Exact fractions for sample periods, offsets and scheduled event times.
//
// Sample hits must never drift (DESIGN §3): the engine keeps time as int64 ticks of a base tick
// 1/L s, where L is the least common multiple of the denominators of every period and offset of
// the scenario. A period written `50e-6` is read as the simplest fraction whose double is that
// number (1/20000); one written "1/3000" is taken as it stands.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace piezosim {

/// A non-negative fraction num/den in lowest terms, den > 0.
struct Rational {
  std::int64_t num = 0;
  std::int64_t den = 1;

  double to_double() const { return static_cast<double>(num) / static_cast<double>(den); }
  bool is_zero() const { return num == 0; }
  friend bool operator==(const Rational&, const Rational&) = default;

  /// "1/3000", or the shortest decimal that round-trips when den is a power of ten.
  std::string str() const;

  /// The fraction with the smallest denominator (≤ 10^15) whose double equals `x` exactly.
  /// @returns nullopt when `x` is negative, non-finite, or has no such fraction.
  static std::optional<Rational> from_double(double x);

  /// Parses "p/q" (integers, q > 0) or a decimal number such as "50e-6".
  static std::optional<Rational> parse(const std::string& text);
};

/// gcd and lcm on int64 with overflow detection (lcm returns nullopt on overflow).
std::int64_t gcd64(std::int64_t a, std::int64_t b);
std::optional<std::int64_t> lcm64(std::int64_t a, std::int64_t b);

}  // namespace piezosim
