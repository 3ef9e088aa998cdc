// Exact instants for scheduled time events (not a block; shared by the trajectory sources).
//
// The engine schedules time events as exact fractions of a second (framework/rational.hpp), so
// a source's switching instants must be computed as fractions, not as doubles: the corner of a
// triangle at (high − low)/rate is 1/100 s exactly when high = 10e-6, low = 0, rate = 1e-3,
// although the double quotient 10e-6/1e-3 is not the double nearest to 0.01.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "framework/rational.hpp"

namespace piezosim::blocks {

namespace internal {
__extension__ typedef __int128 Int128;  // products of two int64 fractions, reduced afterwards

inline std::optional<Rational> reduced(Int128 num, Int128 den) {
  if (den < 0) {
    num = -num;
    den = -den;
  }
  if (num < 0 || den == 0) return std::nullopt;
  Int128 a = num;
  Int128 b = den;
  while (b != 0) {
    const Int128 r = a % b;
    a = b;
    b = r;
  }
  if (a > 1) {
    num /= a;
    den /= a;
  }
  constexpr Int128 kMax = std::numeric_limits<std::int64_t>::max();
  if (num > kMax || den > kMax) return std::nullopt;
  return Rational{static_cast<std::int64_t>(num), static_cast<std::int64_t>(den)};
}
}  // namespace internal

/// a − b exactly; nullopt when negative or out of int64 range.
inline std::optional<Rational> rational_sub(Rational a, Rational b) {
  using internal::Int128;
  return internal::reduced(Int128{a.num} * b.den - Int128{b.num} * a.den, Int128{a.den} * b.den);
}

/// a + b exactly; nullopt when out of int64 range.
inline std::optional<Rational> rational_add(Rational a, Rational b) {
  using internal::Int128;
  return internal::reduced(Int128{a.num} * b.den + Int128{b.num} * a.den, Int128{a.den} * b.den);
}

/// a / b exactly; nullopt when b is zero or out of int64 range.
inline std::optional<Rational> rational_div(Rational a, Rational b) {
  using internal::Int128;
  return internal::reduced(Int128{a.num} * b.den, Int128{a.den} * b.num);
}

/// k · a exactly; nullopt when out of int64 range.
inline std::optional<Rational> rational_mul(Rational a, std::int64_t k) {
  using internal::Int128;
  return internal::reduced(Int128{a.num} * k, Int128{a.den});
}

/// The instant `t` (s, ≥ 0) as a fraction: the simplest one whose double is `t`, or, when there is
/// none with a denominator ≤ 10^15, `t` rounded to the nearest picosecond (the engine's fallback
/// tick, DESIGN §3).
inline Rational event_time(double t) {
  if (auto r = Rational::from_double(t)) return *r;
  const auto ps = static_cast<std::int64_t>(std::llround(t * 1e12));
  return internal::reduced(ps, 1'000'000'000'000).value_or(Rational{0, 1});
}

/// `t` as a double evaluated from the exact fraction k · step (no accumulated rounding).
inline double multiple_of(Rational step, std::int64_t k) {
  return static_cast<double>(static_cast<long double>(k) * static_cast<long double>(step.num) /
                             static_cast<long double>(step.den));
}

}  // namespace piezosim::blocks
