#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "framework/registry.hpp"
#include "support/block_harness.hpp"
#include "support/run_scenario.hpp"

namespace {
using namespace piezosim;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;

/// Records the times its input changes value at major times (a relay's switches).
class SwitchRecorder : public Block {
 public:
  static BlockDescription description() {
    return BlockDescription{"testing.switch_recorder", "test block: times its input changes"}.input(
        "u", 1, "", "watched signal");
  }
  explicit SwitchRecorder(const BlockArgs& a) : Block(a) { set_needs_commit(); }
  void initialize(double* x0) override {
    (void)x0;
    times.clear();
    started_ = false;
  }
  void output(const Context& ctx) const override { (void)ctx; }
  void commit(const Context& ctx) override {
    if (started_ && in(0)[0] != last_) times.push_back(ctx.t);
    last_ = in(0)[0];
    started_ = true;
  }
  std::vector<double> times;

 private:
  double last_ = 0.0;
  bool started_ = false;
};
PZ_REGISTER_BLOCK(SwitchRecorder);
}  // namespace

TEST_CASE("math.relay: hysteresis, on at `on`, off at `off`, held in between") {
  BlockHarness h("math.relay",
                 {{"on", 1.0}, {"off", -1.0}, {"on_value", 5.0}, {"off_value", -5.0}});
  const std::vector<double> u{0.0, 0.99, 1.0, 0.0, -0.99, -1.0, 0.5, 2.0, -3.0};
  const std::vector<double> y{-5.0, -5.0, 5.0, 5.0, 5.0, -5.0, -5.0, 5.0, -5.0};
  for (std::size_t k = 0; k < u.size(); ++k) {
    h.set_input("u", u[k]);
    h.hit(static_cast<double>(k));
    CHECK(h.out("y") == y[k]);
  }
}

TEST_CASE("math.relay: trial stages hold the mode, a located crossing switches it") {
  BlockHarness h("math.relay", {{"on", 1.0}, {"off", 0.0}});
  h.set_input("u", 0.5);
  h.hit(0.0);
  h.set_input("u", 1.5);
  h.eval(0.1, /*major=*/false);
  CHECK(h.out("y") == 0.0);  // the crossing is not located yet
  const int fired[2] = {+1, 0};
  h.block().on_zero_crossing(h.context(0.05), nullptr, fired);
  h.eval(0.1, false);
  CHECK(h.out("y") == 1.0);
}

TEST_CASE("math.relay: a sine switches at the exact crossing times") {
  // u = sin(2π·5·t); on at u = 0.5 rising: t = (1/12 + k)/5; off at u = −0.5 falling:
  // t = (7/12 + k)/5 — none on a log time. The integrator gives the solver a state to advance
  // (root finding runs inside its steps); its value checks that the switches reached it.
  auto run = piezosim::testing::run_text(R"(
[simulation]
t_end = 0.5
[solver]
method = "erk"
rtol = 1e-10
atol = 1e-12
[[block]]
name = "u"
type = "trajectory.sine"
frequency = 5.0
[[block]]
name = "relay"
type = "math.relay"
on = 0.5
off = -0.5
[[block]]
name = "rec"
type = "testing.switch_recorder"
[[block]]
name = "int"
type = "math.integrator"
[connections]
relay.u = "u.y"
rec.u = "relay.y"
int.u = "relay.y"
[log]
period = 1e-2
)");
  CAPTURE(run->result.message);
  REQUIRE(run->result.status == RunResult::Status::kCompleted);
  const auto& rec = dynamic_cast<SwitchRecorder&>(run->block("rec"));
  std::vector<double> expected;
  for (int k = 0; k < 3; ++k) {
    expected.push_back((1.0 / 12 + k) / 5);
    expected.push_back((7.0 / 12 + k) / 5);
  }
  while (expected.back() > 0.5) expected.pop_back();
  REQUIRE(rec.times.size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    CAPTURE(i);
    CHECK(std::abs(rec.times[i] - expected[i]) < 1e-9);
  }
  CHECK(run->result.stats.zero_crossings >= static_cast<long>(expected.size()));
  // ∫ y dt over [0, 0.5]: on over [1/60, 7/60], [13/60, 19/60] and [25/60, 30/60]: 17/60 s.
  CHECK(run->block("int").outputs()[0].data[0] == doctest::Approx(17.0 / 60).epsilon(1e-8));
}

TEST_CASE("math.relay: off above on names `off`") {
  CHECK(parameter_error("math.relay", {{"on", 0.0}, {"off", 1.0}}).parameter() == "off");
}
