// Multi-rate timing: hits land on exact ticks, never drift, and shared hits run in the one
// sorted order (a block fed by another sees that block's new output at a shared instant).
#include <doctest/doctest.h>

#include <vector>

#include "framework/registry.hpp"
#include "support/run_scenario.hpp"

namespace {

using namespace piezosim;

/// Discrete; optional input `u` (feedthrough); output y = u, or its own hit index without
/// input. Records every hit time and the input it saw.
class HitRecorder : public Block {
 public:
  static BlockDescription description() {
    return BlockDescription{"testing.hit_recorder", "test block: records its sample hits"}
        .param(Param::period("period", "sample period").positive().required())
        .param(Param::period("offset", "offset").defaults_to(0.0))
        .param(Param::boolean("has_input", "declare input u").defaults_to(false))
        .variadic_input("u", "-", "optional input")
        .output("y", 1, "-", "the input, or the hit index");
  }
  explicit HitRecorder(const BlockArgs& a) : Block(a) {
    set_sample_time(SampleTime::discrete(a.params->period("period"), a.params->period("offset")));
    if (a.params->boolean("has_input")) declare_input("u", 1, "-", true);
  }
  void initialize(double*) override {
    times.clear();
    seen.clear();
    count_ = 0;
  }
  void output(const Context&) const override {
    out(0)[0] = inputs().empty() ? static_cast<double>(count_) : in(0)[0];
  }
  void update(const Context& ctx) override {
    times.push_back(ctx.t);
    seen.push_back(inputs().empty() ? -1.0 : in(0)[0]);
    ++count_;
  }
  std::vector<double> times;
  std::vector<double> seen;

 private:
  long count_ = 0;
};
PZ_REGISTER_BLOCK(HitRecorder);

HitRecorder& recorder(testing::ScenarioRun& run, const char* name) {
  return dynamic_cast<HitRecorder&>(run.block(name));
}

}  // namespace

TEST_CASE("multi-rate: 20 kHz, 3 kHz and 1 kHz hit their exact ticks after 10^6 hits") {
  const char* text = R"(
[simulation]
t_end = 50.0
[[block]]
name = "fast"
type = "testing.hit_recorder"
period = 50e-6
[[block]]
name = "mid"
type = "testing.hit_recorder"
period = "1/3000"
has_input = true
[[block]]
name = "slow"
type = "testing.hit_recorder"
period = 1e-3
has_input = true
[connections]
slow.u = "mid.y"
mid.u = "fast.y"
)";
  auto run = testing::run_text(text);
  REQUIRE(run->result.status == RunResult::Status::kCompleted);
  CHECK(run->simulator->time_base().ticks_per_second() == 60000);
  auto& fast = recorder(*run, "fast");
  auto& mid = recorder(*run, "mid");
  auto& slow = recorder(*run, "slow");
  REQUIRE(fast.times.size() == 1'000'001);
  REQUIRE(mid.times.size() == 150'001);
  REQUIRE(slow.times.size() == 50'001);
  bool exact = true;
  for (std::size_t k = 0; k < fast.times.size(); ++k) {
    exact = exact && fast.times[k] == static_cast<double>(k) / 20000.0;
  }
  CHECK(exact);
  CHECK(fast.times.back() == 50.0);
  // mid hit j sees fast's count: new at shared instants (20j/3 integral), held otherwise.
  bool held = true;
  for (std::size_t j = 0; j < mid.times.size(); ++j) {
    held = held && mid.times[j] == static_cast<double>(j) / 3000.0;
    held = held && mid.seen[j] == static_cast<double>((20 * j) / 3);
  }
  CHECK(held);
  // Every third 3 kHz hit coincides with a 1 kHz hit, and slow sees mid's new output there.
  bool shared = true;
  for (std::size_t m = 0; m < slow.times.size(); ++m) {
    shared = shared && slow.times[m] == mid.times[3 * m];
    shared = shared && slow.seen[m] == static_cast<double>(20 * m);
  }
  CHECK(shared);
}

TEST_CASE("multi-rate: an offset shifts the hits without drift") {
  const char* text = R"(
[simulation]
t_end = 1.0
[[block]]
name = "a"
type = "testing.hit_recorder"
period = 1e-3
offset = 2.5e-4
)";
  auto run = testing::run_text(text);
  auto& a = recorder(*run, "a");
  REQUIRE(a.times.size() == 1000);
  CHECK(a.times.front() == 2.5e-4);
  for (std::size_t k = 0; k < a.times.size(); ++k) {
    CHECK(a.times[k] == static_cast<double>(1 + 4 * k) / 4000.0);
  }
}
