// Zero crossings located by the solver's root finding, handled as events.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "framework/registry.hpp"
#include "support/run_scenario.hpp"

namespace {

using namespace piezosim;

/// A ball falling under gravity that bounces off x = 0 with restitution e.
class BouncingBall : public Block {
 public:
  static BlockDescription description() {
    return BlockDescription{"testing.bouncing_ball", "test block: a bouncing ball"}
        .param(Param::number("height", "m", "initial height").positive().required())
        .param(Param::number("g", "m/s^2", "gravity").defaults_to(9.81))
        .param(Param::number("restitution", "1", "coefficient of restitution").defaults_to(0.8))
        .output("x", 1, "m", "height");
  }
  explicit BouncingBall(const BlockArgs& a)
      : Block(a),
        h_(a.params->number("height")),
        g_(a.params->number("g")),
        e_(a.params->number("restitution")) {
    set_sample_time(SampleTime::continuous());
    declare_continuous_state(2);
    declare_zero_crossings(1, {-1});
  }
  void initialize(double* x0) override {
    x0[0] = h_;
    x0[1] = 0.0;
    impacts.clear();
  }
  void output(const Context& ctx) const override { out(0)[0] = state(ctx)[0]; }
  void derivatives(const Context& ctx, double* dx) const override {
    dx[0] = state(ctx)[1];
    dx[1] = -g_;
  }
  void zero_crossings(const Context& ctx, double* g) const override { g[0] = state(ctx)[0]; }
  void on_zero_crossing(const Context& ctx, double* x, const int* fired) override {
    if (fired[0] == 0) return;
    impacts.push_back(ctx.t);
    x[1] = -e_ * x[1];
  }
  std::vector<double> impacts;

 private:
  double h_, g_, e_;
};
PZ_REGISTER_BLOCK(BouncingBall);

std::vector<double> analytic_impacts(double h, double g, double e, int n) {
  std::vector<double> t;
  double v = std::sqrt(2 * g * h);
  double time = std::sqrt(2 * h / g);
  for (int k = 0; k < n; ++k) {
    t.push_back(time);
    v *= e;
    time += 2 * v / g;
  }
  return t;
}

}  // namespace

TEST_CASE("zero crossing: bounce times within 1e-9 s of the analytic ones") {
  for (const char* solver :
       {"method = \"rk4\"\nmax_step = 1e-3", "method = \"erk\"\nrtol = 1e-10\natol = 1e-12",
        "method = \"rk4\"\nmax_step = 1e-3"}) {
    CAPTURE(solver);
    const std::string text = std::string(R"(
[simulation]
t_end = 2.5
[solver]
)") + solver + R"(
[[block]]
name = "ball"
type = "testing.bouncing_ball"
height = 1.0
[log]
period = 1e-2
)";
    auto run = testing::run_text(text);
    CAPTURE(run->result.message);
    REQUIRE(run->result.status == RunResult::Status::kCompleted);
    const auto& ball = dynamic_cast<BouncingBall&>(run->block("ball"));
    const auto expected = analytic_impacts(1.0, 9.81, 0.8, 3);
    REQUIRE(ball.impacts.size() >= 3);
    for (int k = 0; k < 3; ++k) CHECK(std::abs(ball.impacts[k] - expected[k]) < 1e-9);
    CHECK(run->result.stats.zero_crossings == static_cast<long>(ball.impacts.size()));
  }
}
