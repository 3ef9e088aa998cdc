// ark: implicit ARKStep — accuracy on smooth and stiff problems, work on stiff problems.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "test_problems.hpp"

using namespace piezosim;
using piezosim::testing::Oscillator;

namespace {

// x' = A x with eigenvalues -1 and -1e6 and non-orthogonal eigenvectors, so that both modes
// appear in both components.
class StiffLinear : public OdeProblem {
 public:
  StiffLinear() {
    Eigen::Matrix2d v;
    v << 1.0, 1.0, 1.0, -2.0;
    a_ = v * Eigen::Vector2d(-1.0, -1e6).asDiagonal() * v.inverse();
  }
  void rhs(double, const double* x, double* dxdt, Partition) override {
    Eigen::Map<Eigen::Vector2d> out(dxdt);
    out = a_ * Eigen::Map<const Eigen::Vector2d>(x);
  }
  void roots(double, const double*, double*) override {}
  Eigen::Vector2d exact(double t, const Eigen::Vector2d& x0) const { return (a_ * t).exp() * x0; }

 private:
  Eigen::Matrix2d a_;
};

SolverSettings stiff_settings(const std::string& method) {
  SolverSettings s;
  s.method = method;
  s.rtol = 1e-8;
  s.atol = 1e-10;
  return s;
}

}  // namespace

TEST_CASE("ark: harmonic oscillator matches cos/sin") {
  Oscillator osc(2.0 * M_PI);
  auto integrator = make_integrator(testing::accurate_settings("ark"), osc, 2, 0, {});
  const double x0[] = {1.0, 0.5};
  integrator->initialize(0.0, x0);
  REQUIRE(integrator->advance(2.75, false) == AdvanceOutcome::kReachedStop);
  CHECK(testing::relative_error(integrator->state(), osc.exact(2.75, 1.0, 0.5)) < 1e-7);
}

TEST_CASE("ark: stiff linear system matches the matrix exponential") {
  StiffLinear problem;
  auto integrator = make_integrator(stiff_settings("ark"), problem, 2, 0, {});
  const Eigen::Vector2d x0(1.0, 0.0);
  integrator->initialize(0.0, x0.data());
  for (double t : {1e-6, 1e-3, 0.5, 2.0}) {
    CAPTURE(t);
    REQUIRE(integrator->advance(t, false) == AdvanceOutcome::kReachedStop);
    const Eigen::Vector2d ref = problem.exact(t, x0);
    const std::vector<double> expected{ref[0], ref[1]};
    CHECK(testing::relative_error(integrator->state(), expected) < 1e-6);
  }
  const SolverStats s = integrator->stats();
  CHECK(s.linear_setups > 0);
  CHECK(s.steps < 500);
}

TEST_CASE("ark: far fewer steps than erk on a stiff problem") {
  StiffLinear problem;
  const Eigen::Vector2d x0(1.0, 0.0);
  auto steps_to = [&](const std::string& method, double t_end) {
    auto integrator = make_integrator(stiff_settings(method), problem, 2, 0, {});
    integrator->initialize(0.0, x0.data());
    integrator->advance(t_end, false);
    return integrator->stats().steps;
  };
  const long ark = steps_to("ark", 0.02);
  const long erk = steps_to("erk", 0.02);
  // erk is held to |h λ| ≲ 3.3 with λ = -1e6: thousands of steps over 20 ms.
  CHECK(erk > 5000);
  CHECK(ark * 20 < erk);
}

TEST_CASE("ark: description") {
  Oscillator osc(1.0);
  auto integrator = make_integrator(testing::accurate_settings("ark"), osc, 2, 0, {});
  CHECK(integrator->description().find("ARKStep implicit (SUNDIALS 6.") == 0);
  CHECK(integrator->description().find("SDIRK") != std::string::npos);
}
