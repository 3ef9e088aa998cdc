// The engine's private pieces shared by its source files (framework/engine/*.cpp); the public
// header is framework/engine.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "framework/engine.hpp"
#include "framework/rational.hpp"

namespace piezosim {

struct Simulator::RateGroup {
  Rational period;
  Rational offset;
  std::int64_t period_ticks = 0;
  std::int64_t offset_ticks = 0;
  std::int64_t next = 0;
  bool hit_now = false;
};

/// time_events_ is a min-heap on (next, order) (std::push_heap / pop_heap with `later`), so
/// that an instant touches only the events due then: a table of 10⁵ sample times costs
/// O(n log n), not O(n²). Events due at one tick fire in declaration order, as they always did.
struct Simulator::TimeEventSource {
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
  int block = 0;
  std::size_t order = 0;  ///< declaration order (blocks in diagram order)
  std::int64_t first = 0;
  std::int64_t period = 0;     ///< 0 = once
  std::int64_t count = 0;      ///< TimeEventSpec::count: occurrences of a periodic one; 0 = all
  std::int64_t fired = 0;      ///< occurrences so far in this run
  std::int64_t next = kNever;  ///< kNever = no more

  /// Whether the event fires again after the occurrence at `next` (just fired): a period, a
  /// count not yet reached, and a next time the counter can hold.
  bool again() const {
    return period > 0 && (count <= 0 || fired < count) && period < kNever - next;
  }

  static bool later(const TimeEventSource& a, const TimeEventSource& b) {
    return a.next != b.next ? a.next > b.next : a.order > b.order;
  }
};

struct Simulator::LogAxis {
  enum class Trigger { kPeriod, kGroup, kContinuous, kInstants, kStep, kConstant };
  Trigger trigger = Trigger::kContinuous;
  std::string name;
  int writer_index = -1;
  int group = -1;
  std::int64_t period = 0;
  std::int64_t next = 0;
  bool done = false;     ///< kConstant: logged once
  bool due_now = false;  ///< kPeriod: the present instant is a log time
  double sample_period = 0.0;
  struct Entry {
    int block;
    int port;
  };
  std::vector<Entry> signals;
  /// Each entry's output values, in the order the log declares them (for append_axis_row).
  std::vector<const double*> sources;

  /// kPeriod: whether `tick` is the log time `next_time`, which then moves on by a period.
  bool period_hit(std::int64_t& next_time, std::int64_t tick) const {
    if (trigger != Trigger::kPeriod || next_time != tick) return false;
    next_time += period;
    return true;
  }

  /// The one rule for when the axis logs a row, used by the general path (log_axes_at) and
  /// worked out ahead by the cycle (build_cycle). `instant`: at an instant of the event queue,
  /// else after a solver step; `period_hit`: a log time of the period is now; `group_hit`: the
  /// axis' rate group hits now.
  bool due(bool instant, bool period_hit, bool group_hit) const {
    switch (trigger) {
      case Trigger::kPeriod:
        return instant && period_hit;
      case Trigger::kGroup:
        return instant && group_hit;
      case Trigger::kContinuous:
      case Trigger::kStep:
        return true;  // every instant and every solver step
      case Trigger::kInstants:
        return instant;
      case Trigger::kConstant:
        return !done;  // the first instant logged
    }
    return false;
  }
};

namespace engine_detail {

/// "%.9g": times and values in messages and axis names.
std::string seconds_text(double s);
/// A count for messages: whole below 10^15 ("1000000"), else "1e+21".
std::string count_text(double n);
/// A limit that takes n, for a hint ("raise it with max_rows = …"): count_text of n rounded up
/// (to a whole number, or to the three digits count_text prints above 10^15).
std::string limit_text(double n);

/// Call inside a catch block around a call of block `b` at time `t`: piezosim's own errors
/// (RunError, UserError, Error) pass unchanged; anything else the block threw (a plugin's
/// std::runtime_error, std::bad_alloc, a non-std exception) becomes a RunError at `t` that names
/// the block, so that it fails the run like a solver error instead of ending the process.
/// Without cost on the normal path: the try blocks around the calls are zero-cost exceptions.
[[noreturn]] void rethrow_naming_block(const Block& b, double t);

/// Adds v − v over n values into two lanes of `sums`: 0 for every finite v, NaN otherwise.
/// Two lanes at a time (GCC vector extension: one SSE2 subtract and add per pair, unaligned
/// loads; may_alias, since the values are doubles), with no branch per value.
using FinitePair = double __attribute__((vector_size(16), aligned(8), may_alias));
inline void add_finiteness(const double* v, std::size_t n, FinitePair& sums, double& tail) {
  std::size_t k = 0;
  for (; k + 2 <= n; k += 2) {
    const FinitePair a = *reinterpret_cast<const FinitePair*>(v + k);
    sums += a - a;  // NOLINT(misc-redundant-expression): NaN exactly where a is inf or NaN
  }
  if (k < n) tail += v[k] - v[k];
}

/// Whether no value of either span is ±inf or NaN: one reduction and one test for both (the
/// signals and the states of an instant).
inline bool all_finite(const double* a, std::size_t na, const double* b, std::size_t nb) {
  FinitePair sums = {0.0, 0.0};
  double tail = 0.0;
  add_finiteness(a, na, sums, tail);
  add_finiteness(b, nb, sums, tail);
  const double total = sums[0] + sums[1] + tail;
  return total == total;
}

}  // namespace engine_detail
}  // namespace piezosim
