// The engine's setup (framework/engine.hpp): the time base, rate groups, time events, the MRI
// partition, the log's signals and axes, the blocks advanced exactly, which outputs are read.
// Everything a run looks up is resolved here, once.
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/strong_components.hpp>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <memory>

#include "framework/engine/parts.hpp"
#include "framework/registry.hpp"
#include "framework/time_range.hpp"

namespace piezosim {

using engine_detail::count_text;
using engine_detail::limit_text;
using engine_detail::seconds_text;

Simulator::Simulator(Diagram& diagram, const Scenario& scenario, const WarningCallback& warn)
    : diagram_(diagram), scenario_(scenario), settings_(scenario.solver.settings) {
  make_time_base(warn);
  make_rate_groups();
  check_instants();
  const LogSpec& log = scenario_.log;
  log_t_from_ = log.t_from.to_double();
  log_t_to_ = log.t_to ? log.t_to->to_double() : std::numeric_limits<double>::infinity();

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
  if (settings_.method == "mri") {
    partition_mri();
    if (warn) warn_partition_cuts_loops(warn);
  }

  const std::vector<std::pair<int, int>> selected = resolve_log_signals();
  make_log_axes(selected);  // before select_exact_blocks: a continuous axis sets one_step_
  select_exact_blocks();
  logged_ = selected;
  check_log_rows();
  mark_needed_outputs(logged_);
  if (log.mode != LogSpec::Mode::kPeriod) {
    // Window edges are instants of their own, so that the first and last rows of a
    // continuous log fall exactly on t_from and t_to.
    if (!log.t_from.is_zero()) extra_stops_.push_back(time_base_.ticks(log.t_from));
    if (log.t_to) extra_stops_.push_back(time_base_.ticks(*log.t_to));
  }
}

Simulator::~Simulator() = default;

void Simulator::make_time_base(const WarningCallback& warn) {
  std::vector<Rational> times;
  for (int v = 0; v < diagram_.size(); ++v) {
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
  if (!in_tick_range(time_base_, scenario_.t_end)) {
    // A horizon past the tick counter would wrap it: refused before anything is allocated.
    const double tick = 1.0 / static_cast<double>(time_base_.ticks_per_second());
    const double most = static_cast<double>(kMaxTicks) * tick;
    throw ScenarioError(
        scenario_.t_end_where,
        "t_end = " + seconds_text(scenario_.t_end.to_double()) + " s is " +
            count_text(ticks_approx(time_base_, scenario_.t_end)) + " ticks of this scenario's " +
            "time base (1 tick = " + seconds_text(tick) + " s); the tick counter holds at most " +
            count_text(static_cast<double>(kMaxTicks)) + " ticks, t_end <= " + seconds_text(most) +
            " s at this tick",
        "shorten t_end, or use periods with a coarser common tick (the tick is the reciprocal "
        "of the least common multiple of the periods' denominators, at most 1 ps)");
  }
  end_tick_ = time_base_.ticks(scenario_.t_end);
  if (!time_base_.exact() && warn) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", time_base_.max_rounding());
    warn(std::string("the periods of this scenario have no common tick up to 1 ps; times are "
                     "rounded to 1 ps (largest rounding ") +
         buf + " s)");
  }
}

int Simulator::group_index(const Rational& period, const Rational& offset) const {
  for (std::size_t k = 0; k < groups_.size(); ++k) {
    if (groups_[k]->period == period && groups_[k]->offset == offset) return static_cast<int>(k);
  }
  return -1;
}

void Simulator::make_rate_groups() {
  // Rate groups: blocks that share period and offset hit together.
  const int n = diagram_.size();
  group_of_block_.assign(static_cast<std::size_t>(n), -1);
  for (int v : diagram_.order()) {
    const Block& b = diagram_.block(v);
    if (b.sample_time().kind != SampleTime::Kind::kDiscrete) continue;
    const SampleTime& st = b.sample_time();
    int g = group_index(st.period, st.offset);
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
      src.order = time_events_.size();
      src.first = time_base_.ticks(ev.first);
      src.period = time_base_.ticks(ev.period);
      src.count = ev.count;
      time_events_.push_back(src);
    }
  }
  // The group whose hits change a discrete-rate signal's value (its commit times); −1 when
  // no block has that rate (a rate inherited from a source with an offset of its own).
  rate_group_of_block_.assign(static_cast<std::size_t>(n), -1);
  for (int v = 0; v < n; ++v) {
    const SignalRate& rate = diagram_.nodes()[static_cast<std::size_t>(v)].rate;
    if (rate.kind != SignalRate::Kind::kDiscrete) continue;
    rate_group_of_block_[static_cast<std::size_t>(v)] = group_index(rate.period, rate.offset);
  }
}

void Simulator::check_instants() const {
  // Each source's instants in [0, t_end], counted exactly in ticks; their sum bounds the run's
  // instants from above (an instant two sources share counts twice). The source with the most
  // is named: it is where a mistyped period or t_end shows.
  const std::int64_t end = end_tick_;
  // The hits first + k·period in [0, end] (k < count when count > 0); period 0: once.
  const auto hits = [end](std::int64_t first, std::int64_t period, std::int64_t count) {
    if (first < 0 || first > end) return 0.0;
    if (period <= 0) return 1.0;
    const std::int64_t later = (end - first) / period;  // hits after the first, exactly
    const double n = static_cast<double>(later) + 1.0;
    return count > 0 ? std::min(n, static_cast<double>(count)) : n;
  };
  double total = 0.0;
  double most = -1.0;
  std::string culprit;
  const SourceLocation* where = &scenario_.t_end_where;
  const auto count = [&](double n, const std::string& what, const SourceLocation* at) {
    total += n;
    if (n <= most) return;
    most = n;
    culprit = what;
    if (at != nullptr) where = at;
  };
  const auto block_where = [this](int v) -> const SourceLocation* {
    const BlockEntry* entry = diagram_.nodes()[static_cast<std::size_t>(v)].entry;
    return entry != nullptr ? &entry->where : nullptr;
  };
  const auto block_text = [this](int v) {
    const Block& b = diagram_.block(v);
    return "block '" + b.name() + "' (" + b.type() + ")";
  };
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const RateGroup& grp = *groups_[g];
    const auto first =
        std::find(group_of_block_.begin(), group_of_block_.end(), static_cast<int>(g));
    const int v = static_cast<int>(first - group_of_block_.begin());
    count(
        hits(grp.offset_ticks, grp.period_ticks, 0),
        "sample hits of " + block_text(v) + " every " + seconds_text(grp.period.to_double()) + " s",
        block_where(v));
  }
  for (const TimeEventSource& te : time_events_) {
    count(hits(te.first, te.period, te.count), "time events of " + block_text(te.block),
          block_where(te.block));
  }
  const LogSpec& log = scenario_.log;
  const std::int64_t log_period = time_base_.ticks(log.period);
  if (log.mode == LogSpec::Mode::kPeriod && log_period > 0) {
    const std::int64_t period = log_period;
    const std::int64_t from = time_base_.ticks(log.t_from);
    const std::int64_t to = log.t_to ? std::min(time_base_.ticks(*log.t_to), end) : end;
    const std::int64_t first = (from + period - 1) / period * period;  // as Simulator::run
    if (first <= to) {
      const std::int64_t later = (to - first) / period;
      count(static_cast<double>(later) + 1.0,
            "log times every " + seconds_text(log.period.to_double()) + " s", &log.where);
    }
  }
  if (total <= static_cast<double>(scenario_.max_instants)) return;
  throw ScenarioError(
      *where,
      "the rates, time events and log times of this run schedule " + count_text(total) +
          " instants from t = 0 to t_end = " + seconds_text(scenario_.t_end.to_double()) + " s (" +
          count_text(most) + " of them " + culprit + "); the limit is max_instants = " +
          count_text(static_cast<double>(scenario_.max_instants)),
      "check the period and t_end (1e14 instants take weeks of CPU); or raise the limit with "
      "max_instants = " +
          limit_text(total) + " in [simulation]");
}

void Simulator::partition_mri() {
  settings_.fast_mask.assign(static_cast<std::size_t>(diagram_.state_size()), false);
  std::vector<bool> fast(static_cast<std::size_t>(diagram_.size()), false);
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
        settings_
            .fast_mask[static_cast<std::size_t>(b.state_offset()) + static_cast<std::size_t>(k)] =
            true;
      }
    } else {
      slow_blocks_.push_back(v);
    }
  }
}

void Simulator::warn_partition_cuts_loops(const WarningCallback& warn) const {
  // MRIStep evolves the slow states inside a slow step only through the forcing fixed at the
  // slow stages, so a loop closed through both partitions is stepped explicitly at the slow
  // step: a fast loop cut this way needs a slow step that resolves it, or the run goes
  // unstable (ch6_stage_probe: the probe's loop stays within `fast`). A loop counts only
  // through signals that vary inside a step (continuous rate): held values break it.
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
  const auto& nodes = diagram_.nodes();
  const std::size_t n = nodes.size();
  Graph g(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (const int d : nodes[i].drivers) {
      if (d < 0) continue;
      if (nodes[static_cast<std::size_t>(d)].rate.kind != SignalRate::Kind::kContinuous) continue;
      boost::add_edge(static_cast<std::size_t>(d), i, g);
    }
  }
  std::vector<int> component(n);
  const int count = boost::strong_components(
      g, boost::make_iterator_property_map(component.begin(), boost::get(boost::vertex_index, g)));
  const auto names_in = [&](const std::vector<int>& blocks, int c) {
    std::string text;
    for (const int v : blocks) {
      if (component[static_cast<std::size_t>(v)] != c) continue;
      text += (text.empty() ? "" : ", ") + diagram_.block(v).name();
    }
    return text;
  };
  for (int c = 0; c < count; ++c) {
    const std::string fast = names_in(fast_blocks_, c), slow = names_in(slow_blocks_, c);
    if (fast.empty() || slow.empty()) continue;
    std::string loop;
    for (int v = 0; v < static_cast<int>(n); ++v) {
      if (component[static_cast<std::size_t>(v)] == c) {
        loop += (loop.empty() ? "" : ", ") + diagram_.block(v).name();
      }
    }
    warn("mri: the feedback loop through " + loop + " has state blocks in the fast partition (" +
         fast + ") and in the slow one (" + slow +
         "); the slow states see the loop only at the slow method's stages, so a fast loop "
         "needs a slow step (max_step) that resolves it; to avoid that, list all of them in "
         "[solver] fast, or none");
  }
}

std::vector<std::pair<int, int>> Simulator::resolve_log_signals() const {
  // Names are resolved now so that a typo fails before the run starts.
  const LogSpec& log = scenario_.log;
  const int n = diagram_.size();
  std::vector<std::pair<int, int>> selected;
  if (log.signals.empty()) {
    for (int v = 0; v < n; ++v) {
      for (std::size_t p = 0; p < diagram_.block(v).outputs().size(); ++p) {
        selected.emplace_back(v, static_cast<int>(p));
      }
    }
  } else {
    std::vector<std::string> names;
    names.reserve(static_cast<std::size_t>(n));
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
  return selected;
}

void Simulator::make_log_axes(const std::vector<std::pair<int, int>>& selected) {
  const LogSpec& log = scenario_.log;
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
          const int g = group_index(rate.period, rate.offset);
          std::string name = "discrete_" + seconds_text(rate.period.to_double());
          if (!rate.offset.is_zero()) name += "_offset_" + seconds_text(rate.offset.to_double());
          axis = &axis_for(LogAxis::Trigger::kGroup, g, name, rate.period.to_double());
          break;
        }
      }
    }
    axis->signals.push_back(LogAxis::Entry{v, p});
  }
}

void Simulator::check_log_rows() const {
  // Rows of the axes whose times are known in advance (a [log] period, a rate group); rows of
  // continuous and every-step axes depend on the solver's steps.
  const LogSpec& log = scenario_.log;
  const std::int64_t from = time_base_.ticks(log.t_from);
  const std::int64_t to = log.t_to ? std::min(time_base_.ticks(*log.t_to), end_tick_) : end_tick_;
  if (to < from) return;
  double rows = 0.0;
  for (const auto& a : axes_) {
    std::int64_t period = 0;
    std::int64_t offset = 0;
    if (a->trigger == LogAxis::Trigger::kPeriod) {
      period = a->period;
    } else if (a->trigger == LogAxis::Trigger::kGroup && a->group >= 0) {
      period = groups_[static_cast<std::size_t>(a->group)]->period_ticks;
      offset = groups_[static_cast<std::size_t>(a->group)]->offset_ticks;
    }
    if (period <= 0 || offset > to) continue;
    // Hits offset + k·period in [from, to]: k from ceil((from − offset)/period) to
    // floor((to − offset)/period); in doubles, as an estimate (exact below 2^53 rows).
    const double first =
        std::max(0.0, std::ceil(static_cast<double>(from - offset) / static_cast<double>(period)));
    const double last = std::floor(static_cast<double>(to - offset) / static_cast<double>(period));
    if (last >= first) rows += last - first + 1.0;
  }
  if (rows > static_cast<double>(log.max_rows)) {
    throw ScenarioError(
        log.where,
        "[log] would write " + count_text(rows) + " rows from t = " +
            seconds_text(log.t_from.to_double()) + " s to " + seconds_text(time_base_.seconds(to)) +
            " s; the limit is max_rows = " + count_text(static_cast<double>(log.max_rows)),
        "log less (a longer [log] period, a window t_from … t_to, fewer rates) or shorten t_end; "
        "or raise the limit with max_rows = " +
            limit_text(rows) + " in [log]");
  }
}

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
      if (node.drivers[p] < 0) continue;  // an unconnected optional input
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
      if (node.drivers[p] < 0) continue;  // an unconnected optional input: held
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

}  // namespace piezosim
