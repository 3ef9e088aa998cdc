// The tick counter's range (framework/time_base.hpp): how far a run's horizon may reach.
//
// A horizon of at most kMaxTicks ticks leaves room for one more period in int64, so that
// "next hit = hit + period" never overflows (2^61 ticks: 26 days at 1 ps, 73 years at 1 ns).
// TimeBase::ticks() saturates a time past the range at kBeyondRange, far past any horizon,
// instead of wrapping; two saturated values still add without overflow.
#pragma once

#include <cstdint>

#include "framework/time_base.hpp"

namespace piezosim {

inline constexpr std::int64_t kMaxTicks = std::int64_t{1} << 61;
inline constexpr std::int64_t kBeyondRange = (std::int64_t{1} << 62) - 1;

/// Whether `t` is at most kMaxTicks ticks of `time_base` (a horizon the counter can reach).
inline bool in_tick_range(const TimeBase& time_base, Rational t) {
  return time_base.ticks(t) <= kMaxTicks;
}

/// `t` in ticks as a double: no overflow, for messages about times out of range.
inline double ticks_approx(const TimeBase& time_base, Rational t) {
  return t.to_double() * static_cast<double>(time_base.ticks_per_second());
}

}  // namespace piezosim
