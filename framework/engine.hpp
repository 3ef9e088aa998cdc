// The engine: a discrete-event scheduler wrapped around a continuous integrator (DESIGN §3).
// This pseudocode is the one statement of the step order; framework/block.hpp and the docs
// (architecture.md, user-guide.md) refer to it.
//
// Time is int64 ticks (framework/time_base.hpp). The event queue holds the next sample hit of
// every rate group (blocks sharing period and offset), every scheduled time event of a block,
// every log time and t_end. A run is, in pseudocode:
//
//   initialize every block (discrete memory, initial continuous state x0)
//   t = 0
//   loop:
//     ── the instant t (all of it happens at the same t, in this order) ──
//     1. the continuous state has been advanced exactly to t (or is x0)
//     2. blocks with a time event due at t switch mode            (on_time_event)
//     3. outputs are evaluated in the sorted order (Diagram::output_order: per-output reads may
//        place a block twice); a discrete block that hits at t computes its new output; else holds
//     4. the values at t are logged (a logged zero-order-hold output at a hit is the new value)
//     5. discrete blocks that hit update their state                (update)
//        blocks with memory and no rate of their own accept the inputs (commit)
//     6. if anything hit or switched, the integrator is reset at t (no stale FSAL stage or
//        error history across the jump of its inputs)
//     if t == t_end: stop
//     ── between instants ──
//     t_next = the earliest entry of the event queue
//     the solver advances the continuous state to exactly t_next (tstop); in the solver's
//     trial stages only the blocks the derivatives depend on are evaluated (ctx.major false);
//     when a zero crossing is located at t_z < t_next: outputs at t_z, the block handles it
//     (on_zero_crossing may change its mode or state), log, commit, reset, continue;
//     when a block with memory is fed continuously, or signals are logged at every step, the
//     solver returns after each accepted step: outputs, log, commit
//     t = t_next
//
// The state gets from one instant to the next in one of three ways, each giving what the
// loop above states:
//   - the solver, as above; a [log] period's rows strictly between instants are then read off
//     its dense output (interpolated state, continuous outputs evaluated with ctx.major false,
//     logged) instead of being instants of their own (engine/log_axes.cpp, log_dense);
//   - exact discretisation: a linear block whose inputs are held between instants (or come
//     from a linear generator) is not integrated; at t_next its state becomes
//     x ← Φ(T)x + Γ(T)u, T = t_next − t (framework/exact_step.hpp);
//   - the precomputed cycle: with no solver, no time events left to fire and no log window the
//     instants
//     repeat with the hyperperiod of the rates and log period; the plans, log rows due and
//     exact transitions of one hyperperiod are worked out once and replayed, bit for bit what
//     the loop computes (engine/cycle.cpp; tests/framework/engine/cycle_test.cpp).
//
// The engine's sources are split by job under framework/engine/: setup.cpp (resolved once),
// instant.cpp (the instant and the solver's interval), log_axes.cpp (when an axis is due:
// LogAxis::due, one rule for both paths), cycle.cpp, failure.cpp, run.cpp (the loop).
//
// Hits shared by several rates happen in one instant: every block that hits is evaluated in
// the one sorted order (so a 1 kHz block fed by a 3 kHz block sees that block's new output),
// then all of them update in the same order.
//
// Failures: a solver error or a non-finite state or output stops the run with a RunError that
// names the time, the solver's reason, and the first block (in sorted order) whose state or
// output is not finite. Everything logged up to then stays in the file.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/diagram.hpp"
#include "framework/exact_step.hpp"
#include "framework/log_sink.hpp"
#include "framework/scenario.hpp"
#include "framework/time_base.hpp"
#include "solvers/integrator.hpp"

namespace piezosim {

struct RunStatistics {
  SolverStats solver;
  long instants = 0;        ///< event-queue instants processed
  long sample_hits = 0;     ///< block sample hits (one per block per hit)
  long time_events = 0;     ///< scheduled block events
  long zero_crossings = 0;  ///< located state events
  long logged_rows = 0;     ///< rows appended over all time axes
  long dense_rows = 0;      ///< of those, rows read off the solver's interpolant
  long cycle_instants = 0;  ///< of the instants, those run from a precomputed cycle
  double wall_time = 0.0;   ///< s
  double t_reached = 0.0;   ///< s
};

struct RunResult {
  enum class Status { kCompleted, kFailed, kInterrupted };
  Status status = Status::kCompleted;
  std::string message;  ///< the failure, when status != kCompleted
  RunStatistics stats;
  std::vector<MetricValue> metrics;
};

/// Receives a warning's text (one sentence, no "warning:" prefix, no newline).
using WarningCallback = std::function<void(const std::string&)>;

class Simulator final : private OdeProblem {
 public:
  /// Prepares a run of `diagram` (which must outlive the simulator) with the scenario's solver,
  /// horizon and log settings. @throws ScenarioError for log entries naming unknown ports, or
  /// mri's fast blocks without states. `warn` (if set) receives what the caller may want to tell
  /// the user (times rounded to 1 ps); the library prints nothing.
  Simulator(Diagram& diagram, const Scenario& scenario, const WarningCallback& warn = {});
  ~Simulator() override;

  /// Runs from t = 0 to t_end. Logs to `log` when non-null (declares its axes and signals,
  /// calls begin(), appends rows; the caller closes it). Solver failures and non-finite values
  /// are returned as kFailed, not thrown; `interrupt` (if set) is polled at every instant.
  RunResult run(LogSink* log, const std::atomic<bool>* interrupt = nullptr);

  /// A strictly periodic schedule (no solver, no time events left, no log window) runs from a cycle
  /// of instants worked out once (on by default). Off, every instant takes the general path,
  /// which the cycle reproduces bit for bit (tests compare the two).
  void set_cycles(bool on) { cycles_enabled_ = on; }

  /// Whether a run without a file still computes the outputs that only the log reads (on by
  /// default, so that the signals hold their final values for a caller that inspects them). A
  /// metrics-only sweep turns it off: its runs only report metrics and statistics.
  void set_log_only_outputs(bool on) { log_only_outputs_ = on; }

  /// Called about every 0.2 s of wall time with the fraction of t_end done.
  void set_progress_callback(std::function<void(double)> cb) { progress_ = std::move(cb); }

  const TimeBase& time_base() const { return time_base_; }
  const SolverSettings& solver_settings() const { return settings_; }
  /// Human-readable solver name ("ERKStep …"), after run().
  const std::string& solver_description() const { return solver_description_; }
  /// Names of the blocks advanced by exact discretisation instead of the solver.
  std::vector<std::string> exact_block_names() const;

 private:
  struct RateGroup;
  struct TimeEventSource;
  struct LogAxis;
  /// What one instant does, for one pattern of rate groups hitting (and whether anything
  /// changed): resolved once per pattern, so that an instant only walks three short lists.
  struct InstantPlan {
    struct AfterLog {
      Block* block;
      bool update;  ///< the block hits: update()
      bool commit;  ///< the block has memory and its inputs may have changed: commit()
    };
    std::uint64_t hit_mask = 0;  ///< bit k: group k hits
    bool changed = false;
    std::vector<Block*> outputs;  ///< output() in the sorted order
    std::vector<AfterLog> after_log;
    long sample_hits = 0;
  };

  /// One instant of a cycle: what the general path would work out for it from the rates.
  struct CycleInstant {
    std::int64_t delta = 0;      ///< ticks after the previous instant
    std::size_t plan = 0;        ///< index in plans_
    std::uint32_t due_axes = 0;  ///< bit k: axes_[k] logs a row
    // The plan's lists, resolved by run_cycles (plans_ may grow between calls).
    Block* const* outputs = nullptr;
    Block* const* outputs_end = nullptr;
    const InstantPlan::AfterLog* after_log = nullptr;
    const InstantPlan::AfterLog* after_log_end = nullptr;
  };

  // OdeProblem
  void rhs(double t, const double* x, double* dxdt, Partition part) override;
  void roots(double t, const double* x, double* g) override;

  // Setup (engine/setup.cpp).
  void make_time_base(const WarningCallback& warn);
  /// The index in groups_ of the rate group with this period and offset, or −1.
  int group_index(const Rational& period, const Rational& offset) const;
  void make_rate_groups();  ///< and the time events, and each block's signal-rate group
  /// @throws ScenarioError when the rates, periodic time events and log period would make more
  /// instants than [simulation] max_instants.
  void check_instants() const;
  void partition_mri();
  /// mri: warns of every feedback loop of continuous signals with state blocks on both sides
  /// of the partition.
  void warn_partition_cuts_loops(const WarningCallback& warn) const;
  /// The (block, output port) of every logged signal. @throws ScenarioError for unknown names.
  std::vector<std::pair<int, int>> resolve_log_signals() const;
  void make_log_axes(const std::vector<std::pair<int, int>>& selected);
  /// @throws ScenarioError when the axes with known times would log more than [log] max_rows.
  void check_log_rows() const;
  /// OutputPort::needed: connected to an input that reads the port (not a generator input of
  /// an exact block without feedthrough), or logged. After select_exact_blocks().
  void mark_needed_outputs(const std::vector<std::pair<int, int>>& logged);
  void select_exact_blocks();
  const InstantPlan& plan_for(std::uint64_t hit_mask, bool changed);
  /// Plans are kept from the second instant on, while a hit pattern fits the 64-bit mask.
  bool plans_cacheable() const { return !first_instant_ && groups_.size() <= 64; }
  void process_instant(std::int64_t tick, double t);
  /// Advances the continuous state from the instant at from_tick (t_from s) to the one at
  /// stop_tick (t_stop s).
  void advance_to(std::int64_t from_tick, double t_from, std::int64_t stop_tick, double t_stop);
  /// Dense logging: a log time of the axis lies before stop_tick (and in the window).
  bool dense_log_pending(std::int64_t stop_tick) const;
  /// Dense logging: logs the rows in (from_tick, stop_tick) up to t_reached from the interpolant;
  /// t_from is from_tick in seconds.
  void log_dense(std::int64_t from_tick, double t_from, std::int64_t stop_tick, double t_reached);
  /// Whether a time event is still to fire (the heap's earliest is not "never").
  bool time_events_pending() const;
  /// The instants of one hyperperiod of the rates after the instant at `tick` (cycle_), when
  /// the schedule is strictly periodic and the cycle is short; false otherwise.
  bool build_cycle(std::int64_t tick);
  /// Runs whole cycles from the instant at `tick` (t s), about 256 instants' worth, while they
  /// fit before t_end; both are left at the last instant run.
  void run_cycles(std::int64_t& tick, double& t);
  /// A cycle instant's log rows (bit k of due_axes: axes_[k]).
  void log_cycle_rows(std::uint32_t due_axes, double t);
  void after_step(double t, bool is_zero_crossing);
  /// The rows due at t: at an instant (`instant`) or after a solver step.
  void log_axes_at(double t, bool instant);
  /// Declares the axes and signals on log_ and begins it.
  void declare_log();
  /// One row of `axis` at t: its time and every signal on it (log_ set).
  void append_row(const LogAxis& axis, double t);
  void check_finite(double t) const;
  void check_finite_at(double t, const double* x) const;
  /// check_finite_at's failure, out of line so that the check itself stays small.
  [[noreturn]] [[gnu::cold]] [[gnu::noinline]] void throw_non_finite(double t,
                                                                     const double* x) const;
  std::string non_finite_block(const double* x) const;
  /// After a failure: the block whose state or output is not finite, or else the one whose
  /// derivative is not finite, or else the one with the largest state.
  std::string failure_culprit();
  void evaluate(const std::vector<int>& list, const Context& ctx);

  Diagram& diagram_;
  const Scenario& scenario_;
  SolverSettings settings_;
  TimeBase time_base_;
  std::int64_t end_tick_ = 0;
  std::unique_ptr<Integrator> integrator_;
  std::string solver_description_;
  std::vector<double> x_;  ///< engine copy of the continuous state (initial, or after events)
  std::vector<double> root_values_;
  std::vector<int> root_fired_;
  /// Chattering (a relay with no hysteresis in a loop that reverses at its switching point):
  /// zero crossings that follow each other within kChatterWindow·max(t, t_end) s. Past
  /// kMaxChatter in a row the run fails naming the block, instead of spinning forever.
  static constexpr int kMaxChatter = 1000;
  static constexpr double kChatterWindow = 1e-12;
  int chatter_count_ = 0;
  double last_crossing_t_ = -1.0;
  /// Counts a zero crossing of block `v` at t. @throws RunError when the crossings chatter.
  void count_crossing(int v, double t);

  std::vector<std::unique_ptr<RateGroup>> groups_;
  std::vector<TimeEventSource> time_events_;
  std::vector<std::unique_ptr<LogAxis>> axes_;
  std::vector<std::pair<int, int>> logged_;  ///< (block, output port) of every logged signal
  bool log_only_outputs_ = true;
  std::vector<int> group_of_block_;       ///< −1 when the block is not discrete
  std::vector<int> rate_group_of_block_;  ///< group hitting at the block's signal rate, or −1
  std::vector<int> commit_continuous_;    ///< needs_commit blocks with continuous rate
  std::vector<int> integrated_blocks_;    ///< state blocks the solver integrates
  std::vector<int> exact_blocks_;         ///< linear blocks with held inputs, advanced exactly
  std::vector<std::unique_ptr<ExactLinearStep>> exact_steps_;
  std::vector<int> fast_blocks_;  ///< mri: state blocks in the fast partition
  std::vector<int> slow_blocks_;
  std::vector<std::int64_t> extra_stops_;  ///< log window edges
  std::vector<InstantPlan> plans_;
  std::size_t last_plan_ = 0;
  InstantPlan scratch_plan_;  ///< the first instant's, and any when there are > 64 groups
  double log_t_from_ = 0.0;   ///< s
  double log_t_to_ = 0.0;     ///< s (infinity: to the end)
  std::int64_t log_to_tick_ = 0;
  LogAxis* dense_axis_ = nullptr;  ///< the period axis when its rows come from dense output
  std::vector<double> dense_x_;    ///< the interpolated state of one dense row
  std::vector<CycleInstant> cycle_;
  std::vector<int> cycle_transitions_;  ///< per cycle instant, per exact step: its cache index
  std::vector<ExactLinearStep*> cycle_steps_;  ///< exact_steps_, as plain pointers
  std::int64_t cycle_ticks_ = 0;               ///< the hyperperiod
  long cycle_sample_hits_ = 0;
  bool cycles_enabled_ = true;
  bool one_step_ = false;
  bool first_instant_ = true;
  LogSink* log_ = nullptr;
  RunStatistics stats_;
  std::function<void(double)> progress_;
};

}  // namespace piezosim
