// framework/tune/optimizer: the NLopt layer finds closed-form optima (unconstrained, constrained,
// maximised), survives failed points, refuses what a method cannot do, and its parallel
// multi-start is the same as the serial one.
#include "framework/tune/optimizer.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/error.hpp"

namespace {

using piezosim::Evaluation;
using piezosim::OptimizerOptions;
using piezosim::OptimizerProblem;
using piezosim::OptimizerResult;

/// f = (x − 1)² + 10·(y + 2)² on [−5, 5]²: minimum 0 at (1, −2).
OptimizerProblem bowl() {
  OptimizerProblem p;
  p.names = {"x", "y"};
  p.lower = {-5.0, -5.0};
  p.upper = {5.0, 5.0};
  p.start = {4.0, 4.0};
  p.evaluate = [](const std::vector<double>& x, int) {
    Evaluation e;
    e.objective = (x[0] - 1.0) * (x[0] - 1.0) + 10.0 * (x[1] + 2.0) * (x[1] + 2.0);
    return e;
  };
  return p;
}

/// A 1-D function with many local minima: f = x² + 10·(1 − cos 2πx) on [−5.12, 5.12]
/// (Rastrigin), global minimum 0 at x = 0, a local one near every integer.
OptimizerProblem rastrigin() {
  OptimizerProblem p;
  p.names = {"x"};
  p.lower = {-5.12};
  p.upper = {5.12};
  p.start = {3.9};  // in the basin of the local minimum near 3.98
  p.evaluate = [](const std::vector<double>& x, int) {
    Evaluation e;
    e.objective = x[0] * x[0] + 10.0 * (1.0 - std::cos(2.0 * M_PI * x[0]));
    return e;
  };
  return p;
}

TEST_CASE("optimizer: 'local' reaches the minimum of a quadratic bowl") {
  OptimizerOptions o;
  o.max_evals = 400;
  o.xtol_rel = 1e-8;
  const OptimizerResult r = piezosim::optimize(bowl(), o);
  REQUIRE(r.found);
  CHECK(r.feasible);
  CHECK(r.best_x[0] == doctest::Approx(1.0).epsilon(1e-4));
  CHECK(r.best_x[1] == doctest::Approx(-2.0).epsilon(1e-4));
  CHECK(r.best_objective < 1e-7);
  CHECK(r.evaluations <= 400);
  CHECK(r.history.size() == static_cast<std::size_t>(r.evaluations));
  REQUIRE(r.starts.size() == 1);
  CHECK(r.starts[0].algorithm == "LN_SBPLX");
  // The first evaluation is the start point.
  CHECK(r.history.front().x == std::vector<double>{4.0, 4.0});
}

TEST_CASE("optimizer: BOBYQA by name, and the start is clipped into the box") {
  OptimizerProblem p = bowl();
  p.start = {100.0, -100.0};
  OptimizerOptions o;
  o.method = "LN_BOBYQA";
  o.max_evals = 300;
  o.xtol_rel = 1e-8;
  const OptimizerResult r = piezosim::optimize(p, o);
  CHECK(r.history.front().x == std::vector<double>{5.0, -5.0});
  CHECK(r.best_x[0] == doctest::Approx(1.0).epsilon(1e-5));
  CHECK(r.best_x[1] == doctest::Approx(-2.0).epsilon(1e-5));
}

TEST_CASE("optimizer: a constrained minimum (COBYLA) lies on the constraint") {
  // min x + y subject to x² + y² ≤ 1: at (−1/√2, −1/√2), f = −√2.
  OptimizerProblem p;
  p.names = {"x", "y"};
  p.lower = {-2.0, -2.0};
  p.upper = {2.0, 2.0};
  p.start = {0.5, 0.0};
  p.constraint_names = {"circle"};
  p.evaluate = [](const std::vector<double>& x, int) {
    Evaluation e;
    e.objective = x[0] + x[1];
    e.constraints = {x[0] * x[0] + x[1] * x[1] - 1.0};
    return e;
  };
  OptimizerOptions o;
  o.max_evals = 500;
  o.xtol_rel = 1e-7;
  o.constraint_tolerance = 1e-9;
  const OptimizerResult r = piezosim::optimize(p, o);
  REQUIRE(r.feasible);
  CHECK(r.starts[0].algorithm == "LN_COBYLA");
  CHECK(r.best_objective == doctest::Approx(-std::sqrt(2.0)).epsilon(1e-5));
  CHECK(r.best_constraints[0] <= 1e-9);
  // Every recorded point that is called feasible satisfies the constraint.
  for (const auto& h : r.history) {
    if (h.feasible) CHECK(h.constraints[0] <= 1e-9);
  }
}

TEST_CASE("optimizer: maximize") {
  // max 1 − (x − 0.3)² on [0, 1]: 1 at 0.3.
  OptimizerProblem p;
  p.names = {"x"};
  p.lower = {0.0};
  p.upper = {1.0};
  p.start = {0.9};
  p.maximize = true;
  p.evaluate = [](const std::vector<double>& x, int) {
    Evaluation e;
    e.objective = 1.0 - (x[0] - 0.3) * (x[0] - 0.3);
    return e;
  };
  OptimizerOptions o;
  o.xtol_rel = 1e-8;
  const OptimizerResult r = piezosim::optimize(p, o);
  CHECK(r.best_objective == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(r.best_x[0] == doctest::Approx(0.3).epsilon(1e-4));
}

TEST_CASE("optimizer: failed points are +inf in the history and never stop the search") {
  // f = (x − 0.8)² but every point x > 0.6 fails (throws, or is NaN): the best feasible point
  // is the edge of the region that works, x → 0.6.
  for (const std::string method : {"local", "LN_BOBYQA", "LN_COBYLA", "LN_NELDERMEAD"}) {
    CAPTURE(method);
    for (const bool throws : {true, false}) {
      OptimizerProblem p;
      p.names = {"x"};
      p.lower = {0.0};
      p.upper = {1.0};
      p.start = {0.1};
      p.evaluate = [throws](const std::vector<double>& x, int) {
        if (x[0] > 0.6) {
          if (throws) throw std::runtime_error("diverged");
          Evaluation e;
          e.objective = std::nan("");
          return e;
        }
        Evaluation e;
        e.objective = (x[0] - 0.8) * (x[0] - 0.8);
        return e;
      };
      OptimizerOptions o;
      o.method = method;
      o.max_evals = 200;
      o.xtol_rel = 1e-6;
      OptimizerResult r;
      REQUIRE_NOTHROW(r = piezosim::optimize(p, o));
      REQUIRE(r.found);
      CHECK(r.best_x[0] <= 0.6);
      CHECK(r.best_x[0] == doctest::Approx(0.6).epsilon(1e-2));
      bool saw_failure = false;
      for (const auto& h : r.history) {
        if (h.x[0] > 0.6) {
          saw_failure = true;
          CHECK(std::isinf(h.objective));
          CHECK_FALSE(h.feasible);
          CHECK(h.status.rfind("failed", 0) == 0);
        }
      }
      CHECK(saw_failure);
    }
  }
}

TEST_CASE("optimizer: constraints are refused by a method that cannot take them") {
  OptimizerProblem p = bowl();
  p.constraint_names = {"c"};
  OptimizerOptions o;
  o.method = "LN_SBPLX";
  try {
    (void)piezosim::optimize(p, o);
    FAIL("no error");
  } catch (const piezosim::UserError& e) {
    CHECK(std::string(e.message()).find("does not take constraints") != std::string::npos);
    CHECK(e.hint().find("LN_COBYLA") != std::string::npos);
    CHECK(e.hint().find("GN_ISRES") != std::string::npos);
  }
  o.method = "GN_ISRES";  // takes them
  CHECK_NOTHROW(piezosim::check_problem(p, o));
}

TEST_CASE("optimizer: unknown, gradient and malformed requests are user errors") {
  OptimizerOptions o;
  o.method = "LN_NOSUCH";
  CHECK_THROWS_AS(piezosim::check_problem(bowl(), o), piezosim::UserError);
  o.method = "LD_LBFGS";
  CHECK_THROWS_AS(piezosim::check_problem(bowl(), o), piezosim::UserError);
  o.method = "local";
  o.max_evals = 0;
  CHECK_THROWS_AS(piezosim::check_problem(bowl(), o), piezosim::UserError);
  o.max_evals = 10;
  OptimizerProblem p = bowl();
  p.upper[1] = p.lower[1];
  CHECK_THROWS_AS(piezosim::check_problem(p, o), piezosim::UserError);
}

TEST_CASE("optimizer: 'global' escapes the local minimum that 'local' stays in") {
  OptimizerOptions o;
  o.max_evals = 300;
  o.xtol_rel = 1e-8;
  const OptimizerResult local = piezosim::optimize(rastrigin(), o);
  CHECK(std::abs(local.best_x[0]) > 0.5);  // stuck near 3.98
  o.method = "global";
  const OptimizerResult global = piezosim::optimize(rastrigin(), o);
  CHECK(global.starts[0].algorithm == "GN_CRS2_LM + LN_SBPLX");
  CHECK(std::abs(global.best_x[0]) < 1e-3);
  CHECK(global.best_objective < 1e-4);
  CHECK(global.evaluations <= 300);
}

TEST_CASE("optimizer: parallel multi-start gives the serial result, each worker its own") {
  OptimizerProblem p = rastrigin();
  std::atomic<int> bad_worker{0};
  const auto inner = p.evaluate;
  p.evaluate = [&](const std::vector<double>& x, int worker) {
    if (worker < 0 || worker > 1) ++bad_worker;
    return inner(x, worker);
  };
  OptimizerOptions o;
  o.max_evals = 60;
  o.starts = 6;
  o.threads = 1;
  const OptimizerResult serial = piezosim::optimize(p, o);
  o.threads = 2;
  const OptimizerResult parallel = piezosim::optimize(p, o);
  CHECK(bad_worker == 0);
  REQUIRE(serial.starts.size() == 6);
  REQUIRE(parallel.starts.size() == 6);
  CHECK(serial.best_x == parallel.best_x);
  CHECK(serial.best_objective == parallel.best_objective);
  CHECK(serial.evaluations == parallel.evaluations);
  for (int k = 0; k < 6; ++k) {
    CHECK(serial.starts[k].evaluations == parallel.starts[k].evaluations);
    CHECK(serial.starts[k].evaluations <= 60);
  }
  // Start 0 is the problem's start; the others are distinct points of the box.
  CHECK(piezosim::start_point(p, 0, o.seed) == std::vector<double>{3.9});
  const auto s1 = piezosim::start_point(p, 1, o.seed);
  const auto s2 = piezosim::start_point(p, 2, o.seed);
  CHECK(s1 != s2);
  CHECK(s1[0] >= -5.12);
  CHECK(s1[0] <= 5.12);
  // Multi-start is no worse than its first start alone.
  o.starts = 1;
  o.threads = 1;
  const OptimizerResult one = piezosim::optimize(p, o);
  CHECK(serial.best_objective <= one.best_objective);
}

TEST_CASE("optimizer: an interrupt stops every instance with the best point so far") {
  OptimizerProblem p = bowl();
  std::atomic<bool> stop{false};
  OptimizerOptions o;
  o.max_evals = 1000;
  o.xtol_rel = 0.0;
  o.interrupt = &stop;
  int seen = 0;
  o.on_evaluation = [&](const piezosim::OptimizerRecord&) {
    if (++seen == 12) stop = true;
  };
  const OptimizerResult r = piezosim::optimize(p, o);
  CHECK(r.interrupted);
  CHECK(r.evaluations == 12);
  CHECK(r.found);
  CHECK(r.return_code == "FORCED_STOP");
  double best = r.history.front().objective;
  for (const auto& h : r.history) best = std::min(best, h.objective);
  CHECK(r.best_objective == best);
}

}  // namespace

namespace {

TEST_CASE("optimizer: scales make a tiny objective and a large constraint weigh alike") {
  // min 1e-8·(x + y) subject to 1e3·(x² + y² − 1) ≤ 0: the circle problem in other units.
  piezosim::OptimizerProblem p;
  p.names = {"x", "y"};
  p.lower = {-2.0, -2.0};
  p.upper = {2.0, 2.0};
  p.start = {0.5, 0.0};
  p.constraint_names = {"circle"};
  p.objective_scale = 1e-8;
  p.constraint_scales = {1e3};
  p.evaluate = [](const std::vector<double>& x, int) {
    piezosim::Evaluation e;
    e.objective = 1e-8 * (x[0] + x[1]);
    e.constraints = {1e3 * (x[0] * x[0] + x[1] * x[1] - 1.0)};
    return e;
  };
  piezosim::OptimizerOptions o;
  o.max_evals = 500;
  o.xtol_rel = 1e-7;
  o.constraint_tolerance = 1e-6;
  const piezosim::OptimizerResult r = piezosim::optimize(p, o);
  REQUIRE(r.feasible);
  // The history keeps the values as evaluate() gave them, not the scaled ones.
  CHECK(r.best_objective == doctest::Approx(-1e-8 * std::sqrt(2.0)).epsilon(1e-5));
  p.constraint_scales = {0.0};
  CHECK_THROWS_AS(piezosim::check_problem(p, o), piezosim::UserError);
}

}  // namespace
