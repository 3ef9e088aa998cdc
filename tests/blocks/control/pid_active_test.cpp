// control.pid's optional `active` input: the restart of Chapter 4, Eq. (4.4)–(4.6).
#include <doctest/doctest.h>

#include <map>
#include <string>
#include <vector>

#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;
using V = std::vector<double>;

/// A PID with `active` connected (or not, as the engine marks an input nothing drives).
BlockHarness pid_with(std::map<std::string, piezosim::ParamValue> params, bool connected = true) {
  BlockHarness h("control.pid", std::move(params));
  auto& inputs = h.block().mutable_inputs();
  inputs.at(static_cast<std::size_t>(h.block().find_input("active"))).connected = connected;
  h.initialize();  // as the engine does: the wiring is known before every run's initialize()
  return h;
}

V run(BlockHarness& h, const V& e, const V& active, double period) {
  V u;
  for (std::size_t k = 0; k < e.size(); ++k) {
    h.set_input("r", e[k]);
    h.set_input("y", 0.0);
    h.set_input("active", active[k]);
    h.hit(double(k) * period);
    u.push_back(h.out("u"));
  }
  return u;
}
}  // namespace

TEST_CASE("control.pid: `active` is optional, 1 by default, and read at the same instant") {
  BlockHarness h("control.pid", {{"period", 1e-3}});
  const auto& inputs = h.block().description().inputs;
  REQUIRE(inputs.size() == 3);
  CHECK(inputs[2].name == "active");
  CHECK(inputs[2].optional);
  CHECK(inputs[2].default_value == 1.0);
  CHECK(inputs[2].feedthrough);
}

TEST_CASE("control.pid: unconnected `active` is today's PID, whatever its buffer holds") {
  const std::map<std::string, piezosim::ParamValue> params{
      {"period", 0.5}, {"kp", 1.0}, {"ki", 1.0}, {"kd", 0.25}};
  BlockHarness h = pid_with(params, false);
  // Unconnected, whatever its buffer holds (here 0) must not stand the PID by.
  const V u = run(h, V{1, 1, 2}, V{0, 0, 0}, 0.5);
  // u_k = kp·e_k + ki·I_k + kd·(e_k − e_{k−1})/T with I = 0.5, 1.0, 2.0.
  CHECK(u == V{2.0, 2.0, 4.5});
}

TEST_CASE(
    "control.pid: stand-by outputs 0; the rising edge restarts I from 0, u from kp·e + kd·ė") {
  // T = 0.5, kp = 1, ki = 1, kd = 0.25; e = 1, 1, 2, 2, 3, 3, 3; active 1, 1, 0, 0, 1, 1, 1.
  //   k = 0, 1: in charge from t = 0 (no restart): I = 0.5, 1.0; D = 2, 0 → u = 2, 2
  //   k = 2, 3: standing by: u = 0, I not advanced; D = (e_k − e_{k−1})/T still = 2, 0
  //   k = 4: the rising edge (t_si): I = 0 (Eq. 4.4 integrates from t_si), u = v_i(0⁺) =
  //          kp·e + kd·D = 3 + 0.25·(3 − 2)/0.5 = 3.5 (Eq. 4.6, held over t_si < t)
  //   k = 5: I = T·e_5 = 1.5, D = (3 − 3)/T = 0 → u = 3 + 1.5 = 4.5 (no derivative kick: e_4
  //          was followed while standing by, Eq. 4.3: ė_i = ė)
  //   k = 6: I = 3 → u = 6
  BlockHarness h = pid_with({{"period", 0.5}, {"kp", 1.0}, {"ki", 1.0}, {"kd", 0.25}});
  const V u = run(h, V{1, 1, 2, 2, 3, 3, 3}, V{1, 1, 0, 0, 1, 1, 1}, 0.5);
  CHECK(u == V{2.0, 2.0, 0.0, 0.0, 3.5, 4.5, 6.0});

  // A controller standing by from t = 0 restarts at its first rising edge: u = kp·e there.
  h.initialize();
  CHECK(run(h, V{1, 1, 1, 1}, V{0, 0, 1, 1}, 0.5) == V{0.0, 0.0, 1.0, 1.5});
}

TEST_CASE("control.pid: the restart with the trapezoidal rule integrates from t_si") {
  // I after the edge at k = 1: T·(e_2 + e_1)/2 = 0.5·(3 + 1)/2 = 1 — the trapezoid over
  // [t_si, t_2], nothing from before the switch.
  BlockHarness h =
      pid_with({{"period", 0.5}, {"ki", 1.0}, {"discretisation", std::string("trapezoidal")}});
  CHECK(run(h, V{5, 1, 3}, V{0, 1, 1}, 0.5) == V{0.0, 0.0, 1.0});
}

TEST_CASE("control.pid: a change of `active` between output() and update() is not cached away") {
  BlockHarness h = pid_with({{"period", 1.0}, {"ki", 1.0}});
  h.set_input("r", 1.0);
  h.set_input("active", 1.0);
  h.hit(0.0);  // I = 1, u = 1
  // output() sees the controller in charge, update() the stand-by: update() must store the
  // stand-by's step, so the next active hit is a restart (u = 0), not I = 2.
  h.eval(1.0);
  CHECK(h.out("u") == 2.0);
  h.set_input("active", 0.0);
  h.block().update(h.context(1.0));
  h.set_input("active", 1.0);
  h.hit(2.0);
  CHECK(h.out("u") == 0.0);
  h.hit(3.0);
  CHECK(h.out("u") == 1.0);
}
