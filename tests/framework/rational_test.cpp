#include "framework/rational.hpp"

#include <doctest/doctest.h>

#include <limits>

#include "framework/time_base.hpp"

using piezosim::Rational;
using piezosim::TimeBase;

TEST_CASE("Rational::from_double finds the simplest fraction that round-trips") {
  CHECK(Rational::from_double(50e-6) == Rational{1, 20000});
  CHECK(Rational::from_double(0.1) == Rational{1, 10});
  CHECK(Rational::from_double(1e-3) == Rational{1, 1000});
  CHECK(Rational::from_double(2.5) == Rational{5, 2});
  CHECK(Rational::from_double(0.0) == Rational{0, 1});
  // 1/3000 written as a decimal is not 1/3000, but its double is the double of 1/3000.
  CHECK(Rational::from_double(1.0 / 3000.0) == Rational{1, 3000});
  CHECK_FALSE(Rational::from_double(-1.0).has_value());
  CHECK_FALSE(Rational::from_double(std::numeric_limits<double>::infinity()).has_value());
}

TEST_CASE("Rational::parse reads fractions and decimals") {
  CHECK(Rational::parse("1/3000") == Rational{1, 3000});
  CHECK(Rational::parse("2/6000") == Rational{1, 3000});
  CHECK(Rational::parse("50e-6") == Rational{1, 20000});
  CHECK_FALSE(Rational::parse("1/0").has_value());
  CHECK_FALSE(Rational::parse("a/3").has_value());
  CHECK_FALSE(Rational::parse("").has_value());
  CHECK_FALSE(Rational::parse("-1/3").has_value());
}

TEST_CASE("TimeBase: the 10^9-th hit of a 20 kHz block is at exactly 50 000 s") {
  const Rational period{1, 20000};
  const TimeBase tb = TimeBase::for_times({period}, Rational{60000, 1});
  REQUIRE(tb.exact());
  const std::int64_t p = tb.ticks(period);
  CHECK(tb.seconds(1'000'000'000LL * p) == 50000.0);
  // Accumulating the period in floating point drifts; integer ticks do not.
  double accumulated = 0.0;
  for (int k = 0; k < 1'000'000; ++k) accumulated += 50e-6;
  CHECK(accumulated != 50.0);
  CHECK(tb.seconds(1'000'000LL * p) == 50.0);
}

TEST_CASE("TimeBase: commensurate rates coincide exactly") {
  const Rational p1{1, 1000}, p3{1, 3000};
  const TimeBase tb = TimeBase::for_times({p1, p3}, Rational{10, 1});
  REQUIRE(tb.exact());
  CHECK(tb.ticks_per_second() == 3000);
  for (std::int64_t k = 0; k < 100000; ++k) {
    CHECK(tb.ticks(p3) * 3 * k == tb.ticks(p1) * k);
  }
}

TEST_CASE("TimeBase falls back to 1 ps and reports the rounding") {
  const Rational odd{1, 999999999989};   // a large prime denominator
  const Rational odd2{1, 999999999961};  // another one: the LCM overflows 1 ps
  const TimeBase tb = TimeBase::for_times({odd, odd2}, Rational{1, 1});
  CHECK_FALSE(tb.exact());
  CHECK(tb.ticks_per_second() == TimeBase::kFallbackTicksPerSecond);
  CHECK(tb.max_rounding() <= 0.5e-12);
  CHECK(tb.max_rounding() > 0.0);
}
