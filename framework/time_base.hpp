// Exact time: int64 ticks of a base tick 1/ticks_per_second s (DESIGN §3).
//
// The base tick is the reciprocal of the least common multiple of the denominators of every
// period, offset and scheduled time of the scenario, so that every hit is an integer tick and
// commensurate rates coincide exactly (1 kHz and 3 kHz: tick 1/3000 s; every third 3 kHz hit is
// a 1 kHz hit). Hit k of a rate is offset + k·period in ticks, computed in integers and turned
// into seconds by one division, so hit 10^9 of a 20 kHz block is at exactly 50 000 s. When the
// LCM exceeds kMaxTicksPerSecond (or t_end would overflow), the tick falls back to 1 ps and
// every time is rounded to it; max_rounding() says by how much.
#pragma once

#include <cstdint>
#include <vector>

#include "framework/rational.hpp"

namespace piezosim {

class TimeBase {
 public:
  static constexpr std::int64_t kMaxTicksPerSecond = 1'000'000'000'000;  // 1 ps
  static constexpr std::int64_t kFallbackTicksPerSecond = 1'000'000'000'000;

  /// A base tick for `times` (periods, offsets, event times) and the horizon `t_end`.
  static TimeBase for_times(const std::vector<Rational>& times, Rational t_end);

  std::int64_t ticks_per_second() const { return ticks_per_second_; }
  /// `t` in ticks (exact when exact(), else rounded to the nearest tick).
  std::int64_t ticks(Rational t) const;
  /// Ticks → seconds: one correctly rounded division, never an accumulated sum.
  double seconds(std::int64_t ticks) const {
    return static_cast<double>(ticks) / static_cast<double>(ticks_per_second_);
  }
  bool exact() const { return exact_; }
  /// Largest |rounded − exact| over `times` in seconds (0 when exact()).
  double max_rounding() const { return max_rounding_; }

 private:
  std::int64_t ticks_per_second_ = 1;
  bool exact_ = true;
  double max_rounding_ = 0.0;
};

}  // namespace piezosim
