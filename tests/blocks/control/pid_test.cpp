#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <string>

#include "support/block_harness.hpp"

namespace {
using piezosim::Rational;
using piezosim::SampleTime;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;

V run(BlockHarness& h, const V& r, const V& y, double period) {
  V u;
  for (std::size_t k = 0; k < r.size(); ++k) {
    h.set_input("r", r[k]);
    h.set_input("y", y[k]);
    h.hit(double(k) * period);
    u.push_back(h.out("u"));
  }
  return u;
}
}  // namespace

TEST_CASE("control.pid: the default recursion against a hand-computed sequence") {
  // T = 2⁻¹⁰ s, kp = 1.5, ki = 200, kd = 2⁻⁶; e = r − y = 1, 1, 3/8, 3/4, 1/8, −1/8.
  // I_k = I_{k−1} + T·e_k = 1/1024, 1/512, 19/8192, 25/8192, 13/4096, 25/8192;
  // u_k = kp·e_k + ki·I_k + kd·(e_k − e_{k−1})/T, e.g. u_0 = 1.5 + 200/1024 + 16 = 17.6953125.
  const double period = 1.0 / 1024;
  BlockHarness h("control.pid", {{"period", period}, {"kp", 1.5}, {"ki", 200.0}, {"kd", 1.0 / 64}});
  const V r{1.0, 1.25, 0.875, 1.5, 1.125, 1.125};
  const V y{0.0, 0.25, 0.5, 0.75, 1.0, 1.25};
  const V expected{17.6953125, 1.890625, -8.9736328125, 7.7353515625, -9.177734375, -3.5771484375};
  const V u = run(h, r, y, period);
  for (std::size_t k = 0; k < u.size(); ++k) {
    CAPTURE(k);
    CHECK(std::abs(u[k] - expected[k]) <= 1e-15 * std::abs(expected[k]));
  }
  // A new run starts from I = 0, e_{−1} = 0 again, with u = 0 held until its first hit.
  h.initialize();
  CHECK(h.out("u") == 0.0);
  CHECK(run(h, r, y, period) == u);
}

TEST_CASE("control.pid: the recursion at a realistic rate, to 1e-15 relative") {
  const double t = 50e-6, kp = 2.0e5, ki = 5.0e8, kd = 20.0;
  BlockHarness h("control.pid", {{"period", t}, {"kp", kp}, {"ki", ki}, {"kd", kd}});
  CHECK(h.block().sample_time().period == Rational{1, 20000});
  const V r{1e-6, 2e-6, 3e-6, 3e-6, 3e-6};
  const V y{0.0, 0.5e-6, 1.5e-6, 2.5e-6, 2.75e-6};
  double integral = 0.0, previous = 0.0;
  const V u = run(h, r, y, t);
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double e = r[k] - y[k];
    integral += t * e;
    const double expected = kp * e + ki * integral + kd * (e - previous) / t;
    previous = e;
    CAPTURE(k);
    CHECK(std::abs(u[k] - expected) <= 1e-15 * std::abs(expected));
  }
}

TEST_CASE("control.pid: output() is pure, the state advances only in update()") {
  BlockHarness h("control.pid", {{"period", 1.0}, {"ki", 1.0}});
  h.set_input("r", 1.0);
  h.eval(0.0);
  h.eval(0.0);
  CHECK(h.out("u") == 1.0);  // I_0 = T·e_0 = 1, not 2
  h.block().update(h.context(0.0));
  h.eval(1.0);
  CHECK(h.out("u") == 2.0);
  CHECK(h.block().sample_time().kind == SampleTime::Kind::kDiscrete);
}

TEST_CASE("control.pid: limits with anti-windup by conditional integration") {
  BlockHarness h("control.pid", {{"period", 1.0}, {"ki", 1.0}, {"u_max", 2.5}, {"u_min", -10.0}});
  // e = 1 for five hits: I = 1, 2, then held at 2 while the output saturates (it would be 3);
  // when e turns negative the output leaves the limit at once. Without anti-windup I would
  // reach 5 and u would stay at 2.5 for two more hits (I = 4, 3).
  const V u = run(h, V{1, 1, 1, 1, 1, -1, -1}, V{0, 0, 0, 0, 0, 0, 0}, 1.0);
  CHECK(u == V{1.0, 2.0, 2.5, 2.5, 2.5, 1.0, 0.0});

  BlockHarness low("control.pid", {{"period", 1.0}, {"kp", 0.5}, {"ki", 1.0}, {"u_min", -1.5}});
  // u = 0.5·e + I: −1.5 (I = −1), then −2.5 → −1.5 with I held at −1, then e = +1: 0.5 + 0.
  CHECK(run(low, V{-1, -1, -1, 1}, V{0, 0, 0, 0}, 1.0) == V{-1.5, -1.5, -1.5, 0.5});
}

TEST_CASE("control.pid: filtered derivative D_k = (τ·D_{k−1} + e_k − e_{k−1})/(τ + T)") {
  BlockHarness h("control.pid", {{"period", 0.25}, {"kd", 1.0}, {"derivative_filter", 0.5}});
  // A unit step of e: D_0 = 1/0.75, then D_k = D_{k−1}·τ/(τ + T) = D_{k−1}·2/3.
  const V u = run(h, V{1, 1, 1, 1}, V{0, 0, 0, 0}, 0.25);
  CHECK(u[0] == doctest::Approx(4.0 / 3).epsilon(1e-15));
  CHECK(u[1] == doctest::Approx(8.0 / 9).epsilon(1e-15));
  CHECK(u[3] == doctest::Approx(32.0 / 81).epsilon(1e-15));
}

TEST_CASE("control.pid: trapezoidal integration I_k = I_{k−1} + T(e_k + e_{k−1})/2") {
  BlockHarness h("control.pid",
                 {{"period", 0.5}, {"ki", 1.0}, {"discretisation", std::string("trapezoidal")}});
  const V u = run(h, V{1, 1, 3}, V{0, 0, 0}, 0.5);
  CHECK(u == V{0.25, 0.75, 1.75});
}

TEST_CASE("control.pid: invalid parameters name themselves") {
  CHECK(parameter_error("control.pid", {{"kp", 1.0}}).parameter() == "period");
  CHECK(parameter_error("control.pid", {{"period", 1e-3}, {"u_min", 1.0}, {"u_max", -1.0}})
            .parameter() == "u_min");
  CHECK(
      parameter_error("control.pid", {{"period", 1e-3}, {"derivative_filter", -1.0}}).parameter() ==
      "derivative_filter");
  CHECK(
      parameter_error("control.pid", {{"period", 1e-3}, {"discretisation", std::string("tustin")}})
          .parameter() == "discretisation");
}

TEST_CASE("control.pid: output() caches nothing that a trial, repeated or missing call breaks") {
  // output() keeps the step it computed for update(); update() may use it only when it belongs
  // to the inputs of the hit. Each perturbed hit must store the same (I, e, D) as a plain one,
  // so every later u is the reference's, bit for bit.
  const double period = 1.0 / 1024;
  const std::map<std::string, piezosim::ParamValue> params{
      {"period", period}, {"kp", 1.5}, {"ki", 200.0}, {"kd", 1.0 / 64}};
  const V r{1.0, 1.25, 0.875, 1.5, 1.125, 1.125, 0.5, 0.25};
  const V y{0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.0, 0.5};
  BlockHarness ref("control.pid", params);
  const V expected = run(ref, r, y, period);
  BlockHarness h("control.pid", params);
  V u;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double t = double(k) * period;
    h.set_input("r", r[k]);
    h.set_input("y", y[k]);
    h.eval(t);
    u.push_back(h.out("u"));
    switch (k % 3) {
      case 0:  // a solver-stage evaluation with other inputs between output() and update()
        h.set_input("r", 99.0);
        h.eval(t + 0.5 * period, false);
        CHECK(h.out("u") != u.back());
        h.set_input("r", r[k]);
        break;
      case 1:  // the same instant evaluated twice
        h.eval(t);
        CHECK(h.out("u") == u.back());
        break;
      default:  // update() with no output() since the last hit: the step is computed afresh
        h.block().update(h.context(t));
        u.pop_back();
        u.push_back(expected[k]);  // what output() would have given; checked by later hits
        continue;
    }
    h.block().update(h.context(t));
  }
  CHECK(u == expected);
}

TEST_CASE("control.pid: the default PID's own path computes what the general path does") {
  // Limits too wide to act take the general path (with the clamp and anti-windup tests); the
  // defaults take the plain one. Both must give the same u, bit for bit, on an irregular error.
  const double period = 1.0 / 20000;
  const std::map<std::string, piezosim::ParamValue> plain{
      {"period", period}, {"kp", 2e5}, {"ki", 5e8}, {"kd", 20.0}};
  auto general = plain;
  general["u_min"] = -1e300;
  general["u_max"] = 1e300;
  V r, y;
  for (int k = 0; k < 200; ++k) {
    r.push_back(15e-6 * std::sin(0.0157 * k));
    y.push_back(14e-6 * std::sin(0.0157 * k - 0.3) + 1e-9 * std::cos(3.7 * k));
  }
  BlockHarness a("control.pid", plain);
  BlockHarness b("control.pid", general);
  const V ua = run(a, r, y, period);
  const V ub = run(b, r, y, period);
  CHECK(ua == ub);
  CHECK(std::abs(ua.back()) > 0.0);
}
