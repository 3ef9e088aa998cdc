#include "framework/engine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>

#include "framework/registry.hpp"

namespace piezosim {

struct Simulator::RateGroup {
  Rational period;
  Rational offset;
  std::int64_t period_ticks = 0;
  std::int64_t offset_ticks = 0;
  std::int64_t next = 0;
  bool hit_now = false;
};

struct Simulator::TimeEventSource {
  int block = 0;
  std::int64_t first = 0;
  std::int64_t period = 0;  ///< 0 = once
  std::int64_t next = -1;   ///< −1 = no more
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
};

namespace {

using Clock = std::chrono::steady_clock;

std::string seconds_text(double s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", s);
  return buf;
}

/// Adds v − v over n values into two lanes of `sums`: 0 for every finite v, NaN otherwise.
/// Two lanes at a time (GCC vector extension: one SSE2 subtract and add per pair, unaligned
/// loads; may_alias, since the values are doubles), with no branch per value.
using FinitePair = double __attribute__((vector_size(16), aligned(8), may_alias));
inline void add_finiteness(const double* v, std::size_t n, FinitePair& sums, double& tail) {
  std::size_t k = 0;
  for (; k + 2 <= n; k += 2) {
    const FinitePair a = *reinterpret_cast<const FinitePair*>(v + k);
    sums += a - a;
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

class CollectingSink final : public MetricSink {
 public:
  explicit CollectingSink(std::vector<MetricValue>& out) : out_(out) {}
  void metric(const std::string& block, const std::string& name, double value,
              const std::string& unit) override {
    out_.push_back(MetricValue{block, name, value, unit});
  }

 private:
  std::vector<MetricValue>& out_;
};

}  // namespace

Simulator::Simulator(Diagram& diagram, const Scenario& scenario)
    : diagram_(diagram), scenario_(scenario), settings_(scenario.solver.settings) {
  const int n = diagram_.size();
  std::vector<Rational> times;
  for (int v = 0; v < n; ++v) {
    const Block& b = diagram_.block(v);
    if (b.sample_time().kind == SampleTime::Kind::kDiscrete) {
      times.push_back(b.sample_time().period);
      times.push_back(b.sample_time().offset);
    }
    for (const auto& ev : b.time_events()) {
      times.push_back(ev.first);
      times.push_back(ev.period);
    }
  }
  const LogSpec& log = scenario_.log;
  if (log.mode == LogSpec::Mode::kPeriod) times.push_back(log.period);
  times.push_back(log.t_from);
  if (log.t_to) times.push_back(*log.t_to);
  time_base_ = TimeBase::for_times(times, scenario_.t_end);
  end_tick_ = time_base_.ticks(scenario_.t_end);
  if (!time_base_.exact()) {
    std::fprintf(stderr,
                 "piezosim: warning: the periods of this scenario have no common tick up to "
                 "1 ps; times are rounded to 1 ps (largest rounding %.3g s)\n",
                 time_base_.max_rounding());
  }

  // Rate groups: blocks that share period and offset hit together.
  group_of_block_.assign(static_cast<std::size_t>(n), -1);
  for (int v : diagram_.order()) {
    const Block& b = diagram_.block(v);
    if (b.sample_time().kind != SampleTime::Kind::kDiscrete) continue;
    const SampleTime& st = b.sample_time();
    int g = -1;
    for (std::size_t k = 0; k < groups_.size(); ++k) {
      if (groups_[k]->period == st.period && groups_[k]->offset == st.offset)
        g = static_cast<int>(k);
    }
    if (g < 0) {
      auto grp = std::make_unique<RateGroup>();
      grp->period = st.period;
      grp->offset = st.offset;
      grp->period_ticks = time_base_.ticks(st.period);
      grp->offset_ticks = time_base_.ticks(st.offset);
      if (grp->period_ticks <= 0) {
        throw ScenarioError(diagram_.nodes()[static_cast<std::size_t>(v)].entry->where,
                            "block '" + b.name() + "': period " + st.period.str() +
                                " s is shorter than the time resolution",
                            "use a period of at least 1 ps");
      }
      groups_.push_back(std::move(grp));
      g = static_cast<int>(groups_.size()) - 1;
    }
    group_of_block_[static_cast<std::size_t>(v)] = g;
  }
  for (int v = 0; v < n; ++v) {
    for (const auto& ev : diagram_.block(v).time_events()) {
      TimeEventSource src;
      src.block = v;
      src.first = time_base_.ticks(ev.first);
      src.period = time_base_.ticks(ev.period);
      time_events_.push_back(src);
    }
  }
  // The group whose hits change a discrete-rate signal's value (its commit times); −1 when
  // no block has that rate (a rate inherited from a source with an offset of its own).
  rate_group_of_block_.assign(static_cast<std::size_t>(n), -1);
  for (int v = 0; v < n; ++v) {
    const SignalRate& rate = diagram_.nodes()[static_cast<std::size_t>(v)].rate;
    if (rate.kind != SignalRate::Kind::kDiscrete) continue;
    for (std::size_t k = 0; k < groups_.size(); ++k) {
      if (groups_[k]->period == rate.period && groups_[k]->offset == rate.offset) {
        rate_group_of_block_[static_cast<std::size_t>(v)] = static_cast<int>(k);
      }
    }
  }
  log_t_from_ = scenario_.log.t_from.to_double();
  log_t_to_ = scenario_.log.t_to ? scenario_.log.t_to->to_double()
                                 : std::numeric_limits<double>::infinity();

  for (int v : diagram_.order()) {
    const auto& node = diagram_.nodes()[static_cast<std::size_t>(v)];
    if (node.block->needs_commit() && node.rate.kind == SignalRate::Kind::kContinuous) {
      commit_continuous_.push_back(v);
    }
  }
  one_step_ = !commit_continuous_.empty() || log.mode == LogSpec::Mode::kEveryStep;
  // Root finding sees only the signs at the ends of each step: a step that spans a rise and a
  // fall of g (a bounce integrated exactly, with a step that grows without bound) hides the
  // crossing. With zero crossings an unset max_step is therefore t_end/50, Simulink's "auto".
  // (Log times used to bound the steps as a side effect; dense output no longer does.)
  if (diagram_.root_count() > 0 && settings_.max_step <= 0.0 && settings_.method != "rk4") {
    settings_.max_step = scenario_.t_end.to_double() / 50.0;
  }

  // MRI partition.
  if (settings_.method == "mri") {
    settings_.fast_mask.assign(static_cast<std::size_t>(diagram_.state_size()), false);
    std::vector<bool> fast(static_cast<std::size_t>(n), false);
    for (const PortRef& f : scenario_.solver.fast_blocks) {
      const int v = diagram_.find(f.block);
      if (diagram_.block(v).continuous_state_size() == 0) {
        throw ScenarioError(f.where, "fast block '" + f.block + "' has no continuous state",
                            "list blocks with states (plants, integrators) in 'fast'");
      }
      fast[static_cast<std::size_t>(v)] = true;
    }
    for (int v : diagram_.state_blocks()) {
      const Block& b = diagram_.block(v);
      if (fast[static_cast<std::size_t>(v)]) {
        fast_blocks_.push_back(v);
        for (int k = 0; k < b.continuous_state_size(); ++k) {
          settings_.fast_mask[static_cast<std::size_t>(b.state_offset() + k)] = true;
        }
      } else {
        slow_blocks_.push_back(v);
      }
    }
  }

  // Log signals: resolve names now so that a typo fails before the run starts.
  std::vector<std::pair<int, int>> selected;
  if (log.signals.empty()) {
    for (int v = 0; v < n; ++v) {
      for (std::size_t p = 0; p < diagram_.block(v).outputs().size(); ++p) {
        selected.emplace_back(v, static_cast<int>(p));
      }
    }
  } else {
    std::vector<std::string> names;
    for (int v = 0; v < n; ++v) names.push_back(diagram_.block(v).name());
    for (const PortRef& ref : log.signals) {
      const int v = diagram_.find(ref.block);
      if (v < 0) {
        const std::string near = nearest_name(ref.block, names);
        throw ScenarioError(
            ref.where, "[log] names unknown block '" + ref.block + "'",
            near.empty() ? "log signals are \"block.port\"" : "did you mean '" + near + "'?");
      }
      const Block& b = diagram_.block(v);
      const int p = b.find_output(ref.port);
      if (p < 0) {
        std::vector<std::string> ports;
        std::string list;
        for (const auto& o : b.outputs()) {
          ports.push_back(o.name);
          list += (list.empty() ? "" : ", ") + o.name;
        }
        const std::string near = nearest_name(ref.port, ports);
        throw ScenarioError(
            ref.where,
            "[log]: block '" + b.name() + "' (" + b.type() + ") has no output '" + ref.port + "'",
            (near.empty() ? std::string() : "did you mean '" + near + "'? ") + "outputs: " + list);
      }
      for (const auto& [sv, sp] : selected) {
        if (sv == v && sp == p) {
          throw ScenarioError(ref.where, "[log] lists '" + ref.str() + "' twice",
                              "list each signal once");
        }
      }
      selected.emplace_back(v, p);
    }
  }
  const auto axis_for = [&](LogAxis::Trigger trig, int group, const std::string& name,
                            double sample_period) -> LogAxis& {
    for (auto& a : axes_) {
      if (a->trigger == trig && a->group == group) return *a;
    }
    auto a = std::make_unique<LogAxis>();
    a->trigger = trig;
    a->group = group;
    a->name = name;
    a->sample_period = sample_period;
    axes_.push_back(std::move(a));
    return *axes_.back();
  };
  for (const auto& [v, p] : selected) {
    LogAxis* axis = nullptr;
    if (log.mode == LogSpec::Mode::kPeriod) {
      axis = &axis_for(LogAxis::Trigger::kPeriod, -1, "log", log.period.to_double());
      axis->period = time_base_.ticks(log.period);
    } else if (log.mode == LogSpec::Mode::kEveryStep) {
      axis = &axis_for(LogAxis::Trigger::kStep, -1, "step", -1.0);
    } else {
      const SignalRate& rate = diagram_.nodes()[static_cast<std::size_t>(v)].rate;
      switch (rate.kind) {
        case SignalRate::Kind::kConstant:
          axis = &axis_for(LogAxis::Trigger::kConstant, -1, "constant", 0.0);
          break;
        case SignalRate::Kind::kContinuous:
          axis = &axis_for(LogAxis::Trigger::kContinuous, -1, "continuous", 0.0);
          one_step_ = true;
          break;
        case SignalRate::Kind::kMultiRate:
          axis = &axis_for(LogAxis::Trigger::kInstants, -1, "instants", 0.0);
          break;
        case SignalRate::Kind::kDiscrete: {
          int g = -1;
          for (std::size_t k = 0; k < groups_.size(); ++k) {
            if (groups_[k]->period == rate.period && groups_[k]->offset == rate.offset) {
              g = static_cast<int>(k);
            }
          }
          std::string name = "discrete_" + seconds_text(rate.period.to_double());
          if (!rate.offset.is_zero()) name += "_offset_" + seconds_text(rate.offset.to_double());
          axis = &axis_for(LogAxis::Trigger::kGroup, g, name, rate.period.to_double());
          break;
        }
      }
    }
    axis->signals.push_back(LogAxis::Entry{v, p});
  }
  select_exact_blocks();
  logged_ = selected;
  mark_needed_outputs(logged_);
  if (log.mode != LogSpec::Mode::kPeriod) {
    // Window edges are instants of their own, so that the first and last rows of a
    // continuous log fall exactly on t_from and t_to.
    if (!log.t_from.is_zero()) extra_stops_.push_back(time_base_.ticks(log.t_from));
    if (log.t_to) extra_stops_.push_back(time_base_.ticks(*log.t_to));
  }
}

Simulator::~Simulator() = default;

void Simulator::mark_needed_outputs(const std::vector<std::pair<int, int>>& logged) {
  const auto& nodes = diagram_.nodes();
  for (const auto& node : nodes) {
    for (auto& port : node.block->mutable_outputs()) port.needed = false;
  }
  const auto exact = [&](int v) {
    return std::find(exact_blocks_.begin(), exact_blocks_.end(), v) != exact_blocks_.end();
  };
  for (int v = 0; v < diagram_.size(); ++v) {
    const auto& node = nodes[static_cast<std::size_t>(v)];
    for (std::size_t p = 0; p < node.drivers.size(); ++p) {
      const auto& driver_node = nodes[static_cast<std::size_t>(node.drivers[p])];
      // An exact block takes a continuous input from its generator's state, not the port; it
      // reads the port only if its output depends on the input directly.
      if (exact(v) && driver_node.rate.kind == SignalRate::Kind::kContinuous &&
          !node.block->inputs()[p].feedthrough) {
        continue;
      }
      Block& driver = *driver_node.block;
      driver.mutable_outputs()[static_cast<std::size_t>(node.driver_ports[p])].needed = true;
    }
  }
  for (const auto& [v, p] : logged) {
    diagram_.block(v).mutable_outputs()[static_cast<std::size_t>(p)].needed = true;
  }
}

void Simulator::select_exact_blocks() {
  // A linear block is advanced exactly when every input is held between instants or comes
  // straight from a linear generator (a sine source: its state joins the exponential), and
  // nothing integrated or root-found reads its output inside an interval. When something needs
  // the solver's own steps (a memory block fed continuously, logging every step), the exact
  // blocks' values would be stale there: then exactness is kept only if no state is left to
  // integrate, so that there are no solver steps at all.
  const auto& nodes = diagram_.nodes();
  const auto in_list = [](const std::vector<int>& list, int v) {
    return std::find(list.begin(), list.end(), v) != list.end();
  };
  std::vector<int> exact, integrated;
  std::vector<std::vector<ExactLinearStep::InputSource>> sources;
  for (int v : diagram_.state_blocks()) {
    Block& b = diagram_.block(v);
    const auto& node = nodes[static_cast<std::size_t>(v)];
    bool ok = settings_.exact_linear && settings_.method != "mri" && b.zero_crossing_count() == 0 &&
              !in_list(diagram_.rhs_outputs(), v) && !in_list(diagram_.root_outputs(), v);
    std::vector<ExactLinearStep::InputSource> src(b.inputs().size());
    for (std::size_t p = 0; ok && p < b.inputs().size(); ++p) {
      const auto& driver = nodes[static_cast<std::size_t>(node.drivers[p])];
      if (driver.rate.kind != SignalRate::Kind::kContinuous) continue;
      Eigen::MatrixXd s, h;
      ok = driver.block->linear_generator(&s, &h);
      if (!ok) break;
      src[p].generator = driver.block.get();
      for (int q = 0; q < node.driver_ports[p]; ++q) {
        src[p].first_row += driver.block->outputs()[static_cast<std::size_t>(q)].width;
      }
    }
    Eigen::MatrixXd a, bm;
    if (ok && b.linear_dynamics(&a, &bm)) {
      exact.push_back(v);
      sources.push_back(std::move(src));
    } else {
      integrated.push_back(v);
    }
  }
  if (one_step_ && !integrated.empty()) {
    integrated = diagram_.state_blocks();
    exact.clear();
    sources.clear();
  }
  integrated_blocks_ = integrated;
  exact_blocks_ = exact;
  for (std::size_t k = 0; k < exact_blocks_.size(); ++k) {
    exact_steps_.push_back(
        std::make_unique<ExactLinearStep>(diagram_.block(exact_blocks_[k]), sources[k]));
  }
}

std::vector<std::string> Simulator::exact_block_names() const {
  std::vector<std::string> names;
  for (int v : exact_blocks_) names.push_back(diagram_.block(v).name());
  return names;
}

void Simulator::evaluate(const std::vector<int>& list, const Context& ctx) {
  for (int v : list) diagram_.block(v).output(ctx);
}

void Simulator::rhs(double t, const double* x, double* dxdt, Partition part) {
  const Context ctx{t, x, false};
  evaluate(diagram_.rhs_outputs(), ctx);
  const auto derivs = [&](const std::vector<int>& blocks) {
    for (int v : blocks) {
      const Block& b = diagram_.block(v);
      b.derivatives(ctx, dxdt + b.state_offset());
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
    b.zero_crossings(ctx, g + k);
    k += b.zero_crossing_count();
  }
}

std::string Simulator::non_finite_block(const double* x) const {
  for (int v : diagram_.order()) {
    const Block& b = diagram_.block(v);
    for (int k = 0; x != nullptr && k < b.continuous_state_size(); ++k) {
      const double val = x[b.state_offset() + k];
      if (!std::isfinite(val)) {
        return "block '" + b.name() + "' (" + b.type() + "): state " + std::to_string(k) + " = " +
               seconds_text(val);
      }
    }
    for (const auto& o : b.outputs()) {
      for (int k = 0; k < o.width; ++k) {
        if (!std::isfinite(o.data[k])) {
          return "block '" + b.name() + "' (" + b.type() + "): output " + o.name + "[" +
                 std::to_string(k) + "] = " + seconds_text(o.data[k]);
        }
      }
    }
  }
  return {};
}

std::string Simulator::failure_culprit() {
  const double* x = integrator_ ? integrator_->state() : x_.data();
  std::string culprit = non_finite_block(x);
  if (!culprit.empty()) return "first non-finite value: " + culprit;
  if (!integrator_ || diagram_.state_size() == 0) return {};
  // The solver gave up before anything overflowed: look at the derivatives at the last
  // state, then at the largest state, to say which block drove it there.
  std::vector<double> dxdt(x_.size(), 0.0);
  try {
    rhs(integrator_->time(), x, dxdt.data(), Partition::kAll);
  } catch (const std::exception&) {
    return {};
  }
  int worst = -1;
  double worst_value = -1.0;
  for (int v : diagram_.state_blocks()) {
    const Block& b = diagram_.block(v);
    for (int k = 0; k < b.continuous_state_size(); ++k) {
      const double d = dxdt[static_cast<std::size_t>(b.state_offset() + k)];
      if (!std::isfinite(d)) {
        return "first non-finite value: block '" + b.name() + "' (" + b.type() +
               "): derivative of state " + std::to_string(k) + " = " + seconds_text(d);
      }
      const double mag = std::abs(x[b.state_offset() + k]);
      if (mag > worst_value) {
        worst_value = mag;
        worst = v;
      }
    }
  }
  if (worst < 0) return {};
  const Block& b = diagram_.block(worst);
  return "largest state: block '" + b.name() + "' (" + b.type() +
         ") at |x| = " + seconds_text(worst_value);
}

void Simulator::check_finite(double t) const {
  check_finite_at(t, integrator_ ? integrator_->state() : x_.data());
}

void Simulator::check_finite_at(double t, const double* x) const {
  const auto& sig = diagram_.signals();
  if (all_finite(sig.data(), sig.size(), x, static_cast<std::size_t>(diagram_.state_size())))
      [[likely]] {
    return;
  }
  throw_non_finite(t, x);
}

void Simulator::throw_non_finite(double t, const double* x) const {
  // The culprit is searched only when something is not finite.
  throw RunError(
      t, "a value became non-finite at t = " + seconds_text(t) + " s: " + non_finite_block(x));
}

void Simulator::append_row(const LogAxis& axis, double t) {
  log_->append_axis_row(axis.writer_index, t, axis.sources.data());
  ++stats_.logged_rows;
}

void Simulator::log_axes_at(double t, bool instant, bool solver_step) {
  if (log_ == nullptr) return;
  if (t < log_t_from_ || t > log_t_to_) return;
  bool wrote = false;
  for (auto& a : axes_) {
    bool due = false;
    switch (a->trigger) {
      case LogAxis::Trigger::kPeriod:
        due = instant && a->due_now;
        break;
      case LogAxis::Trigger::kGroup:
        due = instant && groups_[static_cast<std::size_t>(a->group)]->hit_now;
        break;
      case LogAxis::Trigger::kContinuous:
      case LogAxis::Trigger::kStep:
        due = instant || solver_step;
        break;
      case LogAxis::Trigger::kInstants:
        due = instant;
        break;
      case LogAxis::Trigger::kConstant:
        due = !a->done;
        a->done = true;
        break;
    }
    if (!due) continue;
    append_row(*a, t);
    wrote = true;
  }
  if (wrote) log_->flush_if_full();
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
  for (int v : diagram_.order()) {
    const auto& node = nodes[static_cast<std::size_t>(v)];
    const int group = group_of_block_[static_cast<std::size_t>(v)];
    const bool hits = group >= 0 && groups_[static_cast<std::size_t>(group)]->hit_now;
    // A discrete block between hits holds its output; a constant one is computed once.
    const bool held =
        (group >= 0 && !hits) || (node.rate.kind == SignalRate::Kind::kConstant && !first_instant_);
    // output() changes nothing but the outputs (the block contract): when nothing reads or
    // logs any of them (a metric's error signal) it is not called. A block without outputs
    // (a sink) keeps its calls.
    const auto& outputs = node.block->outputs();
    const bool unread =
        !outputs.empty() && std::none_of(outputs.begin(), outputs.end(),
                                         [](const Block::OutputPort& port) { return port.needed; });
    if (!held && !unread) plan.outputs.push_back(node.block.get());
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
  for (auto& te : time_events_) {
    if (te.next != tick) continue;
    diagram_.block(te.block).on_time_event(ctx);
    ++stats_.time_events;
    changed = true;
    te.next = te.period > 0 ? te.next + te.period : -1;
  }
  // Log times are instants whether or not a file is written, so that logging never changes
  // the solver's steps.
  for (auto& a : axes_) {
    a->due_now = a->trigger == LogAxis::Trigger::kPeriod && a->next == tick;
    if (a->due_now) a->next += a->period;
  }
  const bool last_fits = plans_cacheable() && last_plan_ < plans_.size() &&
                         plans_[last_plan_].hit_mask == hit_mask &&
                         plans_[last_plan_].changed == changed;
  const InstantPlan& plan = last_fits ? plans_[last_plan_] : plan_for(hit_mask, changed);
  for (Block* b : plan.outputs) b->output(ctx);
  check_finite(t);
  log_axes_at(t, true, false);
  for (const InstantPlan::AfterLog& step : plan.after_log) {
    if (step.update) step.block->update(ctx);
    if (step.commit) step.block->commit(ctx);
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

bool Simulator::build_cycle(std::int64_t tick) {
  // Without a solver, time events or a log window, every instant comes from a rate group or a
  // log period, so the instants after one that a rate or period hit repeat with the least
  // common multiple of the periods. Each of them gets the plan and log rows the general path
  // would work out, once, and the run then walks the cycle.
  constexpr std::size_t kMaxCycleInstants = 1024;
  cycle_.clear();
  cycle_transitions_.clear();
  if (!cycles_enabled_ || integrator_ || !time_events_.empty() || !extra_stops_.empty() ||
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
      bool due = false;
      switch (a.trigger) {
        case LogAxis::Trigger::kPeriod:
          due = axis_next[k] == next;
          if (due) axis_next[k] += a.period;
          break;
        case LogAxis::Trigger::kGroup:
          due = groups_[static_cast<std::size_t>(a.group)]->hit_now;
          break;
        case LogAxis::Trigger::kContinuous:
        case LogAxis::Trigger::kStep:
        case LogAxis::Trigger::kInstants:
          due = true;
          break;
        case LogAxis::Trigger::kConstant:
          break;  // logged at the first instant
      }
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
      for (Block* const* b = c.outputs; b != c.outputs_end; ++b) (*b)->output(ctx);
      // check_finite_at(), on the spans read once above.
      if (!all_finite(signals, signal_count, x, state_count)) [[unlikely]] {
        throw_non_finite(t_next, x);
      }
      if (logging && c.due_axes != 0) log_cycle_rows(c.due_axes, t_next);
      for (const InstantPlan::AfterLog* step = c.after_log; step != c.after_log_end; ++step) {
        if (step->update) step->block->update(ctx);
        if (step->commit) step->block->commit(ctx);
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

void Simulator::log_cycle_rows(std::uint32_t due_axes, double t) {
  if (log_ == nullptr || t < log_t_from_ || t > log_t_to_) return;
  for (std::size_t k = 0; k < axes_.size(); ++k) {
    if ((due_axes >> k & 1U) == 0) continue;
    append_row(*axes_[k], t);
  }
  log_->flush_if_full();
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
        fired = fired || root_fired_[static_cast<std::size_t>(k + i)] != 0;
      if (fired) {
        b.on_zero_crossing(ctx, x_.data() + b.state_offset(), root_fired_.data() + k);
        ++stats_.zero_crossings;
      }
      k += count;
    }
    x = x_.data();
  }
  const Context ctx{t, x, true};
  evaluate(diagram_.continuous_outputs(), ctx);
  check_finite(t);
  log_axes_at(t, false, true);
  for (int v : commit_continuous_) diagram_.block(v).commit(ctx);
  if (is_zero_crossing) integrator_->reset(t, x_.data());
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

RunResult Simulator::run(Hdf5Log* log, const std::atomic<bool>* interrupt) {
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
  for (auto& te : time_events_) te.next = te.first;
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

  if (log_ != nullptr) {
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
    log_->begin();
  }

  integrator_.reset();
  dense_axis_ = nullptr;
  root_fired_.assign(static_cast<std::size_t>(diagram_.root_count()), 0);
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
      std::string names;
      for (const auto& n : exact_block_names()) names += (names.empty() ? "" : ", ") + n;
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
        for (const auto& te : time_events_) {
          if (te.next > tick) next = std::min(next, te.next);
        }
        for (const auto& a : axes_) {
          if (a.get() == dense_axis_) continue;  // read off the interpolant, not stopped at
          if (a->trigger == LogAxis::Trigger::kPeriod && a->next > tick && a->next <= to_tick) {
            next = std::min(next, a->next);
          }
        }
        for (std::int64_t s : extra_stops_) {
          if (s > tick) next = std::min(next, s);
        }
        // One tick-to-seconds division per instant, passed on to everything that needs it.
        const double t_next = time_base_.seconds(next);
        advance_to(tick, t, next, t_next);
        process_instant(next, t_next);
        tick = next;
        t = t_next;
        // After the first instant that a rate hit, a periodic schedule runs from its cycle.
        if (!cycle_tried) {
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
    const std::string culprit = failure_culprit();
    if (!culprit.empty() && result.message.find(culprit) == std::string::npos) {
      result.message += "; " + culprit;
    }
    stats_.t_reached = e.time();
  }
  if (integrator_) stats_.solver = integrator_->stats();
  CollectingSink sink(result.metrics);
  for (int v = 0; v < n; ++v) diagram_.block(v).report(sink);
  stats_.wall_time = std::chrono::duration<double>(Clock::now() - wall_start).count();
  result.stats = stats_;
  log_ = nullptr;
  return result;
}

}  // namespace piezosim
