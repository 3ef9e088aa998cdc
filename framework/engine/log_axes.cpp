// The engine's log axes: which axes log a row at an instant or after a solver step (the rule
// is LogAxis::due, shared with the cycle), the rows of a cycle instant, the rows read off the
// solver's dense output, and declaring the axes and signals on the sink.
#include "framework/engine/parts.hpp"

namespace piezosim {

void Simulator::declare_log() {
  for (auto& a : axes_) {
    a->writer_index = log_->add_time_axis(a->name);
    a->sources.clear();
    for (const auto& e : a->signals) {
      const Block& b = diagram_.block(e.block);
      const auto& port = b.outputs()[static_cast<std::size_t>(e.port)];
      LoggedSignal s;
      s.block = b.name();
      s.port = port.name;
      s.block_type = b.type();
      s.unit = port.unit;
      s.width = port.width;
      s.sample_period = a->sample_period;
      s.time_axis = a->writer_index;
      log_->add_signal(s);
      // append_axis_row() reads an axis' rows in the order add_signal() declared them.
      a->sources.push_back(port.data);
    }
  }
  for (int i = 0; i < diagram_.size(); ++i) {
    const Block& b = diagram_.block(i);
    if (!b.description().plot.empty()) log_->add_plotted_block(b.name(), b.description().plot);
  }
  log_->begin();
}

void Simulator::append_row(const LogAxis& axis, double t) {
  log_->append_axis_row(axis.writer_index, t, axis.sources.data());
  ++stats_.logged_rows;
}

void Simulator::log_axes_at(double t, bool instant) {
  if (log_ == nullptr) return;
  if (t < log_t_from_ || t > log_t_to_) return;
  bool wrote = false;
  for (auto& a : axes_) {
    const bool group_hit = a->trigger == LogAxis::Trigger::kGroup &&
                           groups_[static_cast<std::size_t>(a->group)]->hit_now;
    const bool due = a->due(instant, a->due_now, group_hit);
    if (a->trigger == LogAxis::Trigger::kConstant) a->done = true;
    if (!due) continue;
    append_row(*a, t);
    wrote = true;
  }
  if (wrote) log_->flush_if_full();
}

void Simulator::log_cycle_rows(std::uint32_t due_axes, double t) {
  if (log_ == nullptr || t < log_t_from_ || t > log_t_to_) return;
  for (std::size_t k = 0; k < axes_.size(); ++k) {
    if ((due_axes >> k & 1U) == 0) continue;
    append_row(*axes_[k], t);
  }
  log_->flush_if_full();
}

bool Simulator::dense_log_pending(std::int64_t stop_tick) const {
  return dense_axis_->next < stop_tick && dense_axis_->next <= log_to_tick_;
}

void Simulator::log_dense(std::int64_t from_tick, double t_from, std::int64_t stop_tick,
                          double t_reached) {
  // Log times strictly inside the interval: the state from the interpolant of the step that
  // covers them; linear blocks advanced exactly are constant in it (derivative zero), so they
  // are advanced exactly to the log time here. A log time on the stop itself is logged by the
  // instant, after its hits (a held output logged at a hit is the new value).
  LogAxis& axis = *dense_axis_;
  while (dense_log_pending(stop_tick)) {
    const double t = time_base_.seconds(axis.next);
    if (t > t_reached) return;
    integrator_->interpolate(t, dense_x_.data());
    const std::int64_t offset = axis.next - from_tick;
    for (auto& step : exact_steps_) {
      step->advance(dense_x_.data(), from_tick, offset, time_base_, t_from);
    }
    const Context ctx{t, dense_x_.data(), false};
    evaluate(diagram_.continuous_outputs(), ctx);
    check_finite_at(t, dense_x_.data());
    if (log_ != nullptr) {
      append_row(axis, t);
      log_->flush_if_full();
    }
    ++stats_.dense_rows;
    axis.next += axis.period;
  }
}

}  // namespace piezosim
