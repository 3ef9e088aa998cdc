#include "framework/time_base.hpp"

#include "framework/time_range.hpp"

#include <cmath>

namespace piezosim {

TimeBase TimeBase::for_times(const std::vector<Rational>& times, Rational t_end) {
  TimeBase tb;
  std::int64_t l = t_end.den;
  bool ok = true;
  for (const Rational& r : times) {
    const auto next = lcm64(l, r.den);
    if (!next || *next > kMaxTicksPerSecond) {
      ok = false;
      break;
    }
    l = *next;
  }
  // t_end in ticks must fit in int64 with headroom for one more period.
  if (ok) {
    std::int64_t end_ticks = 0;
    ok = !__builtin_mul_overflow(t_end.num, l / t_end.den, &end_ticks) && end_ticks <= kMaxTicks;
  }
  if (ok) {
    tb.ticks_per_second_ = l;
    return tb;
  }
  tb.ticks_per_second_ = kFallbackTicksPerSecond;
  tb.exact_ = false;
  for (const Rational& r : times) {
    const double exact = r.to_double();
    const double rounded = tb.seconds(tb.ticks(r));
    tb.max_rounding_ = std::max(tb.max_rounding_, std::abs(rounded - exact));
  }
  return tb;
}

std::int64_t TimeBase::ticks(Rational t) const {
  // num·tps/den rounded to nearest in 128-bit arithmetic: num < 2^63 and tps ≤ 10^12 cannot
  // overflow it, and a result past the counter's range saturates instead of wrapping (an event
  // at 1e30 s, t_end = 1e9 s at 1 ps).
  __extension__ typedef __int128 Int128;
  const Int128 scaled = static_cast<Int128>(t.num) * ticks_per_second_;
  const Int128 rounded =
      ticks_per_second_ % t.den == 0 ? scaled / t.den : (scaled + t.den / 2) / t.den;
  return rounded > kMaxTicks ? kBeyondRange : static_cast<std::int64_t>(rounded);
}

}  // namespace piezosim
