// Per-output feedthrough (issue #12): an output that declares the inputs it reads at the same
// instant (BlockDescription::reads) is ordered by those output → input pairs alone. A block
// with two independent paths placed in a loop through one of them runs, and every output has
// its value of the same instant; a loop through both paths is an algebraic loop, refused with
// its cycle. The block's output() is called once per position the order needs, no more.
#include <doctest/doctest.h>

#include <algorithm>
#include <string>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/registry.hpp"
#include "framework/scenario.hpp"
#include "support/recording_log_sink.hpp"
#include "support/run_scenario.hpp"

namespace {

using namespace piezosim;

/// Two independent paths: ya = 2·a reads only a, yb = 3·b reads only b. Counts its calls.
class TwoPaths : public Block {
 public:
  static BlockDescription description() {
    return BlockDescription{"testing.two_paths", "test block: ya = 2 a, yb = 3 b"}
        .input("a", 1, "", "first path's input")
        .input("b", 1, "", "second path's input")
        .output("ya", 1, "", "2 a")
        .reads({"a"})
        .output("yb", 1, "", "3 b")
        .reads({"b"});
  }
  explicit TwoPaths(const BlockArgs& args) : Block(args) {}
  void initialize(double*) override { calls = 0; }
  void output(const Context&) const override {
    ++calls;
    out(0)[0] = 2.0 * in(0)[0];
    out(1)[0] = 3.0 * in(1)[0];
  }
  mutable long calls = 0;  // instrumentation, not state: output() stays pure
};
PZ_REGISTER_BLOCK(TwoPaths);

/// The same paths declared by the constructor (declare_output_reads).
class TwoPathsDeclared : public Block {
 public:
  static BlockDescription description() {
    return BlockDescription{"testing.two_paths_declared",
                            "test block: ya = 2 a, yb = 3 b, ports declared in the constructor"}
        .variadic_input("a, b", "", "the two paths' inputs")
        .variadic_output("ya, yb", "", "2 a, 3 b");
  }
  explicit TwoPathsDeclared(const BlockArgs& args) : Block(args) {
    const int a = declare_input("a", 1);
    const int b = declare_input("b", 1);
    declare_output_reads(declare_output("ya", 1), {a});
    declare_output_reads(declare_output("yb", 1), {b});
  }
  void output(const Context&) const override {
    out(0)[0] = 2.0 * in(0)[0];
    out(1)[0] = 3.0 * in(1)[0];
  }
};
PZ_REGISTER_BLOCK(TwoPathsDeclared);

/// A sine drives `two.a`; `two.ya` comes back into `two.b` through a gain of 5.
std::string loop_through_one_path(const std::string& type) {
  return R"(
[simulation]
t_end = 0.01
[log]
period = 1e-3
[[block]]
name = "src"
type = "trajectory.sine"
amplitude = 1.0
frequency = 70.0
phase = 0.3
[[block]]
name = "two"
type = ")" +
         type + R"("
[[block]]
name = "back"
type = "math.gain"
gain = 5.0
[connections]
two.a = "src.y"
back.u = "two.ya"
two.b = "back.y"
)";
}

const testing::RecordingLogSink::Signal& logged(const testing::RecordingLogSink& log,
                                                const char* block, const char* port) {
  return log.signal(block, port);
}

void check_same_instant_values(const std::string& type) {
  testing::RecordingLogSink log;
  auto run = testing::run_text(loop_through_one_path(type), &log);
  REQUIRE(run->result.status == RunResult::Status::kCompleted);
  const auto& a = logged(log, "src", "y").values;
  const auto& ya = logged(log, "two", "ya").values;
  const auto& b = logged(log, "back", "y").values;
  const auto& yb = logged(log, "two", "yb").values;
  REQUIRE(a.size() == 11);
  REQUIRE(yb.size() == a.size());
  // A sine changes from row to row: an output computed from the previous instant's b would
  // differ. Every value is the product of the same factors in the same order: exact.
  bool varies = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    CHECK(ya[k] == 2.0 * a[k]);
    CHECK(b[k] == 5.0 * (2.0 * a[k]));
    CHECK(yb[k] == 3.0 * (5.0 * (2.0 * a[k])));
    varies = varies || (k > 0 && a[k] != a[k - 1]);
  }
  CHECK(varies);
}

}  // namespace

TEST_CASE("per-output feedthrough: a loop through one of two independent paths runs") {
  SUBCASE("reads() in the description") { check_same_instant_values("testing.two_paths"); }
  SUBCASE("declare_output_reads() in the constructor") {
    check_same_instant_values("testing.two_paths_declared");
  }
}

TEST_CASE("per-output feedthrough: the block is evaluated once per position the order needs") {
  SUBCASE("in the loop: before the gain (ya) and after it (yb), twice per instant") {
    const Scenario sc = parse_scenario(loop_through_one_path("testing.two_paths"), "loop.toml");
    auto diagram = Diagram::build(sc);
    const int two = diagram->find("two");
    const int back = diagram->find("back");
    const auto& calls = diagram->output_order();
    REQUIRE(std::count(calls.begin(), calls.end(), two) == 2);
    const auto first_two = std::find(calls.begin(), calls.end(), two);
    const auto at_back = std::find(calls.begin(), calls.end(), back);
    const auto last_two = std::find(first_two + 1, calls.end(), two);
    CHECK(first_two < at_back);
    CHECK(at_back < last_two);
    // order(): every block once, where its last call is.
    const auto& order = diagram->order();
    CHECK(order.size() == static_cast<std::size_t>(diagram->size()));
    CHECK(std::count(order.begin(), order.end(), two) == 1);
    CHECK(std::find(order.begin(), order.end(), back) < std::find(order.begin(), order.end(), two));

    Simulator sim(*diagram, sc);
    REQUIRE(sim.run(nullptr).status == RunResult::Status::kCompleted);
    const auto& block = dynamic_cast<const TwoPaths&>(diagram->block(two));
    CHECK(block.calls == 2 * 11);  // 11 instants: 0, 1, …, 10 ms
  }
  SUBCASE("fed from outside only: one call per instant, as an ordinary block") {
    const std::string text = R"(
[simulation]
t_end = 0.01
[log]
period = 1e-3
[[block]]
name = "src"
type = "trajectory.sine"
frequency = 70.0
[[block]]
name = "two"
type = "testing.two_paths"
[[block]]
name = "after"
type = "math.gain"
gain = 5.0
[connections]
two.a = "src.y"
two.b = "src.y"
after.u = "two.yb"
)";
    const Scenario sc = parse_scenario(text, "no_loop.toml");
    auto diagram = Diagram::build(sc);
    CHECK(diagram->output_order() == diagram->order());
    Simulator sim(*diagram, sc);
    REQUIRE(sim.run(nullptr).status == RunResult::Status::kCompleted);
    CHECK(dynamic_cast<const TwoPaths&>(diagram->block(diagram->find("two"))).calls == 11);
  }
}

TEST_CASE("per-output feedthrough: a loop through both paths is an algebraic loop") {
  // two.ya → g1 → two.b and two.yb → g2 → two.a: ya reads a, which yb drives through g2,
  // and yb reads b, which ya drives through g1 — output → input → the same output.
  const std::string text = R"(
[simulation]
t_end = 0.01
[[block]]
name = "two"
type = "testing.two_paths"
[[block]]
name = "g1"
type = "math.gain"
gain = 5.0
[[block]]
name = "g2"
type = "math.gain"
gain = 0.5
[connections]
g1.u = "two.ya"
two.b = "g1.y"
g2.u = "two.yb"
two.a = "g2.y"
)";
  const Scenario sc = parse_scenario(text, "both.toml");
  std::string message;
  try {
    Diagram::build(sc);
  } catch (const ScenarioError& e) {
    message = e.what();
  }
  INFO(message);
  CHECK(message.find("algebraic loop") != std::string::npos);
  for (const char* hop : {"two.ya → g1.u", "g1.y → two.b", "two.yb → g2.u", "g2.y → two.a"}) {
    CHECK(message.find(hop) != std::string::npos);
  }
}

TEST_CASE("per-output feedthrough: an output fed back into an input it reads is refused") {
  // ya reads a; ya drives a through a gain: a loop through the one path.
  const std::string text = R"(
[simulation]
t_end = 0.01
[[block]]
name = "src"
type = "trajectory.constant"
value = 1.0
[[block]]
name = "two"
type = "testing.two_paths"
[[block]]
name = "g"
type = "math.gain"
gain = 0.5
[connections]
g.u = "two.ya"
two.a = "g.y"
two.b = "src.y"
)";
  const Scenario sc = parse_scenario(text, "self.toml");
  std::string message;
  try {
    Diagram::build(sc);
  } catch (const ScenarioError& e) {
    message = e.what();
  }
  INFO(message);
  CHECK(message.find("algebraic loop") != std::string::npos);
  CHECK(message.find("two.ya → g.u") != std::string::npos);
  CHECK(message.find("g.y → two.a") != std::string::npos);
  CHECK(message.find("two.b") == std::string::npos);  // not on the cycle
}
