// The engine's cycle fast path: a strictly periodic schedule's instants worked out once
// (build_cycle) and then replayed (run_cycles), bit for bit what the general path computes.
#include <algorithm>
#include <limits>
#include <numeric>

#include "framework/engine/parts.hpp"

namespace piezosim {

bool Simulator::build_cycle(std::int64_t tick) {
  // Without a solver, time events still to fire or a log window, every instant comes from a
  // rate group or a log period, so the instants after one that a rate or period hit repeat
  // with the least common multiple of the periods. Each of them gets the plan and log rows the
  // general path would work out, once, and the run then walks the cycle.
  constexpr std::size_t kMaxCycleInstants = 1024;
  cycle_.clear();
  cycle_transitions_.clear();
  if (!cycles_enabled_ || integrator_ || time_events_pending() || !extra_stops_.empty() ||
      dense_axis_ != nullptr || log_t_from_ > 0.0 || log_to_tick_ < end_tick_ ||
      groups_.size() > 64 || axes_.size() > 32) {
    return false;
  }
  std::int64_t period = 0;  // the hyperperiod in ticks
  const auto include = [&](std::int64_t p) {
    if (p <= 0) return false;
    if (period == 0) {
      period = p;
      return true;
    }
    const std::int64_t g = std::gcd(period, p);
    if (period / g > end_tick_ / p) return false;  // longer than the run: no whole cycle
    period = period / g * p;
    return true;
  };
  for (const auto& g : groups_) {
    if (!include(g->period_ticks)) return false;
  }
  for (const auto& a : axes_) {
    if (a->trigger == LogAxis::Trigger::kConstant && !a->done) return false;
    if (a->trigger == LogAxis::Trigger::kPeriod && !include(a->period)) return false;
  }
  if (period == 0 || tick + period > end_tick_) return false;

  std::vector<std::int64_t> group_next, axis_next;
  for (const auto& g : groups_) group_next.push_back(g->next);
  for (const auto& a : axes_) axis_next.push_back(a->next);
  cycle_sample_hits_ = 0;
  for (std::int64_t at = tick; at < tick + period;) {
    std::int64_t next = std::numeric_limits<std::int64_t>::max();
    for (std::int64_t n : group_next) next = std::min(next, n);
    for (std::size_t k = 0; k < axes_.size(); ++k) {
      if (axes_[k]->trigger == LogAxis::Trigger::kPeriod) next = std::min(next, axis_next[k]);
    }
    CycleInstant c;
    c.delta = next - at;
    std::uint64_t hit_mask = 0;
    for (std::size_t k = 0; k < groups_.size(); ++k) {
      groups_[k]->hit_now = group_next[k] == next;
      if (groups_[k]->hit_now) {
        hit_mask |= std::uint64_t{1} << k;
        group_next[k] += groups_[k]->period_ticks;
      }
    }
    for (std::size_t k = 0; k < axes_.size(); ++k) {
      const LogAxis& a = *axes_[k];
      // LogAxis::due at an instant; constant axes have logged already (checked above).
      const bool period_hit = a.period_hit(axis_next[k], next);
      const bool group_hit = a.trigger == LogAxis::Trigger::kGroup &&
                             groups_[static_cast<std::size_t>(a.group)]->hit_now;
      const bool due = a.due(true, period_hit, group_hit);
      if (due) c.due_axes |= std::uint32_t{1} << k;
    }
    plan_for(hit_mask, hit_mask != 0);
    c.plan = last_plan_;
    cycle_sample_hits_ += plans_[c.plan].sample_hits;
    for (auto& step : exact_steps_) {
      const int index = step->cached_transition(c.delta, time_base_);
      if (index < 0) return false;  // too many lengths to cache: the general path copes
      cycle_transitions_.push_back(index);
    }
    cycle_.push_back(c);
    if (cycle_.size() > kMaxCycleInstants) return false;
    at = next;
  }
  cycle_steps_.clear();
  for (auto& step : exact_steps_) cycle_steps_.push_back(step.get());
  cycle_ticks_ = period;
  return true;
}

void Simulator::run_cycles(std::int64_t& tick, double& t) {
  // The same operations in the same order as advance_to() and process_instant(), without
  // working out which rates hit, which plan applies and which transition each step takes.
  // Whole cycles, until about 256 instants are done (the run loop then checks for an
  // interrupt) or the next would pass t_end. Everything the loop reads is in locals: a
  // block's virtual call could change any member as far as the compiler knows, so members
  // would be read again after every call.
  for (CycleInstant& c : cycle_) {
    const InstantPlan& plan = plans_[c.plan];
    c.outputs = plan.outputs.data();
    c.outputs_end = c.outputs + plan.outputs.size();
    c.after_log = plan.after_log.data();
    c.after_log_end = c.after_log + plan.after_log.size();
  }
  const CycleInstant* const cycle = cycle_.data();
  const std::size_t cycle_size = cycle_.size();
  const std::int64_t cycle_ticks = cycle_ticks_;
  const std::int64_t end_tick = end_tick_;
  const TimeBase time_base = time_base_;
  const std::size_t steps = exact_steps_.size();
  ExactLinearStep* const* const step_of = cycle_steps_.data();
  const double* const signals = diagram_.signals().data();
  const std::size_t signal_count = diagram_.signals().size();
  const std::size_t state_count = x_.size();
  double* const x = x_.data();
  std::int64_t at = tick;
  double t_at = t;
  long cycles = 0;
  std::size_t in_cycle = 0;  // instants of the present cycle done
  // Nothing in a cycle reads the rates' next hits or the counts: they are brought up to date
  // at the end, and when an instant throws (so that a failed run reports the same statistics).
  const auto count = [&] {
    const long instants = cycles * static_cast<long>(cycle_size) + static_cast<long>(in_cycle);
    stats_.instants += instants;
    stats_.cycle_instants += instants;
    stats_.sample_hits += cycles * cycle_sample_hits_;
    for (std::size_t k = 0; k < in_cycle; ++k) {
      stats_.sample_hits += plans_[cycle[k].plan].sample_hits;
    }
  };
  // Whole cycles: as many as make about 256 instants, no more than fit before t_end. One flat
  // loop over their instants, so that a one-instant cycle (a single rate) pays no loop per
  // cycle.
  const long cycles_fitting = static_cast<long>((end_tick - at) / cycle_ticks);
  const long cycles_wanted = static_cast<long>((256 + cycle_size - 1) / cycle_size);
  const long instants = std::min(cycles_fitting, cycles_wanted) * static_cast<long>(cycle_size);
  const int* const first_transition = cycle_transitions_.data();
  const bool logging = log_ != nullptr;  // a run without a file (a sweep's metrics-only runs)
  // One context for the loop: an instant changes only its time.
  Context ctx{t_at, x, true, at, &time_base_};
  try {
    const int* transition = first_transition;
    for (long n = 0; n < instants; ++n) {
      const CycleInstant& c = cycle[in_cycle];
      const std::int64_t next = at + c.delta;
      const double t_next = time_base.seconds(next);
      for (std::size_t s = 0; s < steps; ++s) {
        step_of[s]->advance_cached(transition[s], x, at, t_at);
      }
      ctx.t = t_next;
      ctx.tick = next;
      // One try around the loop, not one per call: the hot loop stays as it was compiled before
      // blocks' exceptions were named; `b` says which block threw.
      Block* const* b = c.outputs;
      try {
        for (; b != c.outputs_end; ++b) (*b)->output(ctx);
      } catch (...) {
        engine_detail::rethrow_naming_block(**b, t_next);
      }
      // check_finite_at(), on the spans read once above.
      if (!engine_detail::all_finite(signals, signal_count, x, state_count)) [[unlikely]] {
        throw_non_finite(t_next, x);
      }
      if (logging && c.due_axes != 0) log_cycle_rows(c.due_axes, t_next);
      const InstantPlan::AfterLog* step = c.after_log;
      try {
        for (; step != c.after_log_end; ++step) {
          if (step->update) step->block->update(ctx);
          if (step->commit) step->block->commit(ctx);
        }
      } catch (...) {
        engine_detail::rethrow_naming_block(*step->block, t_next);
      }
      at = next;
      t_at = t_next;
      transition += steps;
      if (++in_cycle == cycle_size) {
        in_cycle = 0;
        ++cycles;
        transition = first_transition;
      }
    }
  } catch (...) {
    count();
    throw;
  }
  count();
  const std::int64_t ticks = cycles * cycle_ticks;
  for (auto& g : groups_) g->next += ticks;
  for (auto& a : axes_) {
    if (a->trigger == LogAxis::Trigger::kPeriod) a->next += ticks;
  }
  tick = at;
  t = t_at;
}

}  // namespace piezosim
