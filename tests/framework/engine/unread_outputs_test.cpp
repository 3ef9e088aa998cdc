// A block none of whose outputs is read or logged gets no output() calls (it would compute
// nothing anyone sees); its update() still runs at every hit. A block without outputs keeps its
// output() calls. Both on the cycle path and on the general path.
#include <doctest/doctest.h>

#include <string>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/registry.hpp"
#include "framework/scenario.hpp"
#include "support/run_scenario.hpp"

namespace {

using namespace piezosim;

/// Discrete, 1 kHz; counts its output() and update() calls. With `has_output`, y = 1.
class CallCounter : public Block {
 public:
  static BlockDescription description() {
    return BlockDescription{"testing.call_counter", "test block: counts output() and update()"}
        .param(Param::boolean("has_output", "declare output y").defaults_to(true));
  }
  explicit CallCounter(const BlockArgs& a) : Block(a) {
    set_sample_time(SampleTime::discrete(Rational{1, 1000}, Rational{0, 1}));
    if (a.params->boolean("has_output")) declare_output("y", 1, "-");
  }
  void initialize(double*) override {
    outputs_called = 0;
    updates = 0;
  }
  void output(const Context&) const override {
    ++outputs_called;
    if (!outputs().empty()) out(0)[0] = 1.0;
  }
  void update(const Context&) override { ++updates; }
  mutable long outputs_called = 0;  // instrumentation, not state: output() stays pure
  long updates = 0;
};
PZ_REGISTER_BLOCK(CallCounter);

CallCounter& counter(testing::ScenarioRun& run, const char* name) {
  return dynamic_cast<CallCounter&>(run.block(name));
}

std::string scenario(const std::string& rest) {
  return R"(
[simulation]
t_end = 0.01
[[block]]
name = "unread"
type = "testing.call_counter"
[[block]]
name = "read"
type = "testing.call_counter"
[[block]]
name = "sink"
type = "testing.call_counter"
has_output = false
[[block]]
name = "gain"
type = "math.gain"
gain = 2.0
[connections]
gain.u = "read.y"
)" + rest;
}

/// Without a [log] table every signal is logged (and so read): this logs only gain.y.
std::string unlogged(const std::string& rest) {
  return scenario(rest + "[log]\nsignals = [\"gain.y\"]\n");
}

void check_calls(const std::string& text, long read_outputs) {
  auto run = testing::run_text(text);
  REQUIRE(run->result.status == RunResult::Status::kCompleted);
  CHECK(counter(*run, "unread").outputs_called == 0);
  CHECK(counter(*run, "unread").updates == 11);  // 0, 1, …, 10 ms
  CHECK(counter(*run, "read").outputs_called == read_outputs);
  CHECK(counter(*run, "read").updates == 11);
  CHECK(counter(*run, "sink").outputs_called == 11);
  CHECK(counter(*run, "sink").updates == 11);
}

}  // namespace

TEST_CASE("engine: a block whose outputs nothing reads is not evaluated, its updates run") {
  SUBCASE("the cycle path (one rate, no solver)") { check_calls(unlogged(""), 11); }
  SUBCASE("the general path (a time event breaks the cycle)") {
    check_calls(unlogged(R"(
[[block]]
name = "step"
type = "trajectory.step"
time = 2.5e-3
)"),
                11);
  }
  SUBCASE("without a file, logged outputs are still computed unless the caller declines") {
    const std::string text = scenario("[log]\nsignals = [\"unread.y\"]\n");
    const Scenario sc = parse_scenario(text, "unread_outputs.toml");
    auto diagram = Diagram::build(sc);
    Simulator sim(*diagram, sc);
    REQUIRE(sim.run(nullptr).status == RunResult::Status::kCompleted);
    auto& unread = dynamic_cast<CallCounter&>(diagram->block(diagram->find("unread")));
    CHECK(unread.outputs_called == 11);
    CHECK(diagram->block(diagram->find("unread")).outputs()[0].data[0] == 1.0);
    sim.set_log_only_outputs(false);  // what a metrics-only sweep does
    REQUIRE(sim.run(nullptr).status == RunResult::Status::kCompleted);
    CHECK(unread.outputs_called == 0);
    CHECK(unread.updates == 11);
  }
  SUBCASE("a logged output is read, and without [log] every output is") {
    CHECK(counter(*testing::run_text(scenario("")), "unread").outputs_called == 11);
    auto run = testing::run_text(scenario("[log]\nsignals = [\"unread.y\"]\n"));
    REQUIRE(run->result.status == RunResult::Status::kCompleted);
    CHECK(counter(*run, "unread").outputs_called == 11);
  }
}
