// The engine's run loop (framework/engine.hpp): initialise, then instants and the time between
// them until t_end, an interrupt or a failure; statistics and metrics at the end.
#include <algorithm>
#include <chrono>

#include "framework/engine/parts.hpp"
#include "framework/image_sink.hpp"
#include "solvers/solver_advice.hpp"

namespace piezosim {

namespace {

using Clock = std::chrono::steady_clock;
using engine_detail::seconds_text;

/// Metrics into the run's result; images (framework/image_sink.hpp) kept for the log.
class CollectingSink final : public MetricSink, public ImageSink {
 public:
  CollectingSink(std::vector<MetricValue>& metrics, std::vector<ImageValue>& images)
      : metrics_(metrics), images_(images) {}
  void metric(const std::string& block, const std::string& name, double value,
              const std::string& unit) override {
    metrics_.push_back(MetricValue{block, name, value, unit});
  }
  void image(const ImageValue& image) override { images_.push_back(image); }

 private:
  std::vector<MetricValue>& metrics_;
  std::vector<ImageValue>& images_;
};

}  // namespace

bool Simulator::time_events_pending() const {
  return !time_events_.empty() && time_events_.front().next != TimeEventSource::kNever;
}

RunResult Simulator::run(LogSink* log, const std::atomic<bool>* interrupt) {
  const auto wall_start = Clock::now();
  RunResult result;
  stats_ = RunStatistics{};
  log_ = log;
  first_instant_ = true;
  plans_.clear();  // they point at the blocks, which a caller may have replaced between runs
  last_plan_ = 0;
  // Without a file the logged signals are read by nobody but a caller inspecting them after
  // the run; unless it says it will not (set_log_only_outputs), they are computed all the same.
  mark_needed_outputs(log != nullptr || log_only_outputs_ ? logged_
                                                          : std::vector<std::pair<int, int>>{});
  const int n = diagram_.size();

  x_.assign(static_cast<std::size_t>(diagram_.state_size()), 0.0);
  std::fill(diagram_.signals().begin(), diagram_.signals().end(), 0.0);
  for (int v = 0; v < n; ++v) {
    Block& b = diagram_.block(v);
    b.initialize(x_.data() + b.state_offset());
  }
  for (auto& step : exact_steps_) step->reset();
  for (auto& g : groups_) g->next = g->offset_ticks;
  for (auto& te : time_events_) {
    te.next = te.first;
    te.fired = 0;
  }
  std::make_heap(time_events_.begin(), time_events_.end(), TimeEventSource::later);
  const std::int64_t from_tick = time_base_.ticks(scenario_.log.t_from);
  const std::int64_t to_tick =
      scenario_.log.t_to ? time_base_.ticks(*scenario_.log.t_to) : end_tick_;
  log_to_tick_ = to_tick;
  for (auto& a : axes_) {
    a->done = false;
    if (a->trigger == LogAxis::Trigger::kPeriod) {
      a->next = (from_tick + a->period - 1) / a->period * a->period;
    }
  }

  if (log_ != nullptr) declare_log();

  integrator_.reset();
  dense_axis_ = nullptr;
  root_fired_.assign(static_cast<std::size_t>(diagram_.root_count()), 0);
  chatter_count_ = 0;
  last_crossing_t_ = -1.0;
  auto last_progress = wall_start;
  try {
    if (!integrated_blocks_.empty()) {
      integrator_ = make_integrator(settings_, *this, diagram_.state_size(), diagram_.root_count(),
                                    diagram_.root_directions());
      integrator_->initialize(0.0, x_.data());
      solver_description_ = integrator_->description();
      // Dense logging needs an interpolant, and no block that must see every step (memory fed
      // continuously commits at each one, and logging at each step is asked for otherwise).
      if (settings_.dense_output && integrator_->has_dense_output() && !one_step_) {
        for (auto& a : axes_) {
          if (a->trigger == LogAxis::Trigger::kPeriod) dense_axis_ = a.get();
        }
      }
      if (dense_axis_ != nullptr) {
        dense_x_.assign(x_.size(), 0.0);
        solver_description_ += "; log rows from its dense output";
      }
    } else {
      solver_description_ = exact_steps_.empty() ? "none (no continuous states)"
                                                 : "none (every state advanced exactly)";
    }
    if (!exact_steps_.empty()) {
      // A big diagram has hundreds of them: the count and the first few names stay readable.
      const std::vector<std::string> all = exact_block_names();
      constexpr std::size_t kNamesShown = 4;
      std::string names;
      for (std::size_t i = 0; i < std::min(all.size(), kNamesShown); ++i) {
        if (i > 0) names += ", ";
        names += all[i];
      }
      if (all.size() > kNamesShown) {
        names += " and " + std::to_string(all.size() - kNamesShown) + " more (" +
                 std::to_string(all.size()) + " blocks)";
      }
      solver_description_ += "; exact discretisation: " + names;
    }
    std::int64_t tick = 0;
    double t = 0.0;
    bool cycle_tried = false;
    bool cycle_ready = false;
    process_instant(0, 0.0);
    long next_check = 256;  // interrupt and progress, about every 256 instants
    while (tick < end_tick_) {
      if (cycle_ready && tick + cycle_ticks_ <= end_tick_) {
        run_cycles(tick, t);
      } else {
        std::int64_t next = end_tick_;
        for (const auto& g : groups_) next = std::min(next, g->next);
        if (!time_events_.empty()) next = std::min(next, time_events_.front().next);
        for (const auto& a : axes_) {
          if (a.get() == dense_axis_) continue;  // read off the interpolant, not stopped at
          if (a->trigger == LogAxis::Trigger::kPeriod && a->next > tick && a->next <= to_tick) {
            next = std::min(next, a->next);
          }
        }
        for (std::int64_t s : extra_stops_) {
          if (s > tick) next = std::min(next, s);
        }
        // With no time event left before it, this instant is one of the periodic schedule's
        // (a rate's or the log period's): a cycle may start there.
        const bool periodic_instant = !time_events_pending();
        // One tick-to-seconds division per instant, passed on to everything that needs it.
        const double t_next = time_base_.seconds(next);
        advance_to(tick, t, next, t_next);
        process_instant(next, t_next);
        tick = next;
        t = t_next;
        // After the first instant that a rate hit, a periodic schedule runs from its cycle; with
        // time events, from the first such instant after the last of them has fired (a table's
        // samples end with the table). Not at the last event's own instant: it need not be one
        // of the schedule's, and the cycle would repeat its offset.
        if (!cycle_tried && periodic_instant) {
          cycle_tried = true;
          cycle_ready = build_cycle(tick);
        }
      }
      stats_.t_reached = t;
      if (stats_.instants >= next_check) {
        next_check = stats_.instants + 256;
        if (interrupt != nullptr && interrupt->load(std::memory_order_relaxed)) {
          result.status = RunResult::Status::kInterrupted;
          result.message = "interrupted at t = " + seconds_text(stats_.t_reached) + " s";
          break;
        }
        if (progress_) {
          const auto now = Clock::now();
          if (now - last_progress > std::chrono::milliseconds(200)) {
            last_progress = now;
            progress_(static_cast<double>(tick) / static_cast<double>(end_tick_));
          }
        }
      }
    }
  } catch (const RunError& e) {
    result.status = RunResult::Status::kFailed;
    result.message = e.what();
    if (const auto* solver = dynamic_cast<const SolverError*>(&e)) {
      const std::string advice = solver_advice(solver->call(), solver->flag_name());
      if (!advice.empty()) result.message += "; " + advice;
    }
    const std::string culprit = failure_culprit();
    if (!culprit.empty() && result.message.find(culprit) == std::string::npos) {
      result.message += "; " + culprit;
    }
    stats_.t_reached = e.time();
  }
  if (integrator_) stats_.solver = integrator_->stats();
  std::vector<ImageValue> images;
  CollectingSink sink(result.metrics, images);
  for (int v = 0; v < n; ++v) diagram_.block(v).report(sink);
  // A log that keeps images (the HDF5 run file) gets them before its caller closes it.
  if (auto* image_log = dynamic_cast<ImageSink*>(log_); image_log != nullptr) {
    for (const auto& image : images) image_log->image(image);
  }
  stats_.wall_time = std::chrono::duration<double>(Clock::now() - wall_start).count();
  result.stats = stats_;
  log_ = nullptr;
  return result;
}

}  // namespace piezosim
