#include "framework/time_base.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>

using piezosim::Rational;
using piezosim::TimeBase;

TEST_CASE("TimeBase: the tick is the LCM of every denominator, t_end's included") {
  const TimeBase tb = TimeBase::for_times({{1, 1000}, {1, 3000}, {1, 4}}, Rational{7, 2});
  REQUIRE(tb.exact());
  CHECK(tb.ticks_per_second() == 3000);
  CHECK(tb.max_rounding() == 0.0);
  CHECK(tb.ticks({1, 1000}) == 3);
  CHECK(tb.ticks({1, 3000}) == 1);
  CHECK(tb.ticks({1, 4}) == 750);
  CHECK(tb.ticks({7, 2}) == 10500);
  // Hit k of the 3 kHz rate is k ticks; every third is a 1 kHz hit.
  CHECK(3 * tb.ticks({1, 3000}) == tb.ticks({1, 1000}));
}

TEST_CASE("TimeBase: with no times the tick is t_end's denominator") {
  const TimeBase tb = TimeBase::for_times({}, Rational{3, 5});
  CHECK(tb.exact());
  CHECK(tb.ticks_per_second() == 5);
  CHECK(tb.ticks({3, 5}) == 3);
  CHECK(tb.seconds(3) == 3.0 / 5.0);
}

TEST_CASE("TimeBase: ticks to seconds is one division") {
  const TimeBase tb = TimeBase::for_times({{1, 20000}}, Rational{1, 1});
  REQUIRE(tb.ticks_per_second() == 20000);
  CHECK(tb.seconds(1) == 1.0 / 20000.0);
  CHECK(tb.seconds(123456789) == 123456789.0 / 20000.0);
  CHECK(tb.seconds(0) == 0.0);
}

TEST_CASE("TimeBase: an LCM above 1 ps falls back to 1 ps ticks rounded to nearest") {
  // Denominators 999 999 937 and 999 999 929 are coprime primes: their LCM is ~1e18 > 1e12.
  const Rational a{1, 999'999'937};
  const Rational b{1, 999'999'929};
  const TimeBase tb = TimeBase::for_times({a, b}, Rational{1, 1});
  REQUIRE_FALSE(tb.exact());
  CHECK(tb.ticks_per_second() == TimeBase::kFallbackTicksPerSecond);
  // 1e12 / 999 999 937 = 1000.000063…: rounds down to 1000 ticks.
  CHECK(tb.ticks(a) == 1000);
  // Half a tick rounds up: 1/2 ps → 1 tick, 3/2 ps → 2; 1/3 ps → 0, 2/3 ps → 1.
  CHECK(tb.ticks({1, 2'000'000'000'000}) == 1);
  CHECK(tb.ticks({3, 2'000'000'000'000}) == 2);
  CHECK(tb.ticks({1, 3'000'000'000'000}) == 0);
  CHECK(tb.ticks({2, 3'000'000'000'000}) == 1);
  // Commensurate times still exact on the fallback tick.
  CHECK(tb.ticks({1, 1000}) == 1'000'000'000);
  // The worst rounding is that of b: |1000 ps − 1/999 999 929 s| = 7.1e-17 s (a's is 6.3e-17).
  const double rounding_b = std::abs(1000.0 / 1e12 - 1.0 / 999'999'929.0);
  CHECK(tb.max_rounding() == rounding_b);
  CHECK(tb.max_rounding() == doctest::Approx(7.1e-17).epsilon(0.01));
}

TEST_CASE("TimeBase: a horizon that would overflow int64 ticks falls back too") {
  // tick 1/1e12 and t_end = 1e7 s: 1e19 ticks, above the 2^61 headroom.
  const TimeBase tb = TimeBase::for_times({{1, 1'000'000'000'000}}, Rational{10'000'000, 1});
  CHECK_FALSE(tb.exact());
  CHECK(tb.ticks_per_second() == TimeBase::kFallbackTicksPerSecond);
  CHECK(tb.max_rounding() == 0.0);  // 1 ps itself is exact on the fallback tick
  // A shorter horizon keeps the same tick exact.
  const TimeBase ok = TimeBase::for_times({{1, 1'000'000'000'000}}, Rational{1000, 1});
  CHECK(ok.exact());
  CHECK(ok.ticks_per_second() == 1'000'000'000'000);
}
