// `piezosim graph`: the diagram as Graphviz DOT — a node per block, an edge per connection,
// subsystems as clusters, algebraic loops in red, discrete blocks with their rate.
#include <doctest/doctest.h>

#include <string>

#include "framework/diagram_graph.hpp"
#include "framework/scenario.hpp"
#include "support/cli.hpp"

namespace {

using namespace piezosim;
using namespace piezosim::testing;

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The text of the cluster `name` (from its `subgraph` line to its closing brace).
std::string cluster(const std::string& dot, const std::string& name) {
  const auto start = dot.find("subgraph \"cluster_" + name + "\" {");
  if (start == std::string::npos) return "";
  const auto indent = dot.rfind('\n', start);
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict, PR 105329) on "\n" + substr().
  std::string close = "\n";
  close += dot.substr(indent + 1, start - indent - 1);
  close += "}\n";
  return dot.substr(start, dot.find(close, start) - start);
}

}  // namespace

TEST_CASE("graph: the quickstart's blocks, connections and rates") {
  const Scenario sc = load_scenario(source_path("scenarios/quickstart.toml"));
  const DiagramDot g = diagram_dot(sc);
  CHECK(g.loop_error.empty());
  CHECK(g.dot.rfind("digraph ", 0) == 0);
  CHECK(has(g.dot, "\"stage\" [label=\"stage\\nplant.second_order\"];"));
  CHECK(has(g.dot, "\"pid\" [label=\"pid\\ncontrol.pid\\ndiscrete, period 1/20000 s\""));
  CHECK(has(g.dot, "\"ref\" -> \"pid\" [label=\"y → r\"];"));
  CHECK(has(g.dot, "\"pid\" -> \"stage\" [label=\"u → u\"];"));
  CHECK_FALSE(has(g.dot, "red"));
  // One edge per connection.
  std::size_t edges = 0;
  for (auto p = g.dot.find(" -> "); p != std::string::npos; p = g.dot.find(" -> ", p + 1)) ++edges;
  CHECK(edges == sc.connections.size());
}

TEST_CASE("graph: subsystems are clusters holding their blocks") {
  const Scenario sc = load_scenario(source_path("scenarios/two_axis_subsystem.toml"));
  const DiagramDot g = diagram_dot(sc);
  const std::string x = cluster(g.dot, "x_axis");
  REQUIRE_FALSE(x.empty());
  CHECK(has(x, "label=\"x_axis ("));
  CHECK(has(x, "\"x_axis.pid\" [label=\"x_axis.pid\\ncontrol.pid\\ndiscrete"));
  CHECK(has(x, "\"x_axis.stage\" [label=\"x_axis.stage\\nplant.second_order\"]"));
  CHECK_FALSE(has(x, "\"y_axis.stage\""));
  CHECK_FALSE(has(x, "\"ref_x\" ["));
  CHECK(has(cluster(g.dot, "y_axis"), "\"y_axis.stage\" ["));
  // An exposed input that fans out is one edge per inner input.
  CHECK(has(g.dot, "\"ref_x\" -> \"x_axis.pid\" [label=\"y → r\"];"));
  CHECK(has(g.dot, "\"ref_x\" -> \"x_axis.ff\" [label=\"y → u\"];"));
}

TEST_CASE("graph: the blocks of an algebraic loop are red, the diagram is still drawn") {
  const std::string text = R"([simulation]
t_end = 0.1

[[block]]
name = "src"
type = "trajectory.step"

[[block]]
name = "sum"
type = "math.sum"
signs = "+-"

[[block]]
name = "k"
type = "math.gain"
gain = 2.0

[connections]
sum.u1 = "src.y"
sum.u2 = "k.y"
k.u = "sum.y"
)";
  const DiagramDot g = diagram_dot(parse_scenario(text, "loop.toml"));
  CHECK(has(g.loop_error, "algebraic loop"));
  CHECK(has(g.dot, "\"sum\" [label=\"sum\\nmath.sum\", color=red"));
  CHECK(has(g.dot, "\"k\" [label=\"k\\nmath.gain\", color=red"));
  CHECK(has(g.dot, "\"src\" [label=\"src\\ntrajectory.step\"];"));
  CHECK(has(g.dot, "\"k\" -> \"sum\" [label=\"y → u2\", color=red"));
  CHECK(has(g.dot, "\"src\" -> \"sum\" [label=\"y → u1\"];"));
}

TEST_CASE("graph: another build error is reported, not drawn") {
  const std::string text =
      "[simulation]\nt_end = 0.1\n\n[[block]]\nname = \"k\"\ntype = \"math.gain\"\ngain = 1.0\n\n"
      "[connections]\nk.v = \"k.y\"\n";
  CHECK_THROWS_WITH_AS(diagram_dot(parse_scenario(text, "bad.toml")),
                       doctest::Contains("has no input 'v'"), ScenarioError);
}

TEST_CASE("graph: the command writes DOT to stdout or -o, refuses other extensions") {
  const TempDir dir;
  const std::string scenario = source_path("scenarios/quickstart.toml");
  const CliResult out = run_cli("graph " + scenario);
  CHECK(out.status == 0);
  CHECK(out.output == diagram_dot(load_scenario(scenario)).dot);
  const std::string file = dir.file("q.dot");
  CHECK(run_cli("graph " + scenario + " -o " + file).status == 0);
  CHECK(read_text(file) == out.output);
  const CliResult bad = run_cli("graph " + scenario + " -o " + dir.file("q.txt"));
  CHECK(bad.status == 2);
  CHECK(has(bad.output, "graph writes .dot, .svg or .png"));
  const CliResult svg = run_cli("graph " + scenario + " -o " + dir.file("q.svg"));
  if (svg.status == 0) {
    CHECK(has(read_text(dir.file("q.svg")), "<svg"));
  } else {
    // Without Graphviz the command says what is missing.
    CHECK(svg.status == 2);
    CHECK(has(svg.output, "needs Graphviz's `dot`"));
  }
}
