#include "framework/diagram_graph.hpp"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/strong_components.hpp>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

#include "framework/block_factory.hpp"
#include "framework/diagram.hpp"

namespace piezosim {

namespace {

struct BlockVertex {
  std::string name;
  std::string type;
  std::string rate;  ///< "" unless discrete (or several discrete rates)
  bool in_loop = false;
};
struct ConnectionEdge {
  std::string label;  ///< "output → input"
  bool in_loop = false;
};
/// Every connection, driver → driven block.
using Picture =
    boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, BlockVertex, ConnectionEdge>;
/// The feedthrough connections only: the graph Diagram orders (and finds algebraic loops in).
using OrderGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '\n') {
      q += "\\n";  // a line break of a label
      continue;
    }
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string rate_text(const SignalRate& rate) {
  const bool held =
      rate.kind == SignalRate::Kind::kDiscrete || rate.kind == SignalRate::Kind::kMultiRate;
  return held ? rate.str() : std::string();
}

/// The subsystem that directly contains block (or subsystem) `name`: the longest subsystem name
/// that prefixes it; "" at the top.
std::string parent_of(const Scenario& sc, const std::string& name) {
  std::string parent;
  for (const auto& s : sc.subsystems) {
    const bool inside = name.size() > s.name.size() &&
                        name.compare(0, s.name.size(), s.name) == 0 && name[s.name.size()] == '.';
    if (inside && s.name.size() > parent.size()) parent = s.name;
  }
  return parent;
}

/// DOT of `g` with the subsystems as clusters. Boost's write_graphviz has no clusters
/// (subgraphs), so the text is written here, from the same Boost graph's vertices and edges.
std::string write_dot(const Picture& g, const Scenario& sc) {
  std::ostringstream os;
  os << "digraph " << quoted(sc.path) << " {\n"
     << "  rankdir=LR;\n"
     << "  node [shape=box, style=\"rounded,filled\", fillcolor=white, fontname=\"Helvetica\"];\n"
     << "  edge [fontname=\"Helvetica\", fontsize=10];\n";
  std::map<std::string, std::vector<std::size_t>> members;  // subsystem → its own blocks
  for (auto [v, end] = boost::vertices(g); v != end; ++v) {
    members[parent_of(sc, g[*v].name)].push_back(*v);
  }
  const auto node = [&](std::size_t v, const std::string& indent) {
    const BlockVertex& b = g[v];
    os << indent << quoted(b.name)
       << " [label=" << quoted(b.name + "\n" + b.type + (b.rate.empty() ? "" : "\n" + b.rate));
    if (!b.rate.empty()) os << ", fillcolor=\"#dde8f8\"";
    if (b.in_loop) os << ", color=red, fontcolor=red, penwidth=2";
    os << "];\n";
  };
  // Clusters nest as the subsystems do.
  const std::function<void(const std::string&, const std::string&)> cluster =
      [&](const std::string& parent, const std::string& indent) {
        for (const auto& s : sc.subsystems) {
          if (parent_of(sc, s.name) != parent) continue;
          os << indent << "subgraph " << quoted("cluster_" + s.name) << " {\n"
             << indent << "  label=" << quoted(s.name + " (" + s.file + ")") << ";\n"
             << indent << "  style=rounded; color=gray40;\n";
          for (std::size_t v : members[s.name]) node(v, indent + "  ");
          cluster(s.name, indent + "  ");
          os << indent << "}\n";
        }
      };
  for (std::size_t v : members[""]) node(v, "  ");
  cluster("", "  ");
  for (auto [e, end] = boost::edges(g); e != end; ++e) {
    os << "  " << quoted(g[boost::source(*e, g)].name) << " -> "
       << quoted(g[boost::target(*e, g)].name) << " [label=" << quoted(g[*e].label);
    if (g[*e].in_loop) os << ", color=red, fontcolor=red";
    os << "];\n";
  }
  os << "}\n";
  return os.str();
}

}  // namespace

DiagramDot diagram_dot(const Scenario& sc) {
  DiagramDot out;
  const std::size_t n = sc.blocks.size();
  std::unique_ptr<Diagram> built;
  std::exception_ptr failure;
  try {
    built = Diagram::build(sc);
  } catch (const ScenarioError& e) {
    failure = std::current_exception();
    out.loop_error = e.what();
  }
  // The blocks: the built diagram's, or, when the build refused the diagram, made one by one
  // (an algebraic loop is found only after every block is made and connected).
  std::vector<std::unique_ptr<Block>> made;
  std::vector<Parameters> params;
  std::vector<const Block*> blocks(n, nullptr);
  std::vector<std::string> rates(n);
  params.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (built) {
      blocks[i] = &built->block(static_cast<int>(i));
      rates[i] = rate_text(built->nodes()[i].rate);
      continue;
    }
    params.push_back(sc.blocks[i].params);
    try {
      made.push_back(make_block(sc.blocks[i].type, sc.blocks[i].name, params.back()));
    } catch (const Error&) {
      std::rethrow_exception(failure);
    }
    blocks[i] = made.back().get();
    const SampleTime& st = blocks[i]->sample_time();
    if (st.kind == SampleTime::Kind::kDiscrete) {
      rates[i] = SignalRate{SignalRate::Kind::kDiscrete, st.period, st.offset}.str();
    }
  }
  Picture g(n);
  OrderGraph order(n);
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < n; ++i) {
    index[sc.blocks[i].name] = i;
    g[i] = BlockVertex{sc.blocks[i].name, sc.blocks[i].type, rates[i], false};
  }
  for (const Connection& c : sc.connections) {
    const auto from = index.find(c.output.block);
    const auto to = index.find(c.input.block);
    const int in = to == index.end() ? -1 : blocks[to->second]->find_input(c.input.port);
    if (from == index.end() || in < 0) std::rethrow_exception(failure);  // built: never
    boost::add_edge(from->second, to->second, {c.output.port + " → " + c.input.port, false}, g);
    if (blocks[to->second]->inputs()[static_cast<std::size_t>(in)].feedthrough) {
      boost::add_edge(from->second, to->second, order);
    }
  }
  if (built) {
    out.dot = write_dot(g, sc);
    return out;
  }
  // A strongly connected component of the feedthrough graph (or a block feeding itself through)
  // is an algebraic loop, as Diagram::order_blocks finds it.
  std::vector<int> component(n);
  const int count = boost::strong_components(
      order,
      boost::make_iterator_property_map(component.begin(), boost::get(boost::vertex_index, order)));
  std::vector<int> size(static_cast<std::size_t>(count), 0);
  for (int c : component) ++size[static_cast<std::size_t>(c)];
  bool any = false;
  for (auto [e, end] = boost::edges(order); e != end; ++e) {
    const std::size_t a = boost::source(*e, order);
    const std::size_t b = boost::target(*e, order);
    if (component[a] != component[b] ||
        (size[static_cast<std::size_t>(component[a])] < 2 && a != b)) {
      continue;
    }
    g[a].in_loop = g[b].in_loop = any = true;
  }
  if (!any) std::rethrow_exception(failure);  // refused for another reason than a loop
  // The connections between blocks of one loop that feed through are its edges.
  for (auto [e, end] = boost::edges(g); e != end; ++e) {
    const std::size_t a = boost::source(*e, g);
    const std::size_t b = boost::target(*e, g);
    g[*e].in_loop = component[a] == component[b] && g[a].in_loop && boost::edge(a, b, order).second;
  }
  out.dot = write_dot(g, sc);
  return out;
}

}  // namespace piezosim
