#include "framework/diagram.hpp"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/strong_components.hpp>
#include <boost/graph/topological_sort.hpp>
#include <functional>
#include <map>
#include <optional>
#include <utility>

#include "framework/block_factory.hpp"
#include "framework/linear_model.hpp"
#include "framework/registry.hpp"

namespace piezosim {

namespace {

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;

std::string join_names(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

template <typename Ports>
std::vector<std::string> port_names(const Ports& ports) {
  std::vector<std::string> out;
  out.reserve(ports.size());
  for (const auto& p : ports) out.push_back(p.name);
  return out;
}

/// The subsystem whose exposed input drives the inner input `block`.`port` (full names), and
/// that exposed input's name; the outermost one when subsystems nest, since a subsystem comes
/// before the ones it includes (the one its parent left unwired). Nothing when none exposes it.
std::optional<std::pair<const SubsystemEntry*, std::string>> exposed_input_driving(
    const Scenario& sc, const std::string& block, const std::string& port) {
  for (const auto& s : sc.subsystems) {
    for (const auto& [exposed, inner] : s.inputs) {
      for (const PortRef& ref : inner) {
        if (ref.block == block && ref.port == port) return std::pair{&s, exposed};
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::string SignalRate::str() const {
  switch (kind) {
    case Kind::kConstant:
      return "constant";
    case Kind::kContinuous:
      return "continuous";
    case Kind::kMultiRate:
      return "piecewise constant (several rates)";
    case Kind::kDiscrete: {
      std::string s = "discrete, period " + period.str() + " s";
      if (!offset.is_zero()) s += ", offset " + offset.str() + " s";
      return s;
    }
  }
  return "?";
}

namespace {
void resolve_blocks(std::vector<Diagram::Node>& nodes);
}  // namespace

std::unique_ptr<Diagram> Diagram::build(const Scenario& sc) {
  auto d = std::make_unique<Diagram>();
  d->create_blocks(sc);
  d->connect(sc);
  resolve_blocks(d->nodes_);
  d->order_blocks(sc);
  d->infer_widths(sc);
  d->propagate_rates();
  d->make_lists();
  d->allocate();
  return d;
}

int Diagram::find(const std::string& name) const {
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].block->name() == name) return static_cast<int>(i);
  }
  return -1;
}

namespace {

/// A block's ParameterError as a ScenarioError at the parameter's line in the scenario (the
/// block's own line when the parameter is not written there).
ScenarioError located(const BlockEntry& e, const ParameterError& pe) {
  SourceLocation where = e.params.location(pe.parameter());
  if (where.line == 0 && where.file.empty()) where = e.where;
  return ScenarioError(
      where,
      "block '" + e.name + "' (" + e.type + "): parameter '" + pe.parameter() + "' " + pe.message(),
      pe.hint().empty() ? "`piezosim describe " + e.type + "` documents its parameters"
                        : pe.hint());
}

/// make_block for one scenario entry, its ParameterError mapped back to the parameter's line.
std::unique_ptr<Block> make_entry_block(const BlockEntry& e, Parameters& params) {
  try {
    return make_block(e.type, e.name, params);
  } catch (const ParameterError& pe) {
    throw located(e, pe);
  } catch (const ScenarioError&) {
    throw;
  } catch (const Error& err) {
    throw ScenarioError(e.where, "block '" + e.name + "' (" + e.type + "): " + err.what());
  }
}

/// finalize_widths with build's message for a block whose inputs it rejects.
void finalize_block_widths(Block& b, const BlockEntry& e) {
  try {
    b.finalize_widths();
  } catch (const ParameterError& pe) {
    throw ScenarioError(
        e.where, "block '" + b.name() + "' (" + b.type() + "): " + pe.message(),
        pe.hint().empty() ? "check the widths of the signals it is fed" : pe.hint());
  }
}

/// The diagram's blocks by name, for ResolvesBlocks::resolve().
class DiagramLookup final : public BlockLookup {
 public:
  explicit DiagramLookup(const std::vector<Diagram::Node>& nodes) : nodes_(nodes) {}
  Block* find(const std::string& name) const override {
    for (const auto& n : nodes_) {
      if (n.block->name() == name) return n.block.get();
    }
    return nullptr;
  }
  std::vector<std::string> names() const override {
    std::vector<std::string> v;
    v.reserve(nodes_.size());
    for (const auto& n : nodes_) v.push_back(n.block->name());
    return v;
  }

 private:
  const std::vector<Diagram::Node>& nodes_;
};

/// ResolvesBlocks::resolve() (when `b` is one) with make_entry_block's message for a
/// ParameterError (at the parameter's line).
void resolve_block(Block& b, const BlockEntry& e, const BlockLookup& lookup) {
  auto* resolving = dynamic_cast<ResolvesBlocks*>(&b);
  if (resolving == nullptr) return;
  try {
    resolving->resolve(lookup);
  } catch (const ParameterError& pe) {
    throw located(e, pe);
  }
}

/// Build step 2b: what each block takes from another block (`model = "rod"`), in scenario
/// order, after connect() and before the widths are inferred.
void resolve_blocks(std::vector<Diagram::Node>& nodes) {
  const DiagramLookup lookup(nodes);
  for (auto& node : nodes) resolve_block(*node.block, *node.entry, lookup);
}

bool same_sample_time(const SampleTime& a, const SampleTime& b) {
  return a.kind == b.kind && a.period == b.period && a.offset == b.offset;
}

}  // namespace

void Diagram::create_blocks(const Scenario& sc) {
  for (const BlockEntry& e : sc.blocks) {
    Node node;
    node.entry = &e;
    node.params = std::make_unique<Parameters>(e.params);
    node.block = make_entry_block(e, *node.params);
    nodes_.push_back(std::move(node));
  }
}

bool Diagram::replace_block(int i, const BlockEntry& entry) {
  Node& node = nodes_.at(static_cast<std::size_t>(i));
  const Block& old = *node.block;
  if (entry.name != old.name() || entry.type != old.type()) return false;
  auto params = std::make_unique<Parameters>(entry.params);
  std::unique_ptr<Block> block = make_entry_block(entry, *params);
  Block& b = *block;
  resolve_block(b, entry, DiagramLookup(nodes_));
  // What build() derived from the old block must hold for the new one: the wiring and order
  // (ports, feedthrough), the widths, the rates (sample time, states, commit, time events), the
  // evaluation lists and the state layout (state size, zero crossings). Anything else the
  // engine reads from the block itself when the Simulator is made.
  if (b.inputs().size() != old.inputs().size() || b.outputs().size() != old.outputs().size()) {
    return false;
  }
  for (std::size_t p = 0; p < b.inputs().size(); ++p) {
    const auto& ni = b.inputs()[p];
    const auto& oi = old.inputs()[p];
    if (ni.name != oi.name || ni.feedthrough != oi.feedthrough || ni.unit != oi.unit ||
        (ni.width != kInferredWidth && ni.width != oi.width) || ni.optional != oi.optional ||
        (!oi.connected && ni.default_value != oi.default_value)) {
      return false;
    }
  }
  for (std::size_t p = 0; p < b.outputs().size(); ++p) {
    const auto& no = b.outputs()[p];
    const auto& oo = old.outputs()[p];
    if (no.name != oo.name || no.unit != oo.unit || no.reads_declared != oo.reads_declared ||
        no.reads != oo.reads) {
      return false;
    }
  }
  if (!same_sample_time(b.sample_time(), old.sample_time()) ||
      b.continuous_state_size() != old.continuous_state_size() ||
      b.zero_crossing_count() != old.zero_crossing_count() ||
      b.needs_commit() != old.needs_commit() ||
      b.time_events().empty() != old.time_events().empty()) {
    return false;
  }
  // Widths as infer_widths gives them: every driver's width is known by now.
  for (std::size_t p = 0; p < b.inputs().size(); ++p) {
    auto& in = b.mutable_inputs()[p];
    if (in.width == kInferredWidth) in.width = old.inputs()[p].width;
  }
  finalize_block_widths(b, entry);
  for (std::size_t p = 0; p < b.outputs().size(); ++p) {
    if (b.outputs()[p].width != old.outputs()[p].width) return false;
  }
  // The same slices of the signal buffer and of the state vector as the old block.
  for (std::size_t p = 0; p < b.inputs().size(); ++p) {
    b.mutable_inputs()[p].data = old.inputs()[p].data;
    b.mutable_inputs()[p].connected = old.inputs()[p].connected;
  }
  for (std::size_t p = 0; p < b.outputs().size(); ++p) {
    b.mutable_outputs()[p].data = old.outputs()[p].data;
  }
  b.set_state_offset(old.state_offset());
  node.block = std::move(block);
  node.params = std::move(params);
  node.entry = &entry;
  return true;
}

void Diagram::connect(const Scenario& sc) {
  std::vector<std::string> names;
  for (const auto& n : nodes_) names.push_back(n.block->name());
  input_connections_.assign(nodes_.size(), {});
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    input_connections_[i].assign(nodes_[i].block->inputs().size(), nullptr);
    nodes_[i].drivers.assign(nodes_[i].block->inputs().size(), -1);
    nodes_[i].driver_ports.assign(nodes_[i].block->inputs().size(), -1);
  }
  const auto find_block = [&](const PortRef& ref, const char* role) {
    const int b = find(ref.block);
    if (b < 0) {
      const std::string near = nearest_name(ref.block, names);
      throw ScenarioError(
          ref.where,
          std::string("unknown block '") + ref.block + "' in " + role + " '" + ref.str() + "'",
          (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
              "blocks: " + join_names(names));
    }
    return b;
  };
  for (const Connection& c : sc.connections) {
    const int to = find_block(c.input, "connection");
    const int from = find_block(c.output, "connection");
    Block& tb = *nodes_[to].block;
    Block& fb = *nodes_[from].block;
    const int in = tb.find_input(c.input.port);
    if (in < 0) {
      const auto valid = port_names(tb.inputs());
      const std::string near = nearest_name(c.input.port, valid);
      throw ScenarioError(
          c.input.where,
          "block '" + tb.name() + "' (" + tb.type() + ") has no input '" + c.input.port + "'",
          (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
              (valid.empty() ? std::string("it has no inputs") : "inputs: " + join_names(valid)));
    }
    const int out = fb.find_output(c.output.port);
    if (out < 0) {
      const auto valid = port_names(fb.outputs());
      const std::string near = nearest_name(c.output.port, valid);
      throw ScenarioError(
          c.output.where,
          "block '" + fb.name() + "' (" + fb.type() + ") has no output '" + c.output.port + "'",
          (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
              (valid.empty() ? std::string("it has no outputs") : "outputs: " + join_names(valid)));
    }
    input_connections_[to][in] = &c;
    nodes_[to].drivers[in] = from;
    nodes_[to].driver_ports[in] = out;
  }
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    Block& b = *nodes_[i].block;
    for (std::size_t p = 0; p < b.inputs().size(); ++p) {
      b.mutable_inputs()[p].connected = nodes_[i].drivers[p] >= 0;
      if (nodes_[i].drivers[p] < 0 && !b.inputs()[p].optional) {
        if (const auto exposed = exposed_input_driving(sc, b.name(), b.inputs()[p].name)) {
          // An inner input is wired only through its exposed input, where the subsystem is used.
          const SubsystemEntry& s = *exposed->first;
          const auto dot = s.name.rfind('.');
          const std::string local = dot == std::string::npos ? s.name : s.name.substr(dot + 1);
          throw ScenarioError(s.where,
                              "exposed input '" + s.name + "." + exposed->second +
                                  "' of subsystem '" + s.name + "' (" + s.file +
                                  ") is not connected (it drives " + b.name() + "." +
                                  b.inputs()[p].name + ")",
                              "wire it: add `" + local + "." + exposed->second +
                                  " = \"block.port\"` to the [connections] of the file that "
                                  "uses the subsystem");
        }
        throw ScenarioError(
            nodes_[i].entry->where,
            "input '" + b.name() + "." + b.inputs()[p].name + "' is not connected",
            "add `" + b.name() + "." + b.inputs()[p].name + " = \"block.port\"` to [connections]");
      }
    }
  }
}

void Diagram::infer_widths(const Scenario&) {
  // Widths flow along connections: a block is finalised once its inputs' widths are known.
  // On a loop of blocks whose widths all follow their inputs (a gain fed back through a
  // delay), no block is ever ready; then the first block with some known input takes that
  // width for its unknown ones, and the guess is checked like any connection at the end.
  std::vector<bool> done(nodes_.size(), false);
  const auto driver_width = [&](std::size_t i, std::size_t p) {
    const auto& node = nodes_[i];
    if (node.drivers[p] < 0) {
      // An unconnected optional input: its declared width, or one value.
      const int w = node.block->inputs()[p].width;
      return w == kInferredWidth ? 1 : w;
    }
    return nodes_[static_cast<std::size_t>(node.drivers[p])]
        .block->outputs()[static_cast<std::size_t>(node.driver_ports[p])]
        .width;
  };
  const auto finalize = [&](std::size_t i, int guess) {
    Block& b = *nodes_[i].block;
    for (std::size_t p = 0; p < b.inputs().size(); ++p) {
      int w = driver_width(i, p);
      if (w == kInferredWidth) w = guess;
      auto& in = b.mutable_inputs()[p];
      if (in.width == kInferredWidth) in.width = w;
    }
    finalize_block_widths(b, *nodes_[i].entry);
    for (const auto& o : b.outputs()) {
      if (o.width <= 0) {
        throw ScenarioError(
            nodes_[i].entry->where,
            "block '" + b.name() + "': output '" + o.name + "' has no width after inference",
            "check the block's width parameters");
      }
    }
    done[i] = true;
  };
  std::size_t remaining = nodes_.size();
  while (remaining > 0) {
    bool progress = false;
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (done[i]) continue;
      bool ready = true;
      for (std::size_t p = 0; p < nodes_[i].block->inputs().size(); ++p) {
        const int w = driver_width(i, p);
        // An input of fixed width does not wait for its driver: the check below covers it.
        if (w == kInferredWidth && nodes_[i].block->inputs()[p].width == kInferredWidth) {
          ready = false;
        }
      }
      if (!ready) continue;
      finalize(i, kInferredWidth);
      --remaining;
      progress = true;
    }
    if (progress) continue;
    bool guessed = false;
    for (std::size_t i = 0; i < nodes_.size() && !guessed; ++i) {
      if (done[i]) continue;
      for (std::size_t p = 0; p < nodes_[i].block->inputs().size() && !guessed; ++p) {
        const int w = driver_width(i, p);
        if (w != kInferredWidth) {
          finalize(i, w);
          --remaining;
          guessed = true;
        }
      }
    }
    if (!guessed) {
      for (std::size_t i = 0; i < nodes_.size(); ++i) {
        if (!done[i]) {
          throw ScenarioError(
              nodes_[i].entry->where,
              "cannot infer the port widths of block '" + nodes_[i].block->name() +
                  "': it sits on a loop of blocks whose widths all follow their inputs",
              "give one block on the loop a fixed width (e.g. a plant or a mux)");
        }
      }
    }
  }
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Block& b = *nodes_[i].block;
    for (std::size_t p = 0; p < b.inputs().size(); ++p) {
      if (nodes_[i].drivers[p] < 0) continue;
      const int w = driver_width(i, p);
      if (b.inputs()[p].width != w) {
        const Connection* c = input_connections_[i][p];
        throw ScenarioError(c->input.where,
                            "width mismatch: input '" + c->input.str() + "' has width " +
                                std::to_string(b.inputs()[p].width) + " but '" + c->output.str() +
                                "' has width " + std::to_string(w),
                            "connect a signal of width " + std::to_string(b.inputs()[p].width) +
                                ", or use math.demux / math.mux to split or join signals");
      }
    }
  }
}

namespace {

/// A block's outputs grouped by the inputs they read at the same instant (per-output
/// feedthrough): one group for an ordinary block, whose outputs all read every feedthrough
/// input, and for a block without outputs (a sink).
struct OutputGroups {
  std::vector<std::vector<int>> reads;  ///< per group: the input ports it reads, ascending
  std::vector<std::size_t> of_output;   ///< per output port: its group
};

OutputGroups output_groups(const Block& b) {
  OutputGroups groups;
  const int inputs = static_cast<int>(b.inputs().size());
  const auto read_set = [&](int output) {
    std::vector<int> read;
    for (int p = 0; p < inputs; ++p) {
      const bool reads = output < 0 ? b.inputs()[static_cast<std::size_t>(p)].feedthrough
                                    : b.output_reads(output, p);
      if (reads) read.push_back(p);
    }
    return read;
  };
  if (b.outputs().empty()) {
    groups.reads.push_back(read_set(-1));
    return groups;
  }
  for (int o = 0; o < static_cast<int>(b.outputs().size()); ++o) {
    std::vector<int> read = read_set(o);
    const auto it = std::find(groups.reads.begin(), groups.reads.end(), read);
    groups.of_output.push_back(static_cast<std::size_t>(it - groups.reads.begin()));
    if (it == groups.reads.end()) groups.reads.push_back(std::move(read));
  }
  return groups;
}

}  // namespace

void Diagram::order_blocks(const Scenario&) {
  const std::size_t n = nodes_.size();
  // The graph's vertices are output groups, numbered block by block: for a diagram of
  // ordinary blocks, vertex i is block i and everything below is the per-block ordering.
  std::vector<OutputGroups> groups(n);
  std::vector<std::size_t> first(n + 1, 0);  // block i's groups are first[i] … first[i+1] − 1
  for (std::size_t i = 0; i < n; ++i) {
    groups[i] = output_groups(*nodes_[i].block);
    first[i + 1] = first[i] + groups[i].reads.size();
  }
  const std::size_t vertices = first[n];
  std::vector<std::size_t> block_of(vertices);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t v = first[i]; v < first[i + 1]; ++v) block_of[v] = i;
  }
  // Edge G → H for every input read by H's outputs, from the group of the output driving it.
  struct InEdge {
    std::size_t from;  ///< the driving output's group
    std::size_t port;  ///< the input port of H's block
  };
  std::vector<std::vector<InEdge>> in_edges(vertices);
  Graph g(vertices);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < groups[i].reads.size(); ++k) {
      for (const int p : groups[i].reads[k]) {
        const int drv = nodes_[i].drivers[static_cast<std::size_t>(p)];
        if (drv < 0) continue;  // an unconnected optional input: a constant
        const auto d = static_cast<std::size_t>(drv);
        const auto port =
            static_cast<std::size_t>(nodes_[i].driver_ports[static_cast<std::size_t>(p)]);
        const std::size_t from = first[d] + groups[d].of_output[port];
        boost::add_edge(from, first[i] + k, g);
        in_edges[first[i] + k].push_back({from, static_cast<std::size_t>(p)});
      }
    }
  }
  std::vector<int> component(vertices);
  const int count = boost::strong_components(
      g, boost::make_iterator_property_map(component.begin(), boost::get(boost::vertex_index, g)));
  std::vector<int> members(static_cast<std::size_t>(count), 0);
  for (int c : component) ++members[static_cast<std::size_t>(c)];
  for (std::size_t v = 0; v < vertices; ++v) {
    const bool self_loop = std::any_of(in_edges[v].begin(), in_edges[v].end(),
                                       [&](const InEdge& e) { return e.from == v; });
    if (members[static_cast<std::size_t>(component[v])] < 2 && !self_loop) continue;
    // Walk the cycle inside the component: from group v, follow an input it reads whose
    // driving group is in the same component until a group repeats.
    std::vector<std::size_t> path;
    std::vector<std::size_t> via;
    std::vector<int> seen(vertices, -1);
    std::size_t cur = v;
    while (seen[cur] < 0) {
      seen[cur] = static_cast<int>(path.size());
      path.push_back(cur);
      for (const InEdge& e : in_edges[cur]) {
        if (component[e.from] == component[cur]) {
          via.push_back(e.port);
          cur = e.from;
          break;
        }
      }
    }
    // path[seen[cur]..] is the cycle, walked against the signal flow; print it with the flow.
    std::vector<std::string> hops;
    const Connection* first_hop = nullptr;
    for (std::size_t k = path.size(); k-- > static_cast<std::size_t>(seen[cur]);) {
      const Connection* c = input_connections_[block_of[path[k]]][via[k]];
      if (first_hop == nullptr) first_hop = c;
      hops.push_back(c->output.str() + " → " + c->input.str());
    }
    std::string cycle;
    for (const auto& h : hops) cycle += "\n    " + h;
    throw ScenarioError(first_hop->input.where,
                        "algebraic loop: every block on this cycle feeds its input straight "
                        "through to its output:" +
                            cycle,
                        "break the loop with a block without direct feedthrough: insert a "
                        "math.delay or a daq.sample_hold (with delay = 1), or a continuous plant");
  }
  std::vector<std::size_t> reversed;
  boost::topological_sort(g, std::back_inserter(reversed));
  // Keep unrelated blocks in scenario order, for readable listings: a stable sort by depth.
  std::vector<int> depth(vertices, 0);
  for (auto it = reversed.rbegin(); it != reversed.rend(); ++it) {
    for (const InEdge& e : in_edges[*it]) depth[*it] = std::max(depth[*it], depth[e.from] + 1);
  }
  std::vector<std::size_t> by_depth(vertices);
  for (std::size_t v = 0; v < vertices; ++v) by_depth[v] = v;
  std::stable_sort(by_depth.begin(), by_depth.end(),
                   [&](std::size_t a, std::size_t b) { return depth[a] < depth[b]; });
  // One output() call for several groups of a block where nothing between them reads the
  // earlier ones: a group's call is put off to the block's next group while no vertex before
  // that one reads what the group computes (its values are final from its own position on, so
  // the later call computes them alike). An ordinary block, one group, is called once, where
  // it stands.
  const std::size_t kNever = vertices;
  std::vector<std::size_t> position(vertices);
  for (std::size_t k = 0; k < vertices; ++k) position[by_depth[k]] = k;
  std::vector<std::size_t> first_reader(vertices, kNever);  // earliest position reading v
  for (std::size_t w = 0; w < vertices; ++w) {
    for (const InEdge& e : in_edges[w]) {
      first_reader[e.from] = std::min(first_reader[e.from], position[w]);
    }
  }
  std::vector<std::size_t> next_group(vertices, kNever);  // the block's next group, by position
  std::vector<std::size_t> last_seen(n, kNever);
  for (std::size_t k = vertices; k-- > 0;) {
    const std::size_t b = block_of[by_depth[k]];
    next_group[by_depth[k]] = last_seen[b];
    last_seen[b] = k;
  }
  std::vector<std::size_t> deadline(n, kNever);  // earliest reader of the block's put-off groups
  output_order_.clear();
  for (std::size_t k = 0; k < vertices; ++k) {
    const std::size_t v = by_depth[k];
    const std::size_t b = block_of[v];
    deadline[b] = std::min(deadline[b], first_reader[v]);
    if (next_group[v] != kNever && next_group[v] < deadline[b]) continue;  // put off
    output_order_.push_back(static_cast<int>(b));
    deadline[b] = kNever;
  }
  // Every block once, where its last call is.
  std::vector<std::size_t> last_call(n, 0);
  for (std::size_t k = 0; k < output_order_.size(); ++k) {
    last_call[static_cast<std::size_t>(output_order_[k])] = k;
  }
  order_.clear();
  for (std::size_t k = 0; k < output_order_.size(); ++k) {
    if (last_call[static_cast<std::size_t>(output_order_[k])] == k)
      order_.push_back(output_order_[k]);
  }
}

void Diagram::propagate_rates() {
  using K = SignalRate::Kind;
  // An inherited block takes the fastest rate among the drivers it reads at the same instant:
  // its feedthrough inputs, and for a block with memory (commit) every input. The second kind
  // may close a loop, so iterate to a fixed point; rates only ever get faster
  // (constant < discrete < several rates < continuous), so this ends.
  const auto rank = [](const SignalRate& r) { return static_cast<int>(r.kind); };
  for (auto& node : nodes_) node.rate = {K::kConstant, {}, {}};
  bool changed = true;
  while (changed) {
    changed = false;
    for (int v : order_) {
      Node& node = nodes_[static_cast<std::size_t>(v)];
      const Block& b = *node.block;
      const SampleTime& st = b.sample_time();
      SignalRate rate;
      if (st.kind == SampleTime::Kind::kDiscrete) {
        rate = {K::kDiscrete, st.period, st.offset};
      } else if (st.kind == SampleTime::Kind::kContinuous || b.continuous_state_size() > 0) {
        rate = {K::kContinuous, {}, {}};
      } else if (st.kind == SampleTime::Kind::kConstant) {
        rate = {K::kConstant, {}, {}};
      } else {
        rate = {K::kConstant, {}, {}};
        for (std::size_t p = 0; p < b.inputs().size(); ++p) {
          if (!b.inputs()[p].feedthrough && !b.needs_commit()) continue;
          if (node.drivers[p] < 0) continue;  // an unconnected optional input: a constant
          const SignalRate& dr = nodes_[static_cast<std::size_t>(node.drivers[p])].rate;
          if (rank(dr) > rank(rate) && !(rate.kind == K::kDiscrete && dr.kind == K::kDiscrete)) {
            rate = dr;
          } else if (dr.kind == K::kDiscrete && rate.kind == K::kDiscrete &&
                     !(dr.period == rate.period && dr.offset == rate.offset)) {
            rate = {K::kMultiRate, {}, {}};
          }
        }
        if (!b.time_events().empty() && rank(rate) < rank(SignalRate{K::kMultiRate, {}, {}})) {
          rate = {K::kMultiRate, {}, {}};
        }
      }
      if (rate.kind != node.rate.kind || !(rate.period == node.rate.period) ||
          !(rate.offset == node.rate.offset)) {
        node.rate = rate;
        changed = true;
      }
    }
  }
}

void Diagram::make_lists() {
  const std::size_t n = nodes_.size();
  using K = SignalRate::Kind;
  // needed[v]: v's outputs are read (directly or through feedthrough) by what we evaluate.
  const auto closure = [&](const std::vector<int>& roots) {
    std::vector<bool> needed(n, false);
    std::function<void(int)> need = [&](int v) {
      if (needed[static_cast<std::size_t>(v)]) return;
      needed[static_cast<std::size_t>(v)] = true;
      // A held output (discrete, constant, several rates) does not change inside an interval:
      // what it was computed from is not needed there either.
      if (nodes_[static_cast<std::size_t>(v)].rate.kind != K::kContinuous) return;
      const Block& b = *nodes_[static_cast<std::size_t>(v)].block;
      for (std::size_t p = 0; p < b.inputs().size(); ++p) {
        const int drv = nodes_[static_cast<std::size_t>(v)].drivers[p];
        if (b.inputs()[p].feedthrough && drv >= 0) need(drv);
      }
    };
    for (int r : roots) {
      const Block& b = *nodes_[static_cast<std::size_t>(r)].block;
      for (std::size_t p = 0; p < b.inputs().size(); ++p) {
        const int drv = nodes_[static_cast<std::size_t>(r)].drivers[p];
        if (drv >= 0) need(drv);
      }
      // Zero-crossing functions may read the block's own outputs.
      if (b.zero_crossing_count() > 0) need(r);
    }
    std::vector<int> list;
    for (int v : output_order_) {
      if (needed[static_cast<std::size_t>(v)] &&
          nodes_[static_cast<std::size_t>(v)].rate.kind == K::kContinuous) {
        list.push_back(v);
      }
    }
    return list;
  };
  state_size_ = 0;
  root_count_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Block& b = *nodes_[i].block;
    if (b.continuous_state_size() > 0) {
      b.set_state_offset(state_size_);
      state_size_ += b.continuous_state_size();
      state_blocks_.push_back(static_cast<int>(i));
    }
    if (b.zero_crossing_count() > 0) {
      root_count_ += b.zero_crossing_count();
      root_blocks_.push_back(static_cast<int>(i));
    }
  }
  rhs_outputs_ = closure(state_blocks_);
  root_outputs_ = closure(root_blocks_);
  for (int v : output_order_) {
    if (nodes_[static_cast<std::size_t>(v)].rate.kind == K::kContinuous) {
      continuous_outputs_.push_back(v);
    }
  }
}

void Diagram::allocate() {
  std::size_t total = 0;
  for (const auto& node : nodes_) {
    for (const auto& o : node.block->outputs()) total += static_cast<std::size_t>(o.width);
  }
  signals_.assign(total, 0.0);
  std::size_t offset = 0;
  for (auto& node : nodes_) {
    for (auto& o : node.block->mutable_outputs()) {
      o.data = signals_.data() + offset;
      offset += static_cast<std::size_t>(o.width);
    }
  }
  // Unconnected optional inputs read their default from a buffer of their own.
  std::size_t defaults = 0;
  for (const auto& node : nodes_) {
    for (const auto& in : node.block->inputs()) {
      if (!in.connected) defaults += static_cast<std::size_t>(in.width);
    }
  }
  input_defaults_.assign(defaults, 0.0);
  std::size_t at = 0;
  for (auto& node : nodes_) {
    auto& ins = node.block->mutable_inputs();
    for (std::size_t p = 0; p < ins.size(); ++p) {
      if (!ins[p].connected) {
        double* values = input_defaults_.data() + at;
        std::fill_n(values, ins[p].width, ins[p].default_value);
        ins[p].data = values;
        at += static_cast<std::size_t>(ins[p].width);
        continue;
      }
      const Block& drv = *nodes_[static_cast<std::size_t>(node.drivers[p])].block;
      ins[p].data = drv.outputs()[static_cast<std::size_t>(node.driver_ports[p])].data;
    }
  }
}

std::vector<int> Diagram::root_directions() const {
  std::vector<int> dirs;
  for (int v : root_blocks_) {
    const auto& d = nodes_[static_cast<std::size_t>(v)].block->zero_crossing_directions();
    dirs.insert(dirs.end(), d.begin(), d.end());
  }
  return dirs;
}

}  // namespace piezosim
