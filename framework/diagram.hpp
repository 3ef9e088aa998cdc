// The built diagram: block instances wired to one contiguous signal buffer, with the evaluation
// order and the per-purpose evaluation lists resolved once (DESIGN §3, step 1).
//
// Build steps, each failing with a ScenarioError located in the scenario:
//   1. create every block (make_block: defaults, ranges, the block's own checks);
//   2. resolve connections (unknown block or port, unconnected required input; an unconnected
//      optional input reads its default from a buffer of the diagram);
//   3. infer widths along connections and check them (width mismatch);
//   4. order: a Boost.Graph digraph over output groups — a block's outputs grouped by the
//      inputs they read at the same instant (one group for an ordinary block) — with an edge
//      G → H when an output of G drives an input that an output of H reads; a strongly
//      connected component of it is an algebraic loop, reported with every block.port on the
//      cycle; otherwise a topological sort gives the order, in which a block's output() is
//      called once per group position it needs (output() is pure: a second call rewrites the
//      values of the first);
//   5. rates: each block's outputs are constant, discrete (period, offset), piecewise constant
//      with several discrete rates, or continuous — inherited blocks take the rate of their
//      feedthrough drivers, as Simulink propagates sample times;
//   6. evaluation lists: what the solver's RHS must evaluate (the non-held ancestors of the
//      continuous states), what the root function must evaluate, what an accepted step must.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "framework/block.hpp"
#include "framework/scenario.hpp"

namespace piezosim {

/// The rate of a block's outputs after propagation.
struct SignalRate {
  enum class Kind { kConstant, kDiscrete, kMultiRate, kContinuous };
  Kind kind = Kind::kConstant;
  Rational period{0, 1};    ///< kDiscrete
  Rational offset{0, 1};    ///< kDiscrete
  std::string str() const;  ///< "constant", "discrete 1/20000 s", "continuous", …
};

class Diagram {
 public:
  /// Builds from a parsed scenario. @throws ScenarioError.
  static std::unique_ptr<Diagram> build(const Scenario& scenario);

  /// Replaces block `i` by a new instance made from `entry` — the same block with other
  /// parameter values, for runs of a sweep — keeping the wiring, the order, the rates, the
  /// evaluation lists and the memory layout. The parameters are checked as build() checks them.
  /// The new block must declare what those were derived from: the same ports (names,
  /// feedthrough, units, widths after inference), sample time, continuous state size, number of
  /// zero crossings, need of commit, and whether it has time events. If it does not, returns
  /// false and leaves the diagram as it was (rebuild it instead). `entry` must outlive the
  /// diagram, like the scenario given to build(); a Simulator made before is stale afterwards.
  /// @throws ScenarioError for a bad value, with build()'s message and location.
  bool replace_block(int i, const BlockEntry& entry);

  struct Node {
    std::unique_ptr<Parameters> params;
    std::unique_ptr<Block> block;
    const BlockEntry* entry = nullptr;
    SignalRate rate;
    std::vector<int> drivers;       ///< per input: index of the driving block, −1 if unconnected
    std::vector<int> driver_ports;  ///< per input: the driver's output port, −1 if unconnected
  };

  const std::vector<Node>& nodes() const { return nodes_; }
  Block& block(int i) const { return *nodes_[static_cast<std::size_t>(i)].block; }
  int size() const { return static_cast<int>(nodes_.size()); }
  /// Index of the block named `name`, or −1.
  int find(const std::string& name) const;

  /// Every block once, in evaluation (topological) order: where its last output() call is.
  const std::vector<int>& order() const { return order_; }
  /// The output() calls of an instant, in order. The same as order() unless a block's outputs
  /// read different inputs (BlockDescription::reads) and the order needs the block evaluated
  /// at more than one position: such a block appears once per position.
  const std::vector<int>& output_order() const { return output_order_; }
  /// Blocks whose output() the solver's RHS must call, in order.
  const std::vector<int>& rhs_outputs() const { return rhs_outputs_; }
  /// Blocks with continuous state.
  const std::vector<int>& state_blocks() const { return state_blocks_; }
  /// Blocks whose output() the root function must call, in order.
  const std::vector<int>& root_outputs() const { return root_outputs_; }
  /// Blocks with zero-crossing functions.
  const std::vector<int>& root_blocks() const { return root_blocks_; }
  /// Blocks whose outputs vary continuously, in order (accepted-step evaluation).
  const std::vector<int>& continuous_outputs() const { return continuous_outputs_; }

  int state_size() const { return state_size_; }
  int root_count() const { return root_count_; }
  std::vector<int> root_directions() const;

  /// The values of every output port, contiguous.
  std::vector<double>& signals() { return signals_; }

 private:
  void create_blocks(const Scenario& sc);
  void connect(const Scenario& sc);
  void infer_widths(const Scenario& sc);
  void order_blocks(const Scenario& sc);
  void propagate_rates();
  void make_lists();
  void allocate();

  std::vector<Node> nodes_;
  std::vector<std::vector<const Connection*>> input_connections_;
  std::vector<int> order_;
  std::vector<int> output_order_;
  std::vector<double> input_defaults_;  ///< what unconnected optional inputs read
  std::vector<int> rhs_outputs_, state_blocks_, root_outputs_, root_blocks_, continuous_outputs_;
  int state_size_ = 0;
  int root_count_ = 0;
  std::vector<double> signals_;
};

}  // namespace piezosim
