#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "support/block_harness.hpp"
#include "support/run_scenario.hpp"

namespace {
using piezosim::MetricSink;
using piezosim::ParamValue;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
using V = std::vector<double>;

constexpr double kT = 50e-6;  // 20 kHz, the paper's dSPACE rate

// Table 3.3 as the block's wn/zeta/gain/coupling_gain.
std::map<std::string, ParamValue> table_3_3(std::map<std::string, ParamValue> more = {}) {
  std::map<std::string, ParamValue> p{
      {"period", kT}, {"wn", 2700.0}, {"zeta", 3.0}, {"gain", 1e-6}, {"coupling_gain", 0.0025}};
  for (auto& [k, v] : more) p[k] = v;
  return p;
}

struct Inputs {
  double r = 0, dr = 0, ddr = 0, y = 0, coupling = 0, active = 1;
};

void set(BlockHarness& h, const Inputs& in) {
  h.set_input("r", in.r);
  h.set_input("dr", in.dr);
  h.set_input("ddr", in.ddr);
  h.set_input("y", in.y);
  h.set_input("coupling", in.coupling);
  h.set_input("active", in.active);
}

class Metrics final : public MetricSink {
 public:
  void metric(const std::string& block, const std::string& name, double value,
              const std::string& unit) override {
    (void)block;
    (void)unit;
    values[name] = value;
  }
  std::map<std::string, double> values;
};

std::map<std::string, double> metrics_of(std::map<std::string, ParamValue> params) {
  BlockHarness h("control.robust_adaptive", std::move(params));
  Metrics m;
  h.block().report(m);
  return m.values;
}

// The law written out once more, for one hit, from Eq. (3.12), (3.22), (3.23), (3.25).
struct Hand {
  double u;
  std::array<double, 5> next;
};
Hand hand_step(const std::array<double, 5>& th, const Inputs& in, double x, double dx, double sigma,
               double epsilon, double eta1, double eta2, const V& gains) {
  const double e = in.r - x, de = in.dr - dx, s = de + sigma * e, nu = in.ddr + sigma * de;
  const double sat = std::clamp(s / epsilon, -1.0, 1.0);
  Hand h{};
  h.u = th[0] * nu + th[1] * dx + th[2] * x - th[3] * in.coupling - th[4] + eta1 * s + eta2 * sat;
  const std::array<double, 5> chi{s * nu, s * dx, s * x, -s * in.coupling, -s};
  for (int i = 0; i < 5; ++i) h.next[i] = th[i] + kT / gains[i] * chi[i];
  return h;
}
}  // namespace

TEST_CASE("control.robust_adaptive: Table 3.3 gives m, c, k, r of Eq. (3.11) as in VALUES.md") {
  BlockHarness h("control.robust_adaptive", table_3_3());
  const std::vector<double>& est = h.output("estimates");
  REQUIRE(est.size() == 5);
  // VALUES.md: m = 1/(aωn²) = 0.137174, c = 2ζ/(aωn) = 2222.22, k = 1/a = 1e6, r = b/a = 2500.
  CHECK(est[0] == doctest::Approx(0.137174).epsilon(1e-5));
  CHECK(est[1] == doctest::Approx(2222.22).epsilon(1e-5));
  CHECK(est[2] == doctest::Approx(1e6).epsilon(1e-12));
  CHECK(est[3] == doctest::Approx(2500.0).epsilon(1e-12));
  CHECK(est[4] == 0.0);
}

TEST_CASE("control.robust_adaptive: the ultimate bound (3.36) for the paper's gain sets") {
  // VALUES.md, in SI: Table 3.4 → 1.7391e-5 m; Table 4.1 chirp → 1.0404e-6 m, step → 2.6525e-6 m.
  const auto table_3_4 =
      metrics_of(table_3_3({{"sigma", 500.0}, {"epsilon", 0.01}, {"eta1", 300.0}, {"eta2", 20.0}}));
  CHECK(table_3_4.at("ultimate_bound") == doctest::Approx(1.7391e-5).epsilon(1e-4));
  const auto chirp = metrics_of(
      table_3_3({{"sigma", 5800.0}, {"epsilon", 0.007}, {"eta1", 800.0}, {"eta2", 35.0}}));
  CHECK(chirp.at("ultimate_bound") == doctest::Approx(1.0404e-6).epsilon(1e-4));
  const auto step = metrics_of(
      table_3_3({{"sigma", 1450.0}, {"epsilon", 0.01}, {"eta1", 4800.0}, {"eta2", 30.0}}));
  CHECK(step.at("ultimate_bound") == doctest::Approx(2.6525e-6).epsilon(1e-4));
  // The issue's check: the chirp gains give (η1 + η2/ε)·T/m ≈ 2.1 inside the boundary layer, past
  // the sampled s-loop's limit of 2; Table 3.4's give 0.84.
  CHECK(chirp.at("boundary_layer_gain") == doctest::Approx(5800.0 * kT / 0.137174).epsilon(1e-5));
  CHECK(chirp.at("boundary_layer_gain") > 2.0);
  CHECK(table_3_4.at("boundary_layer_gain") == doctest::Approx(0.8385).epsilon(1e-3));
  // The hard law has no boundary layer and no β.
  const auto sgn = metrics_of(table_3_3({{"switching", std::string("sgn")}}));
  CHECK(sgn.count("ultimate_bound") == 0);
  CHECK(sgn.at("boundary_layer_gain") ==
        doctest::Approx(300.0 * kT * 1e-6 * 2700.0 * 2700.0).epsilon(1e-12));
}

TEST_CASE("control.robust_adaptive: two hits against the law written out by hand") {
  const V gains{0.5, 2e-3, 5e-8, 1e-4, 2e-6};
  BlockHarness h("control.robust_adaptive",
                 {{"period", kT},
                  {"initial_estimates", V{0.14, 2200.0, 1e6, 2500.0, 1.5}},
                  {"sigma", 700.0},
                  {"epsilon", 0.02},
                  {"eta1", 250.0},
                  {"eta2", 15.0},
                  {"adaptation_gains", gains}});
  std::array<double, 5> th{0.14, 2200.0, 1e6, 2500.0, 1.5};
  const Inputs in0{2e-6, 1e-3, 3.0, 0.5e-6, 1e-6, 1.0};
  set(h, in0);
  h.hit(0.0);
  // First hit: no previous sample, ẋ = 0.
  const Hand h0 = hand_step(th, in0, 0.5e-6, 0.0, 700.0, 0.02, 250.0, 15.0, gains);
  CHECK(h.out("u") == doctest::Approx(h0.u).epsilon(1e-13));
  CHECK(h.out("s") == doctest::Approx(1e-3 + 700.0 * 1.5e-6).epsilon(1e-13));
  const Inputs in1{2.5e-6, 1.2e-3, -2.0, 0.56e-6, 1.1e-6, 1.0};
  set(h, in1);
  h.hit(kT);
  const double dx = (0.56e-6 - 0.5e-6) / kT;
  const Hand h1 = hand_step(h0.next, in1, 0.56e-6, dx, 700.0, 0.02, 250.0, 15.0, gains);
  for (int i = 0; i < 5; ++i) {
    CAPTURE(i);
    CHECK(h.output("estimates")[static_cast<std::size_t>(i)] ==
          doctest::Approx(h0.next[static_cast<std::size_t>(i)]).epsilon(1e-13));
  }
  CHECK(h.out("u") == doctest::Approx(h1.u).epsilon(1e-12));
  // Signs of Eq. (3.25) from (3.17): with s > 0 and x, ν, y_c > 0, m̂ and k̂ grow, r̂ and p̂₀ fall.
  CHECK(h0.next[0] > th[0]);
  CHECK(h0.next[2] > th[2]);
  CHECK(h0.next[3] < th[3]);
  CHECK(h0.next[4] < th[4]);
}

TEST_CASE("control.robust_adaptive: sat(s/ε) inside the boundary layer, sgn(s) for the hard law") {
  Inputs in{};
  in.r = 1e-6;  // s = σe = 500·1e-6 = 5e-4 m/s, inside ε = 0.01
  auto u_of = [&](const std::string& law) {
    BlockHarness h("control.robust_adaptive", table_3_3({{"switching", law}}));
    set(h, in);
    h.hit(0.0);
    return h.out("u");
  };
  const double s = 500.0 * 1e-6;
  // The two laws differ only in the switching term: η₂(sgn s − s/ε).
  CHECK(u_of("sgn") - u_of("sat") == doctest::Approx(20.0 * (1.0 - s / 0.01)).epsilon(1e-9));
  in.r = 1e-4;  // s = 0.05 > ε: saturated, the two agree
  CHECK(u_of("sgn") == doctest::Approx(u_of("sat")).epsilon(1e-14));
  in.r = -1e-6;
  CHECK(u_of("sat") - u_of("sgn") == doctest::Approx(20.0 * (1.0 - s / 0.01)).epsilon(1e-9));
}

TEST_CASE("control.robust_adaptive: the projection keeps every estimate in its bounds") {
  const V lower{0.1, 2000.0, 0.9e6, 2400.0, -0.5};
  const V upper{0.15, 2300.0, 1.05e6, 2600.0, 0.5};
  // Fast adaptation so that the unprojected integrals would leave the box within a few hits.
  BlockHarness h("control.robust_adaptive",
                 table_3_3({{"adaptation_gains", V{1e-6, 1e-9, 1e-16, 1e-12, 1e-5}},
                            {"lower_bounds", lower},
                            {"upper_bounds", upper}}));
  bool reached_upper_k = false, reached_lower_p0 = false;
  for (int k = 0; k < 400; ++k) {
    Inputs in{};
    in.r = 20e-6 * std::sin(2 * M_PI * 50 * k * kT);
    in.dr = 20e-6 * 2 * M_PI * 50 * std::cos(2 * M_PI * 50 * k * kT);
    in.y = 10e-6 + 0.5 * in.r;  // s mostly of one sign: the integrals run away
    in.coupling = 5e-6;
    set(h, in);
    h.hit(k * kT);
    const std::vector<double>& est = h.output("estimates");
    for (std::size_t i = 0; i < 5; ++i) {
      CAPTURE(k);
      CAPTURE(i);
      REQUIRE(est[i] >= lower[i]);
      REQUIRE(est[i] <= upper[i]);
    }
    reached_upper_k = reached_upper_k || est[2] == upper[2] || est[2] == lower[2];
    reached_lower_p0 = reached_lower_p0 || est[4] == upper[4] || est[4] == lower[4];
  }
  // The bounds were actually hit (else the test proves nothing).
  CHECK(reached_upper_k);
  CHECK(reached_lower_p0);
}

TEST_CASE("control.robust_adaptive: a rising `active` restarts from the initial estimates") {
  const V gains{1e-3, 1e-6, 1e-11, 1e-8, 1e-4};
  BlockHarness h("control.robust_adaptive", table_3_3({{"adaptation_gains", gains}}));
  const std::vector<double> initial = h.output("estimates");
  Inputs in{};
  for (int k = 0; k < 20; ++k) {  // active: the estimates move
    in.r = 3e-6 + 1e-7 * k;
    in.y = 2e-6 + 1e-7 * k;
    set(h, in);
    h.hit(k * kT);
  }
  const std::vector<double> adapted = h.output("estimates");
  CHECK(adapted[4] != initial[4]);
  in.active = 0.0;
  for (int k = 20; k < 25; ++k) {  // inactive: they hold
    set(h, in);
    h.hit(k * kT);
  }
  CHECK(h.output("estimates")[4] != initial[4]);
  // Still inactive at 25, the stage moves to 4 µm; the estimates hold.
  in.y = 4e-6;
  set(h, in);
  h.hit(25 * kT);
  const std::vector<double> held = h.output("estimates");
  // Rising edge at 26: estimates back to the initial ones, the position 4 µm is the new origin.
  in.active = 1.0;
  in.r = 5e-6;
  in.dr = 0.0;
  set(h, in);
  h.hit(26 * kT);
  CHECK(h.output("estimates") == initial);
  // x − x(t_si) = 0 and ẋ = 0 (y unchanged since hit 25): u = m̂ddr − r̂y_c − p̂₀ + η₁s + η₂sat(s/ε)
  // with e = r − y = 1 µm unchanged by the shift (Eq. 4.3), s = σe.
  const double s = 500.0 * 1e-6;
  CHECK(h.out("s") == doctest::Approx(s).epsilon(1e-12));
  CHECK(h.out("u") == doctest::Approx(300.0 * s + 20.0 * s / 0.01).epsilon(1e-9));
  // Later hits measure the position from that origin: k̂·(x − 4 µm).
  in.y = 4.5e-6;
  set(h, in);
  h.hit(27 * kT);
  CHECK(held[4] != initial[4]);
  const std::vector<double>& est = h.output("estimates");
  const double dx = 0.5e-6 / kT, e = 0.5e-6, se = -dx + 500.0 * e;
  const double expected = est[0] * (500.0 * -dx) + est[1] * dx + est[2] * 0.5e-6 - est[4] +
                          300.0 * se + 20.0 * std::clamp(se / 0.01, -1.0, 1.0);
  CHECK(h.out("u") == doctest::Approx(expected).epsilon(1e-9));
}

TEST_CASE("control.robust_adaptive: parameter errors") {
  CHECK(parameter_error("control.robust_adaptive", {{"period", kT}}).parameter() == "wn");
  CHECK(parameter_error("control.robust_adaptive",
                        table_3_3({{"initial_estimates", V{0.1, 2000.0, 1e6, 0.0, 0.0}}}))
            .parameter() == "initial_estimates");
  CHECK(parameter_error("control.robust_adaptive",
                        table_3_3({{"lower_bounds", V{0.2, 0, 0, 0, -1}},
                                   {"upper_bounds", V{1, 1e4, 1e7, 1e4, 1}}}))
            .parameter() == "lower_bounds");
  CHECK(parameter_error("control.robust_adaptive",
                        {{"period", kT},
                         {"initial_estimates", V{0.1, 2000.0, 1e6, 0.0, 2.0}},
                         {"lower_bounds", V{0, 0, 0, 0, -1}},
                         {"upper_bounds", V{1, 1e4, 1e7, 1e4, 1}}})
            .parameter() == "initial_estimates");
}

namespace {
// The sampled loop of the issue's check: a stage that matches the initial estimates exactly,
// a disturbance d (V) added to its input, the controller at 20 kHz through daq.sample_hold.
std::string bound_loop(const std::string& disturbance, const std::string& ra_model) {
  return R"([simulation]
t_end = 0.3

[[block]]
name = "ref"
type = "trajectory.sine"
amplitude = 10e-6
frequency = 10.0

[[block]]
name = "dist"
)" + disturbance +
         R"(

[[block]]
name = "zero"
type = "trajectory.constant"
value = 0.0

[[block]]
name = "one"
type = "trajectory.constant"
value = 1.0

[[block]]
name = "adc"
type = "daq.sample_hold"
period = 50e-6

[[block]]
name = "ra"
type = "control.robust_adaptive"
period = 50e-6
sigma = 500.0
epsilon = 0.01
eta1 = 300.0
eta2 = 20.0
)" + ra_model +
         R"(

[[block]]
name = "sum"
type = "math.sum"

[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 3.0
gain = 1e-6

[[block]]
name = "err"
type = "metrics.tracking_error"
period = 50e-6
t_from = 0.15

[connections]
ra.r = "ref.y"
ra.dr = "ref.dy"
ra.ddr = "ref.ddy"
ra.y = "adc.y"
ra.coupling = "zero.y"
ra.active = "one.y"
sum.u1 = "ra.u"
sum.u2 = "dist.y"
stage.u = "sum.y"
adc.u = "stage.y"
err.r = "ref.y"
err.y = "stage.y"
)";
}

double metric(const piezosim::testing::ScenarioRun& run, const std::string& block,
              const std::string& name) {
  for (const auto& m : run.result.metrics) {
    if (m.block == block && m.name == name) return m.value;
  }
  FAIL("no metric " << block << "/" << name);
  return 0.0;
}

// The stage's own (3.11) parameters, m = 1/(aωn²), c = 2ζ/(aωn), k = 1/a, as initial estimates.
const char* const kAdapting = "wn = 2700.0\nzeta = 3.0\ngain = 1e-6";
// Adaptation off: every estimate pinned by equal bounds, so only the robust terms act.
const char* const kFrozen =
    "initial_estimates = [0.13717421124828533, 2222.222222222222, 1e6, 0.0, 0.0]\n"
    "lower_bounds = [0.13717421124828533, 2222.222222222222, 1e6, 0.0, 0.0]\n"
    "upper_bounds = [0.13717421124828533, 2222.222222222222, 1e6, 0.0, 0.0]";
}  // namespace

TEST_CASE("control.robust_adaptive: a disturbance below η2 settles within β of Eq. (3.36)") {
  const double beta = 20.0 * 0.01 / (500.0 * (300.0 * 0.01 + 20.0));  // 1.7391e-5 m
  // |d| = 18 V < η₂ = 20 V, slow against the s-loop: the error rides at up to 0.9·β.
  const std::string sine = "type = \"trajectory.sine\"\namplitude = 18.0\nfrequency = 5.0";
  SUBCASE("adaptation off: only the robust terms, the bound is nearly reached") {
    const auto run = piezosim::testing::run_text(bound_loop(sine, kFrozen));
    const double max_error = metric(*run, "err", "max_abs_error");
    MESSAGE("max |e| = " << max_error << " m, β = " << beta << " m");
    CHECK(max_error < beta);
    CHECK(max_error > 0.8 * beta);  // the disturbance does reach the error: the check is sharp
    CHECK(metric(*run, "ra", "ultimate_bound") == doctest::Approx(beta).epsilon(1e-12));
  }
  SUBCASE("adaptation on (Table 3.4's gains): within the bound, and better") {
    const auto run = piezosim::testing::run_text(bound_loop(sine, kAdapting));
    const double max_error = metric(*run, "err", "max_abs_error");
    MESSAGE("max |e| = " << max_error << " m, β = " << beta << " m");
    CHECK(max_error < 0.5 * beta);
  }
}

TEST_CASE("control.robust_adaptive: p̂0 adapts to a constant disturbance above η2") {
  // d = 40 V = 2η₂ breaks the condition |p̃| ≤ η₂: with the estimates frozen the error settles
  // at twice β; the adaptation of p̂₀ (its sign from Eq. 3.17) takes it over: p̂₀ → d, e → 0.
  const double beta = 20.0 * 0.01 / (500.0 * (300.0 * 0.01 + 20.0));
  const std::string constant = "type = \"trajectory.constant\"\nvalue = 40.0";
  const auto frozen = piezosim::testing::run_text(bound_loop(constant, kFrozen));
  const double frozen_error = metric(*frozen, "err", "max_abs_error");
  // Constant d: s → d/(η₁ + η₂/ε), e → s/σ = 40/(2300·500) = 3.478e-5 m = 2β.
  CHECK(frozen_error == doctest::Approx(2.0 * beta).epsilon(0.02));
  const auto adapted = piezosim::testing::run_text(bound_loop(constant, kAdapting));
  CHECK(metric(*adapted, "err", "max_abs_error") < 0.1 * beta);
  // The last estimates the block wrote: p̂₀ has found the disturbance.
  const double p0 = adapted->block("ra").outputs()[2].data[4];
  CHECK(p0 == doctest::Approx(40.0).epsilon(0.02));
}

TEST_CASE("control.robust_adaptive: velocity_filter low-passes the backward difference") {
  // A ramp y = v·t: the plain difference is v from the second hit on; the filter of cutoff f_c
  // approaches it as v(1 − (1 − α)^k), α = 1 − exp(−2π f_c T) (ẋ_0 = 0 at the first hit).
  const double v = 1e-3, fc = 500.0, alpha = 1.0 - std::exp(-2.0 * M_PI * fc * kT);
  BlockHarness plain("control.robust_adaptive", table_3_3());
  BlockHarness filtered("control.robust_adaptive", table_3_3({{"velocity_filter", fc}}));
  for (int k = 0; k < 30; ++k) {
    Inputs in{};
    in.y = v * k * kT;
    in.r = in.y;  // e = 0: s = −ẋ
    set(plain, in);
    set(filtered, in);
    plain.hit(k * kT);
    filtered.hit(k * kT);
    CAPTURE(k);
    CHECK(-plain.out("s") == doctest::Approx(k == 0 ? 0.0 : v).epsilon(1e-9));
    CHECK(-filtered.out("s") ==
          doctest::Approx(v * (1.0 - std::pow(1.0 - alpha, k))).epsilon(1e-9));
  }
}
