// The engine's instant and the solver's side of the time between instants
// (framework/engine.hpp's pseudocode, steps 1–6 and "between instants").
#include <algorithm>
#include <cmath>

#include "framework/engine/parts.hpp"

namespace piezosim {

void Simulator::evaluate(const std::vector<int>& list, const Context& ctx) {
  for (int v : list) {
    const Block& b = diagram_.block(v);
    try {
      b.output(ctx);
    } catch (...) {
      engine_detail::rethrow_naming_block(b, ctx.t);
    }
  }
}

void Simulator::rhs(double t, const double* x, double* dxdt, Partition part) {
  const Context ctx{t, x, false};
  evaluate(diagram_.rhs_outputs(), ctx);
  const auto derivs = [&](const std::vector<int>& blocks) {
    for (int v : blocks) {
      const Block& b = diagram_.block(v);
      try {
        b.derivatives(ctx, dxdt + b.state_offset());
      } catch (...) {
        engine_detail::rethrow_naming_block(b, t);
      }
    }
  };
  const auto zero = [&](const std::vector<int>& blocks) {
    for (int v : blocks) {
      const Block& b = diagram_.block(v);
      std::fill_n(dxdt + b.state_offset(), b.continuous_state_size(), 0.0);
    }
  };
  switch (part) {
    case Partition::kAll:
      derivs(integrated_blocks_);
      zero(exact_blocks_);  // held constant by the solver, advanced exactly at the instant
      break;
    case Partition::kSlow:
      derivs(slow_blocks_);
      zero(fast_blocks_);
      break;
    case Partition::kFast:
      derivs(fast_blocks_);
      zero(slow_blocks_);
      break;
  }
}

void Simulator::roots(double t, const double* x, double* g) {
  const Context ctx{t, x, false};
  evaluate(diagram_.root_outputs(), ctx);
  int k = 0;
  for (int v : diagram_.root_blocks()) {
    const Block& b = diagram_.block(v);
    try {
      b.zero_crossings(ctx, g + k);
    } catch (...) {
      engine_detail::rethrow_naming_block(b, t);
    }
    k += b.zero_crossing_count();
  }
}

void Simulator::check_finite(double t) const {
  check_finite_at(t, integrator_ ? integrator_->state() : x_.data());
}

void Simulator::check_finite_at(double t, const double* x) const {
  const auto& sig = diagram_.signals();
  if (engine_detail::all_finite(sig.data(), sig.size(), x,
                                static_cast<std::size_t>(diagram_.state_size()))) [[likely]] {
    return;
  }
  throw_non_finite(t, x);
}

const Simulator::InstantPlan& Simulator::plan_for(std::uint64_t hit_mask, bool changed) {
  // The plans of the patterns seen so far (a handful in practice: one per combination of rates
  // that hit together); process_instant tries the last one used first.
  const bool cacheable = plans_cacheable();
  if (cacheable) {
    for (std::size_t k = 0; k < plans_.size(); ++k) {
      if (plans_[k].hit_mask == hit_mask && plans_[k].changed == changed) {
        last_plan_ = k;
        return plans_[k];
      }
    }
  }
  InstantPlan plan;
  plan.hit_mask = hit_mask;
  plan.changed = changed;
  const auto& nodes = diagram_.nodes();
  const auto hits_now = [&](int v) {
    const int group = group_of_block_[static_cast<std::size_t>(v)];
    return group >= 0 && groups_[static_cast<std::size_t>(group)]->hit_now;
  };
  // output() in the sorted order: once per position the order needs (Diagram::output_order).
  for (int v : diagram_.output_order()) {
    const auto& node = nodes[static_cast<std::size_t>(v)];
    // A discrete block between hits holds its output; a constant one is computed once.
    const bool held = (group_of_block_[static_cast<std::size_t>(v)] >= 0 && !hits_now(v)) ||
                      (node.rate.kind == SignalRate::Kind::kConstant && !first_instant_);
    // output() changes nothing but the outputs (the block contract): when nothing reads or
    // logs any of them (a metric's error signal) it is not called. A block without outputs
    // (a sink) keeps its calls.
    const auto& outputs = node.block->outputs();
    const bool unread =
        !outputs.empty() && std::none_of(outputs.begin(), outputs.end(),
                                         [](const Block::OutputPort& port) { return port.needed; });
    if (!held && !unread) plan.outputs.push_back(node.block.get());
  }
  // update() and commit() once per block, in the sorted order.
  for (int v : diagram_.order()) {
    const auto& node = nodes[static_cast<std::size_t>(v)];
    const bool hits = hits_now(v);
    bool commit = false;
    if (node.block->needs_commit()) {
      // Commit when this block's inputs may have changed: always for continuous ones, at a hit
      // of their own rate for discrete ones, at any change for the rest.
      switch (node.rate.kind) {
        case SignalRate::Kind::kContinuous:
          commit = true;
          break;
        case SignalRate::Kind::kConstant:
          commit = first_instant_;
          break;
        case SignalRate::Kind::kMultiRate:
          commit = changed;
          break;
        case SignalRate::Kind::kDiscrete: {
          const int rate_group = rate_group_of_block_[static_cast<std::size_t>(v)];
          commit = first_instant_ ||
                   (rate_group >= 0 && groups_[static_cast<std::size_t>(rate_group)]->hit_now);
          break;
        }
      }
    }
    if (hits || commit) plan.after_log.push_back({node.block.get(), hits, commit});
    if (hits) ++plan.sample_hits;
  }
  if (!cacheable) {
    scratch_plan_ = std::move(plan);
    return scratch_plan_;
  }
  plans_.push_back(std::move(plan));
  last_plan_ = plans_.size() - 1;
  return plans_.back();
}

void Simulator::process_instant(std::int64_t tick, double t) {
  const double* x = integrator_ ? integrator_->state() : x_.data();
  const Context ctx{t, x, true, tick, &time_base_};
  std::uint64_t hit_mask = 0;
  bool changed = first_instant_;
  for (std::size_t k = 0; k < groups_.size(); ++k) {
    RateGroup& g = *groups_[k];
    g.hit_now = g.next == tick;
    if (!g.hit_now) continue;
    changed = true;
    if (k < 64) hit_mask |= std::uint64_t{1} << k;
  }
  while (!time_events_.empty() && time_events_.front().next <= tick) {
    std::pop_heap(time_events_.begin(), time_events_.end(), TimeEventSource::later);
    TimeEventSource& te = time_events_.back();
    if (te.next == tick) {
      Block& b = diagram_.block(te.block);
      try {
        b.on_time_event(ctx);
      } catch (...) {
        engine_detail::rethrow_naming_block(b, t);
      }
      ++stats_.time_events;
      ++te.fired;
      changed = true;
      te.next = te.again() ? te.next + te.period : TimeEventSource::kNever;
    } else {
      te.next = TimeEventSource::kNever;  // before the run's start (a negative time): never
    }
    std::push_heap(time_events_.begin(), time_events_.end(), TimeEventSource::later);
  }
  // Log times are instants whether or not a file is written, so that logging never changes
  // the solver's steps.
  for (auto& a : axes_) {
    a->due_now = a->period_hit(a->next, tick);
  }
  const bool last_fits = plans_cacheable() && last_plan_ < plans_.size() &&
                         plans_[last_plan_].hit_mask == hit_mask &&
                         plans_[last_plan_].changed == changed;
  const InstantPlan& plan = last_fits ? plans_[last_plan_] : plan_for(hit_mask, changed);
  for (Block* b : plan.outputs) {
    try {
      b->output(ctx);
    } catch (...) {
      engine_detail::rethrow_naming_block(*b, t);
    }
  }
  check_finite(t);
  log_axes_at(t, true);
  for (const InstantPlan::AfterLog& step : plan.after_log) {
    try {
      if (step.update) step.block->update(ctx);
      if (step.commit) step.block->commit(ctx);
    } catch (...) {
      engine_detail::rethrow_naming_block(*step.block, t);
    }
  }
  stats_.sample_hits += plan.sample_hits;
  for (auto& g : groups_) {
    if (g->hit_now) g->next += g->period_ticks;
  }
  if (changed && integrator_ && !first_instant_) {
    std::copy_n(integrator_->state(), x_.size(), x_.begin());
    integrator_->reset(t, x_.data());
  }
  ++stats_.instants;
  first_instant_ = false;
}

void Simulator::after_step(double t, bool is_zero_crossing) {
  const double* x = integrator_->state();
  if (is_zero_crossing) {
    std::copy_n(x, x_.size(), x_.begin());
    integrator_->root_info(root_fired_.data());
    const Context ctx{t, x_.data(), true};
    int k = 0;
    for (int v : diagram_.root_blocks()) {
      Block& b = diagram_.block(v);
      const int count = b.zero_crossing_count();
      bool fired = false;
      for (int i = 0; i < count; ++i)
        fired =
            fired || root_fired_[static_cast<std::size_t>(k) + static_cast<std::size_t>(i)] != 0;
      if (fired) {
        count_crossing(v, t);
        try {
          b.on_zero_crossing(ctx, x_.data() + b.state_offset(), root_fired_.data() + k);
        } catch (...) {
          engine_detail::rethrow_naming_block(b, t);
        }
        ++stats_.zero_crossings;
      }
      k += count;
    }
    x = x_.data();
  }
  const Context ctx{t, x, true};
  evaluate(diagram_.continuous_outputs(), ctx);
  check_finite(t);
  log_axes_at(t, false);
  for (int v : commit_continuous_) {
    Block& b = diagram_.block(v);
    try {
      b.commit(ctx);
    } catch (...) {
      engine_detail::rethrow_naming_block(b, t);
    }
  }
  if (is_zero_crossing) integrator_->reset(t, x_.data());
}

void Simulator::count_crossing(int v, double t) {
  const double window = kChatterWindow * std::max(std::abs(t), scenario_.t_end.to_double());
  chatter_count_ = t - last_crossing_t_ <= window ? chatter_count_ + 1 : 0;
  last_crossing_t_ = t;
  if (chatter_count_ < kMaxChatter) return;
  const Block& b = diagram_.block(v);
  throw RunError(t, "block '" + b.name() + "' (" + b.type() + "): " + std::to_string(kMaxChatter) +
                        " zero crossings in a row, each within " +
                        engine_detail::seconds_text(window) +
                        " s of the last, at t = " + engine_detail::seconds_text(t) +
                        " s: the event chatters (its switching condition is met again as soon "
                        "as it switches, e.g. a relay with off = on in a loop that reverses at "
                        "the switching point); give it hysteresis (off < on) or a delay");
}

void Simulator::advance_to(std::int64_t from_tick, double t_from, std::int64_t stop_tick,
                           double t_stop) {
  if (integrator_) {
    while (integrator_->time() < t_stop) {
      // Dense logging asks for every step while a log time lies ahead in this interval, and
      // reads the rows that step covered off the interpolant before anything else happens.
      const bool steps = one_step_ || (dense_axis_ != nullptr && dense_log_pending(stop_tick));
      const AdvanceOutcome outcome = integrator_->advance(t_stop, steps);
      if (dense_axis_ != nullptr) log_dense(from_tick, t_from, stop_tick, integrator_->time());
      if (outcome == AdvanceOutcome::kReachedStop) break;
      after_step(integrator_->time(), outcome == AdvanceOutcome::kRoot);
    }
    // Rows the interval held but no step returned for (a stop already covered by dense output).
    if (dense_axis_ != nullptr) log_dense(from_tick, t_from, stop_tick, t_stop);
  }
  if (exact_steps_.empty()) return;
  if (integrator_) std::copy_n(integrator_->state(), x_.size(), x_.begin());
  for (auto& step : exact_steps_) {
    step->advance(x_.data(), from_tick, stop_tick - from_tick, time_base_, t_from);
  }
  if (integrator_) integrator_->reset(t_stop, x_.data());
}

}  // namespace piezosim
