// The block API: what a block declares and what the engine calls.
//
// A block type is a class derived from Block with
//   - a static `description()` — type name, one-line doc, ports, parameters (with units,
//     defaults, ranges and docs) — the single source for `piezosim blocks`, `describe` and
//     docs/blocks.md, and
//   - a constructor taking `const BlockArgs&` that reads its parameters and declares what the
//     description cannot know in advance (state sizes, sample time, variadic ports).
// It registers itself with one line in its .cpp: `PZ_REGISTER_BLOCK(ClassName);`.
//
// Values live outside the block: every output port is a slice of the engine's contiguous signal
// buffer, every input port points at the slice of the output that drives it, and the continuous
// state is a slice of the solver's state vector (passed in through the Context, because the
// solver evaluates trial states). Discrete state may live in members; `initialize()` resets it.
//
// The calls a block may implement (the order in which the engine makes them at one instant,
// and how it advances between instants, is stated once, in framework/engine.hpp):
//   on_time_event()  — a scheduled event of this block is due (mode switch of a source)
//   output()         — const: compute outputs from t, state and inputs. Pure: it may be called
//                      at trial stages (ctx.major == false), twice at one instant, or not at
//                      all; a block that caches across calls declares the cache `mutable` and
//                      keeps it correct in all three cases (trajectory.sine, control.pid)
//   update()         — discrete blocks at their sample hits: advance discrete state
//   commit()         — blocks with memory but no rate of their own: accept the present input
//   derivatives()    — continuous blocks, at every solver stage
//   zero_crossings() / on_zero_crossing() — state events located by the solver's root finding
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "framework/parameter.hpp"
#include "framework/rational.hpp"
#include "framework/time_base.hpp"

namespace piezosim {

/// A port width that is inferred at build time from the connected driver.
inline constexpr int kInferredWidth = 0;

/// Documentation and defaults of one port.
struct PortSpec {
  std::string name;
  int width = 1;            ///< fixed width, or kInferredWidth
  std::string unit;         ///< SI unit of the signal
  std::string doc;          ///< one line
  bool feedthrough = true;  ///< inputs only: the outputs depend on this input at the same instant
  bool declared_by_block = false;  ///< doc only; the constructor declares it (variadic ports)
  /// Inputs only: may be left unconnected; it then reads `default_value` (every element).
  bool optional = false;
  double default_value = 0.0;
  /// Outputs only, when `reads_declared`: the inputs this output reads at the same instant
  /// (a subset of the feedthrough inputs). Undeclared: it reads every feedthrough input.
  std::vector<std::string> reads;
  bool reads_declared = false;
};

/// The static description of a block type.
struct BlockDescription {
  BlockDescription() = default;
  BlockDescription(std::string type_name, std::string one_line_doc)
      : type(std::move(type_name)), doc(std::move(one_line_doc)) {}

  std::string type;  ///< "<family>.<name>", e.g. "plant.second_order"
  std::string doc;   ///< one line
  std::vector<PortSpec> inputs;
  std::vector<PortSpec> outputs;
  std::vector<ParamSpec> params;
  std::string plot;  ///< how piezosim.plot draws this block ("hysteresis", "tracking", …); empty:
                     ///< signals only

  BlockDescription& input(std::string name, int width, std::string unit, std::string doc,
                          bool feedthrough = true);
  /// An input that may be left unconnected: it then reads `default_value`, with its declared
  /// width (width 1 if the width is inferred).
  BlockDescription& optional_input(std::string name, int width, std::string unit, std::string doc,
                                   double default_value = 0.0, bool feedthrough = true);
  BlockDescription& output(std::string name, int width, std::string unit, std::string doc);
  /// Per-output feedthrough, for the output declared last:
  /// `.output("mode", 1, "", "…").reads({"r", "y"})` — that output reads only these inputs at
  /// the same instant (ordering and algebraic loops then follow output → input pairs).
  /// Without reads(), an output reads every feedthrough input.
  BlockDescription& reads(std::vector<std::string> inputs);
  /// A family of ports the constructor declares itself (math.sum's u1, u2, …).
  BlockDescription& variadic_input(std::string pattern, std::string unit, std::string doc,
                                   bool feedthrough = true);
  BlockDescription& variadic_output(std::string pattern, std::string unit, std::string doc);
  BlockDescription& param(ParamSpec spec);
  BlockDescription& plot_as(std::string kind);

  const ParamSpec* find_param(const std::string& name) const;
};

/// When a block's outputs change.
struct SampleTime {
  enum class Kind {
    kInherited,   ///< algebraic: evaluated whenever its inputs may have changed
    kContinuous,  ///< changes continuously in time (has continuous state or depends on t)
    kDiscrete,    ///< changes only at t = offset + k·period (zero-order hold in between)
    kConstant,    ///< never changes after initialization
  };
  Kind kind = Kind::kInherited;
  Rational period{0, 1};
  Rational offset{0, 1};

  static SampleTime inherited() { return {}; }
  static SampleTime continuous() { return {Kind::kContinuous, {}, {}}; }
  static SampleTime constant() { return {Kind::kConstant, {}, {}}; }
  static SampleTime discrete(Rational period, Rational offset = {0, 1}) {
    return {Kind::kDiscrete, period, offset};
  }
};

/// What the engine passes to every call.
struct Context {
  double t = 0.0;             ///< s
  const double* x = nullptr;  ///< the whole continuous state vector being evaluated
  bool major = true;          ///< false inside solver trial stages: do not change memory
  /// At an instant of the schedule (a rate's hit, a log period, a time event): t as an exact
  /// integer tick of `time_base`, t = time_base->seconds(tick). −1 (and no time base) at solver
  /// stages, solver steps and dense log rows. Lets a source step exactly from instant to
  /// instant (trajectory.sine); blocks that only need t ignore it.
  std::int64_t tick = -1;
  const TimeBase* time_base = nullptr;
};

/// Where metric blocks put what they computed (/metrics/<block>/<name> in the output file).
class MetricSink {
 public:
  virtual ~MetricSink() = default;
  virtual void metric(const std::string& block, const std::string& name, double value,
                      const std::string& unit) = 0;
};

/// Everything a block constructor receives.
struct BlockArgs {
  std::string name;
  const BlockDescription* description = nullptr;
  const Parameters* params = nullptr;
};

/// A scheduled time event: at first + k·period (k = 0, 1, …; period zero = once). A periodic
/// event with a count fires `count` times (k < count), the last at first + (count − 1)·period:
/// a table's evenly spaced samples end with the table, not at t_end.
struct TimeEventSpec {
  Rational first;
  Rational period{0, 1};
  std::int64_t count = 0;  ///< occurrences of a periodic event; 0 = until t_end
};

class Block {
 public:
  /// Declares the ports of the description that are not `declared_by_block`.
  explicit Block(const BlockArgs& args);
  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  // ---- Calls made by the engine (see the header comment for the order). ----

  /// Called once when every input width is known; sets the widths of inferred outputs.
  /// The default gives every inferred output the width of input 0, and fails if inputs of
  /// inferred width disagree.
  virtual void finalize_widths();
  /// Resets discrete memory and writes the initial continuous state (x0 has
  /// continuous_state_size() entries). Called before every run.
  virtual void initialize(double* x0) { (void)x0; }
  /// Computes every output from ctx.t, the state and the inputs; changes no state.
  virtual void output(const Context& ctx) const = 0;
  /// Continuous blocks: writes dx/dt (continuous_state_size() entries).
  virtual void derivatives(const Context& ctx, double* dxdt) const {
    (void)ctx;
    (void)dxdt;
  }
  /// Discrete blocks: advances the discrete state at a sample hit, after output() and logging.
  virtual void update(const Context& ctx) { (void)ctx; }
  /// Blocks with memory (needs_commit()): accepts the present inputs at a major time.
  virtual void commit(const Context& ctx) { (void)ctx; }
  /// A time event of this block is due at ctx.t: switch mode before outputs are evaluated.
  virtual void on_time_event(const Context& ctx) { (void)ctx; }
  /// Writes zero_crossing_count() values whose sign changes are events.
  virtual void zero_crossings(const Context& ctx, double* g) const {
    (void)ctx;
    (void)g;
  }
  /// A zero crossing was located at ctx.t; `fired[i]` is +1 (rising), −1 (falling) or 0.
  /// The block may change its mode or its own continuous state `x` (block-local slice).
  virtual void on_zero_crossing(const Context& ctx, double* x, const int* fired) {
    (void)ctx;
    (void)x;
    (void)fired;
  }
  /// Reports metrics at the end of a run (or when it stops early).
  virtual void report(MetricSink& sink) const { (void)sink; }
  /// Linear time-invariant blocks: writes A (n×n) and B (n×m) of dx/dt = A x + B u, u the
  /// inputs concatenated in port order, and returns true. Where every input is held between
  /// instants, the engine then advances the state exactly (Φ = e^{AT}, Γ = ∫₀ᵀ e^{Aτ}dτ B)
  /// instead of integrating it. Call after finalize_widths().
  virtual bool linear_dynamics(Eigen::MatrixXd* a, Eigen::MatrixXd* b) const {
    (void)a;
    (void)b;
    return false;
  }
  /// Sources whose outputs solve a linear autonomous system (a sine, a ramp): writes S (k×k)
  /// and H (outputs flattened in port order × k) with y(t) = H z(t), dz/dt = S z, and returns
  /// true. A linear block fed by such a source is then still advanced exactly, together with
  /// z (the generator's state joins the exponential), instead of being integrated.
  virtual bool linear_generator(Eigen::MatrixXd* s, Eigen::MatrixXd* h) const {
    (void)s;
    (void)h;
    return false;
  }
  /// A linear generator's state z(t), k values, in closed form (no drift over a long run).
  virtual void generator_state(double t, double* z) const {
    (void)t;
    (void)z;
  }

  // ---- Introspection used by the engine and the loader. ----

  const std::string& name() const { return name_; }
  const std::string& type() const { return description_->type; }
  const BlockDescription& description() const { return *description_; }

  struct InputPort {
    std::string name;
    int width;
    bool feedthrough;
    std::string unit;
    const double* data = nullptr;  ///< set by the engine to the driving output's values
    bool optional = false;         ///< may be left unconnected
    double default_value = 0.0;    ///< what an unconnected optional input reads
    /// Set by the engine: false for an optional input nothing drives (data then points at
    /// width copies of default_value).
    bool connected = true;
  };
  struct OutputPort {
    std::string name;
    int width;
    std::string unit;
    double* data = nullptr;  ///< set by the engine: a slice of the signal buffer
    /// Set by the engine: false when nothing reads this port (no connection, not logged), so
    /// that a block may skip computing it; its value is then unspecified.
    bool needed = true;
    /// When `reads_declared`: the input ports this output reads at the same instant.
    /// Otherwise it reads every feedthrough input.
    std::vector<int> reads;
    bool reads_declared = false;
  };

  const std::vector<InputPort>& inputs() const { return inputs_; }
  const std::vector<OutputPort>& outputs() const { return outputs_; }
  std::vector<InputPort>& mutable_inputs() { return inputs_; }
  std::vector<OutputPort>& mutable_outputs() { return outputs_; }
  int find_input(const std::string& port) const;   ///< −1 if absent
  int find_output(const std::string& port) const;  ///< −1 if absent
  /// Whether output `output` reads input `input` at the same instant: the input has
  /// feedthrough and, where the output declares what it reads, is one of those.
  bool output_reads(int output, int input) const;

  const SampleTime& sample_time() const { return sample_time_; }
  int continuous_state_size() const { return continuous_state_size_; }
  int zero_crossing_count() const { return zero_crossing_count_; }
  const std::vector<int>& zero_crossing_directions() const { return zero_crossing_directions_; }
  bool needs_commit() const { return needs_commit_; }
  const std::vector<TimeEventSpec>& time_events() const { return time_events_; }

  /// Set by the engine: offset of this block's slice in the continuous state vector.
  void set_state_offset(int offset) { state_offset_ = offset; }
  int state_offset() const { return state_offset_; }

 protected:
  // ---- Declarations, for constructors. ----
  int declare_input(std::string name, int width, std::string unit = {}, bool feedthrough = true);
  /// "u1", "y2", …: the name of the `number`-th of a block's numbered ports.
  static std::string numbered_port(const char* stem, std::size_t number);
  /// An input that may be left unconnected (see BlockDescription::optional_input).
  int declare_optional_input(std::string name, int width, std::string unit,
                             double default_value = 0.0, bool feedthrough = true);
  int declare_output(std::string name, int width, std::string unit = {});
  /// Per-output feedthrough (see BlockDescription::reads): output `output` reads only the
  /// input ports `inputs` at the same instant.
  void declare_output_reads(int output, std::vector<int> inputs);
  void set_input_width(int port, int width) { inputs_[port].width = width; }
  void set_output_width(int port, int width) { outputs_[port].width = width; }
  /// A unit fixed by a parameter rather than by the description (trajectory sources' `unit`).
  void set_output_unit(int port, std::string unit) { outputs_[port].unit = std::move(unit); }
  void declare_continuous_state(int size) { continuous_state_size_ = size; }
  /// `directions[i]`: +1 only rising, −1 only falling, 0 both.
  void declare_zero_crossings(int count, std::vector<int> directions = {});
  void set_sample_time(SampleTime st) { sample_time_ = st; }
  void declare_time_event(TimeEventSpec ev) { time_events_.push_back(ev); }
  void set_needs_commit() { needs_commit_ = true; }

  // ---- Fast accessors, for evaluation calls. ----
  const double* in(int port) const { return inputs_[port].data; }
  double* out(int port) const { return outputs_[port].data; }
  int in_width(int port) const { return inputs_[port].width; }
  /// Whether something drives input `port` (false only for an unconnected optional input).
  bool input_connected(int port) const { return inputs_[port].connected; }
  int out_width(int port) const { return outputs_[port].width; }
  /// Whether anything reads output `port` (see OutputPort::needed).
  bool output_needed(int port) const { return outputs_[port].needed; }
  /// This block's continuous state inside ctx.x.
  const double* state(const Context& ctx) const { return ctx.x + state_offset_; }

 private:
  std::string name_;
  const BlockDescription* description_;
  std::vector<InputPort> inputs_;
  std::vector<OutputPort> outputs_;
  SampleTime sample_time_;
  int continuous_state_size_ = 0;
  int zero_crossing_count_ = 0;
  std::vector<int> zero_crossing_directions_;
  bool needs_commit_ = false;
  std::vector<TimeEventSpec> time_events_;
  int state_offset_ = 0;
};

}  // namespace piezosim
