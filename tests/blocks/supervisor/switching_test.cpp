// supervisor.switching: the switching rule (4.1), the hold of v(t_si) and the restart (4.5)–(4.7),
// driven by hand.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "support/block_harness.hpp"
#include "support/recording_log_sink.hpp"
#include "support/run_scenario.hpp"

namespace {
using piezosim::ParamValue;
using piezosim::Rational;
using piezosim::SampleTime;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;

// T = 2⁻¹⁰ s and thresholds that are powers of two: every e, ė below is exact in binary, so
// the comparisons at the thresholds are tested exactly.
constexpr double kT = 1.0 / 1024;

struct Hit {
  double u;
  double mode;
  double active1;
  double active2;
};

Hit hit(BlockHarness& h, int k, double r, double y, double u1, double u2) {
  h.set_input("r", r);
  h.set_input("y", y);
  h.set_input("u1", u1);
  h.set_input("u2", u2);
  h.hit(double(k) * kT);
  return Hit{h.out("u"), h.out("mode"), h.out("active1"), h.out("active2")};
}

BlockHarness supervisor(std::map<std::string, ParamValue> extra = {}) {
  std::map<std::string, ParamValue> p{{"period", kT}, {"e_tr", 0.25}, {"e_dtr", 64.0}};
  for (auto& [k, v] : extra) p[k] = v;
  return BlockHarness("supervisor.switching", p);
}
}  // namespace

TEST_CASE("supervisor.switching: description, rate and the outputs before the first hit") {
  BlockHarness h = supervisor();
  CHECK(h.block().sample_time().kind == SampleTime::Kind::kDiscrete);
  CHECK(h.block().sample_time().period == Rational{1, 1024});
  CHECK(h.out("u") == 0.0);
  CHECK(h.out("mode") == 1.0);
  CHECK(h.out("active1") == 1.0);
  CHECK(h.out("active2") == 0.0);
  // mode and active read r and y only; u reads the controllers too.
  const auto& outs = h.block().description().outputs;
  REQUIRE(outs.size() == 4);
  CHECK(outs[0].name == "u");
  CHECK(outs[0].reads == std::vector<std::string>{"r", "y", "u1", "u2"});
  for (std::size_t i = 1; i < 4; ++i) {
    CAPTURE(outs[i].name);
    CHECK(outs[i].reads_declared);
    CHECK(outs[i].reads == std::vector<std::string>{"r", "y"});
  }
}

TEST_CASE(
    "supervisor.switching: ė = 0 at the first hit, so a large initial error stays in mode 1") {
  BlockHarness h = supervisor();
  // e_0 = 100 m: any difference from e_{−1} = 0 would exceed e_dtr = 64 m/s by far.
  const Hit first = hit(h, 0, 100.0, 0.0, 3.0, -7.0);
  CHECK(first.mode == 1.0);
  CHECK(first.u == 3.0);  // v = 0 held at t = 0, plus controller 1
  // Same error at the next hit: ė = 0 again, still mode 1.
  CHECK(hit(h, 1, 100.0, 0.0, 4.0, -7.0).mode == 1.0);
}

TEST_CASE("supervisor.switching: 1 → 2 when |ė| > e_dtr, strictly, 2 → 1 when |e| ≤ e_tr") {
  BlockHarness h = supervisor();
  hit(h, 0, 0.0, 0.0, 0.0, 0.0);
  // ė = (e_k − e_{k−1})/T: e = 1/16 → ė = 64 = e_dtr exactly: no switch (the rule is >).
  CHECK(hit(h, 1, 0.0625, 0.0, 0.0, 0.0).mode == 1.0);
  // Falling as fast is a jump as well: |ė| counts.
  CHECK(hit(h, 2, 0.0, 0.0, 0.0, 0.0).mode == 1.0);   // ė = −64: not > 64
  const Hit jump = hit(h, 3, -0.125, 0.0, 0.0, 0.0);  // ė = −128
  CHECK(jump.mode == 2.0);
  CHECK(jump.active1 == 0.0);
  CHECK(jump.active2 == 1.0);
  // In mode 2 only |e| matters: a fast change does not switch, a large error keeps mode 2.
  CHECK(hit(h, 4, 1.0, 0.0, 0.0, 0.0).mode == 2.0);
  CHECK(hit(h, 5, 0.5, 0.0, 0.0, 0.0).mode == 2.0);
  // |e| = e_tr exactly: back to 1 (the rule is ≤), whatever ė is.
  const Hit back = hit(h, 6, 0.0, 0.25, 0.0, 0.0);
  CHECK(back.mode == 1.0);
  CHECK(back.active1 == 1.0);
  CHECK(back.active2 == 0.0);
  // In mode 1 a small |e| changes nothing, and the rate is measured from the last hit.
  CHECK(hit(h, 7, 0.0, 0.25, 0.0, 0.0).mode == 1.0);
}

TEST_CASE("supervisor.switching: holds v(t_si) and adds the increment from the switch hit on") {
  BlockHarness h = supervisor();
  // Mode 1, controller 1 drives: u = 0 + u1.
  CHECK(hit(h, 0, 0.0, 0.0, 1.5, 100.0).u == 1.5);
  CHECK(hit(h, 1, 0.0, 0.0, 2.5, 100.0).u == 2.5);
  // A jump: at the switch u is the last output, v(t_si) = 2.5, plus controller 2's increment
  // at this hit (Eq. 4.6: the DAC holds it over t_si < t); controller 1 is ignored.
  const Hit at_switch = hit(h, 2, 1.0, 0.0, 7.0, 100.0);
  CHECK(at_switch.mode == 2.0);
  CHECK(at_switch.u == 102.5);
  // After it: v(t_si) + controller 2's increment; controller 1 is ignored.
  CHECK(hit(h, 3, 1.0, 0.5, 7.0, 0.75).u == 3.25);
  CHECK(hit(h, 4, 1.0, 0.625, -9.0, 1.25).u == 3.75);
  // Back to mode 1: now holding 3.75, plus controller 1's increment at the switch …
  const Hit back = hit(h, 5, 1.0, 1.0, -9.0, 50.0);
  CHECK(back.mode == 1.0);
  CHECK(back.u == 3.75 - 9.0);
  // … and adding controller 1's increment since its restart.
  CHECK(hit(h, 6, 1.0, 1.0, 0.5, 50.0).u == 4.25);
}

TEST_CASE("supervisor.switching: initial_mode = 2 starts with the step controller in charge") {
  BlockHarness h = supervisor({{"initial_mode", std::int64_t{2}}});
  CHECK(h.out("mode") == 2.0);
  CHECK(h.out("active2") == 1.0);
  const Hit first = hit(h, 0, 1.0, 0.0, 5.0, -2.0);  // |e| = 1 > e_tr: stays 2
  CHECK(first.mode == 2.0);
  CHECK(first.u == -2.0);  // v = 0 held at t = 0, original coordinates
  const Hit settled = hit(h, 1, 1.0, 0.875, 5.0, -2.0);  // |e| = 1/8 ≤ 1/4
  CHECK(settled.mode == 1.0);
  CHECK(settled.u == -2.0 + 5.0);  // v(t_si) = −2 held, plus controller 1
  // A new run starts over in the initial mode with v = 0.
  h.initialize();
  CHECK(h.out("mode") == 2.0);
  CHECK(h.out("u") == 0.0);
  CHECK(hit(h, 0, 1.0, 0.0, 5.0, -2.0).u == -2.0);
}

TEST_CASE("supervisor.switching: output() is pure, the state advances only in update()") {
  BlockHarness h = supervisor();
  hit(h, 0, 0.0, 0.0, 1.0, 0.0);
  h.set_input("r", 1.0);  // ė = 1024 > 64: this hit switches
  h.set_input("u2", 9.0);
  for (int call = 0; call < 3; ++call) {
    h.eval(kT);
    CHECK(h.out("mode") == 2.0);
    CHECK(h.out("u") == 1.0 + 9.0);
  }
  // As the engine does: (mode, active) first with stale controller outputs, then u again with
  // the fresh ones; the decision does not change in between.
  h.set_input("u1", -4.0);
  h.eval(kT);
  CHECK(h.out("mode") == 2.0);
  CHECK(h.out("u") == 1.0 + 9.0);
  h.block().update(h.context(kT));
  CHECK(hit(h, 2, 1.0, 0.0, -4.0, 9.0).u == 10.0);
}

TEST_CASE("supervisor.switching: invalid parameters name themselves") {
  CHECK(parameter_error("supervisor.switching", {{"period", kT}, {"initial_mode", std::int64_t{3}}})
            .parameter() == "initial_mode");
  CHECK(parameter_error("supervisor.switching", {{"period", kT}, {"e_tr", -1e-9}}).parameter() ==
        "e_tr");
  CHECK(parameter_error("supervisor.switching", {{"period", kT}, {"e_dtr", -1.0}}).parameter() ==
        "e_dtr");
  CHECK(parameter_error("supervisor.switching", {{"e_tr", 1e-9}}).parameter() == "period");
}

namespace {
// Two PIDs under the supervisor, wired as the issue gives it for the robust adaptive one: the
// loop pid → sup.u → … → pid.active passes the supervisor on its two independent paths. pid1
// is a slow integral controller (in charge while tracking), pid2 a fast PD-like step
// controller; the reference jumps by 1 µm at 5 ms on the Table 3.3 stage.
const char* kTwoPids = R"(
[simulation]
t_end = 0.02

[[block]]
name = "ref"
type = "trajectory.step"
time = 5e-3
final = 1e-6

[[block]]
name = "pid1"
type = "control.pid"
period = 50e-6
ki = 2e8

[[block]]
name = "pid2"
type = "control.pid"
period = 50e-6
kp = 1.296e7
ki = 5.832e9
kd = 800.0

[[block]]
name = "sup"
type = "supervisor.switching"
period = 50e-6
e_tr = 5e-9
e_dtr = 5e-4

[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 3.0
gain = 1e-6

[[block]]
name = "adc"
type = "daq.sample_hold"
period = 50e-6

[connections]
pid1.r = "ref.y"
pid1.y = "adc.y"
pid1.active = "sup.active1"
pid2.r = "ref.y"
pid2.y = "adc.y"
pid2.active = "sup.active2"
sup.r = "ref.y"
sup.y = "adc.y"
sup.u1 = "pid1.u"
sup.u2 = "pid2.u"
stage.u = "sup.u"
adc.u = "stage.y"

[log]
signals = ["sup.u", "sup.mode", "pid1.u", "pid2.u", "stage.y"]
period = 50e-6
)";
}  // namespace

TEST_CASE("supervisor.switching in a loop: two PIDs, the step handed to the fast one and back") {
  piezosim::testing::RecordingLogSink sink;
  auto run = piezosim::testing::run_text(kTwoPids, &sink);
  REQUIRE(run->result.status == piezosim::RunResult::Status::kCompleted);
  const auto& times = sink.axis_of(sink.signal("sup", "u")).times;
  const auto& u = sink.signal("sup", "u").values;
  const auto& mode = sink.signal("sup", "mode").values;
  const auto& u1 = sink.signal("pid1", "u").values;
  const auto& u2 = sink.signal("pid2", "u").values;
  const auto& y = sink.signal("stage", "y").values;
  REQUIRE(u.size() == times.size());
  std::size_t up = 0, down = 0;
  double held = 0.0;  // v(t_si), reconstructed from the log
  for (std::size_t k = 0; k < times.size(); ++k) {
    CAPTURE(times[k]);
    const bool switched = k > 0 && mode[k] != mode[k - 1];
    if (switched) {
      held = u[k - 1];
      (mode[k] == 2.0 ? up : down) = k;
    }
    // u = v(t_si) + the increment of the one in charge, exactly, at the switch hit too.
    CHECK(u[k] == held + (mode[k] == 1.0 ? u1[k] : u2[k]));
    // The one standing by outputs 0.
    if (mode[k] == 1.0) CHECK(u2[k] == 0.0);
    if (mode[k] == 2.0) CHECK(u1[k] == 0.0);
    // pid1 (integral only) restarts its integral at t_si: its increment there is 0.
    if (switched && mode[k] == 1.0) CHECK(u1[k] == 0.0);
  }
  // The jump at 5 ms hands over at once (ė = 1 µm / 50 µs = 0.02 m/s > e_dtr) …
  REQUIRE(up > 0);
  CHECK(times[up] == doctest::Approx(5e-3).epsilon(1e-9));
  // … and pid2 answers at that hit, Eq. (4.6) at t_si⁺: kp·e + kd·ė with ė the backward
  // difference (the reference jumped from 0 to 1 µm, the stage had not moved yet).
  const double e_up = 1e-6 - y[up];
  const double e_before = 0.0 - y[up - 1];
  CHECK(u2[up] == doctest::Approx(1.296e7 * e_up + 800.0 * (e_up - e_before) / 50e-6));
  // … and the fast controller brings the stage within e_tr, which hands it back.
  REQUIRE(down > up);
  CHECK(std::abs(1e-6 - y[down]) < 1e-8);
  // Within about two time constants of the stage's slow pole, ωn(ζ − √(ζ² − 1)) = 463 rad/s
  // (2.2 ms): the sampled PID cancels it only nearly, and its small residue is the last
  // 20 nm the error takes to enter the 5 nm band.
  CHECK(times[down] < 10e-3);
  // The slow one holds the position from there on: no restart of the integral pulls it away.
  CHECK(std::abs(1e-6 - y.back()) < 2e-8);
}
