// ark: ARKODE ARKStep, fully implicit (SDIRK, L-stable) with Newton iterations on a dense direct
// linear solver and a difference-quotient Jacobian — for stiff problems.
#include <limits>

#include <arkode/arkode_arkstep.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "solvers/arkode_integrator.hpp"
#include "solvers/integrator_factories.hpp"

namespace piezosim {
namespace {

class ArkIntegrator final : public sundials::ArkodeIntegrator {
 public:
  ArkIntegrator(const SolverSettings& settings, OdeProblem& problem, int size, int root_count,
                const std::vector<int>& root_directions)
      : ArkodeIntegrator(problem, size, root_count, root_directions,
                         PZ_STEPPER_API(ARKStep)),
        matrix_(SUNDenseMatrix(size, size, context_)),
        linear_solver_(matrix_ ? SUNLinSol_Dense(y_.get(), matrix_.get(), context_) : nullptr),
        mem_(ARKStepCreate(nullptr, &sundials::rhs_all, 0.0, y_.get(), context_)) {
    sundials::check_created(matrix_.get(), "SUNDenseMatrix", errors_);
    sundials::check_created(linear_solver_.get(), "SUNLinSol_Dense", errors_);
    sundials::check_created(mem_.get(), "ARKStepCreate", errors_);
    attach(mem_.get(), settings);
    // SDIRK 5(3)4 is L-stable, so components far faster than the step are damped, not amplified.
    check(ARKStepSetTableNum(mem_.get(), ARKODE_SDIRK_5_3_4, ARKODE_ERK_NONE),
          "ARKStepSetTableNum", ARKStepGetReturnFlagName);
    check(ARKStepSetMaxStep(mem_.get(), settings.max_step), "ARKStepSetMaxStep",
          ARKStepGetReturnFlagName);
    // No Jacobian function is set: ARKODE's difference quotients use the RHS.
    check(ARKStepSetLinearSolver(mem_.get(), linear_solver_.get(), matrix_.get()),
          "ARKStepSetLinearSolver", ARKStepGetLinReturnFlagName);
    // By default ARKStep keeps the Newton matrix I - γJ until γ (∝ h) changes by 20 %. With a
    // good Jacobian its convergence-rate estimate then accepts the first Newton iterate, whose
    // error (∝ the change of γ) the embedded error estimate cannot see: a last step shortened
    // onto t_stop by 8 % put a 1e-5 error into x' = -x at rtol = 1e-8. Rebuilding the matrix on
    // any change of γ reuses the stored Jacobian (no RHS calls), costing one small LU.
    check(ARKStepSetDeltaGammaMax(mem_.get(), std::numeric_limits<double>::min()),
          "ARKStepSetDeltaGammaMax", ARKStepGetReturnFlagName);
    description_ = std::string("ARKStep implicit (SUNDIALS ") + sundials_compat::kVersion +
                   "), SDIRK 4(3) [ARKODE_SDIRK_5_3_4], Newton + dense LU, difference-quotient "
                   "Jacobian, rtol=" +
                   sundials::format_number(settings.rtol) +
                   ", atol=" + sundials::format_number(settings.atol);
    if (settings.max_step > 0.0) {
      description_ += ", max_step=" + sundials::format_number(settings.max_step);
    }
  }

  std::string description() const override { return description_; }

 private:
  void module_stats(SolverStats& s) const override {
    void* mem = mem_.get();
    const auto name = ARKStepGetReturnFlagName;
    long steps = 0, fe = 0, fi = 0, fe_jac = 0, test_fails = 0, solve_fails = 0, setups = 0;
    check(ARKStepGetNumSteps(mem, &steps), "ARKStepGetNumSteps", name);
    check(ARKStepGetNumRhsEvals(mem, &fe, &fi), "ARKStepGetNumRhsEvals", name);
    check(ARKStepGetNumLinRhsEvals(mem, &fe_jac), "ARKStepGetNumLinRhsEvals",
          ARKStepGetLinReturnFlagName);
    check(ARKStepGetNumErrTestFails(mem, &test_fails), "ARKStepGetNumErrTestFails", name);
    check(ARKStepGetNumStepSolveFails(mem, &solve_fails), "ARKStepGetNumStepSolveFails", name);
    check(ARKStepGetNumLinSolvSetups(mem, &setups), "ARKStepGetNumLinSolvSetups", name);
    s.steps = steps;
    s.rhs_evals = fe + fi + fe_jac;
    s.failed_steps = test_fails + solve_fails;
    s.linear_setups = setups;
  }

  // The linear solver and its matrix are declared (created) first so that the step memory, which
  // refers to both, is freed before them.
  sundials::Matrix matrix_;
  sundials::LinearSolver linear_solver_;
  sundials::StepMemory<ARKStepFree> mem_;
  std::string description_;
};

}  // namespace

std::unique_ptr<Integrator> make_ark_integrator(const SolverSettings& settings,
                                                OdeProblem& problem, int size, int root_count,
                                                const std::vector<int>& root_directions) {
  return std::make_unique<ArkIntegrator>(settings, problem, size, root_count, root_directions);
}

}  // namespace piezosim
