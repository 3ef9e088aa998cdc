// ark: ARKODE ARKStep, fully implicit (SDIRK, L-stable) with Newton iterations on a dense direct
// linear solver and a difference-quotient Jacobian — for stiff problems.
#include <arkode/arkode_arkstep.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "solvers/arkode_integrator.hpp"
#include "solvers/integrator_factories.hpp"

namespace piezosim {
namespace {

class ArkIntegrator final : public sundials::ArkodeIntegrator {
 public:
  ArkIntegrator(const SolverSettings& settings, OdeProblem& problem, int size, int root_count,
                const std::vector<int>& root_directions)
      : ArkodeIntegrator(problem, size, root_count, root_directions, PZ_STEPPER_API(ARKStep)),
        matrix_(SUNDenseMatrix(size, size, context_)),
        linear_solver_(matrix_ ? SUNLinSol_Dense(y_.get(), matrix_.get(), context_) : nullptr),
        mem_(ARKStepCreate(nullptr, &sundials::rhs_all, 0.0, y_.get(), context_)) {
    sundials::check_created(matrix_.get(), "SUNDenseMatrix", errors_);
    sundials::check_created(linear_solver_.get(), "SUNLinSol_Dense", errors_);
    sundials::check_created(mem_.get(), "ARKStepCreate", errors_);
    attach(mem_.get(), settings);
    // SDIRK 5(3)4 is L-stable, so components far faster than the step are damped, not amplified.
    check(ARKStepSetTableNum(mem_.get(), ARKODE_SDIRK_5_3_4, ARKODE_ERK_NONE), "ARKStepSetTableNum",
          ARKStepGetReturnFlagName);
    check(ARKStepSetMaxStep(mem_.get(), settings.max_step), "ARKStepSetMaxStep",
          ARKStepGetReturnFlagName);
    check(ARKStepSetLinearSolver(mem_.get(), linear_solver_.get(), matrix_.get()),
          "ARKStepSetLinearSolver", ARKStepGetLinReturnFlagName);
    // ARKODE's built-in dense difference quotients allocate three vector headers per Jacobian
    // evaluation, and the 20 kHz loop needs one after every reset; this one uses the work
    // vectors ARKODE lends to the callback.
    callbacks_.owner = this;
    check(ARKStepSetJacFn(mem_.get(), &ArkIntegrator::jacobian), "ARKStepSetJacFn",
          ARKStepGetLinReturnFlagName);
    // By default ARKStep keeps the Newton matrix I - γJ until γ (∝ h) changes by 20 %. With a
    // good Jacobian its convergence-rate estimate then accepts the first Newton iterate, whose
    // error (∝ the change of γ) the embedded error estimate cannot see: a last step shortened
    // onto t_stop by 8 % put a 1e-5 error into x' = -x at rtol = 1e-8. Rebuilding the matrix on
    // any change of γ reuses the stored Jacobian (no RHS calls), costing one small LU.
    check(ARKStepSetDeltaGammaMax(mem_.get(), std::numeric_limits<double>::min()),
          "ARKStepSetDeltaGammaMax", ARKStepGetReturnFlagName);
    description_ = std::string("ARKStep implicit (SUNDIALS ") + sundials_compat::kVersion +
                   "), SDIRK 4(3) [ARKODE_SDIRK_5_3_4], Newton + dense LU, difference-quotient "
                   "Jacobian, " +
                   sundials::tolerances_text(settings, true);
  }

  std::string description() const override { return description_; }

 private:
  /// Dense forward-difference Jacobian, with the increments of ARKODE's arkLsDenseDQJac:
  /// σ_j = max(√ε |y_j|, σ_min / w_j), σ_min = 1000 |h| ε n ‖f‖_w (1 if f = 0), w = error weights.
  static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jac, void* user_data,
                      N_Vector tmp1, N_Vector tmp2, N_Vector tmp3) noexcept {
    auto& data = *static_cast<sundials::CallbackData*>(user_data);
    auto& self = *static_cast<ArkIntegrator*>(data.owner);
    if (data.pending) return -1;
    try {
      N_Vector weights = tmp3;
      if (ARKStepGetErrWeights(self.mem_.get(), weights) != ARK_SUCCESS) return -1;
      sunrealtype h = 0.0;
      if (ARKStepGetCurrentStep(self.mem_.get(), &h) != ARK_SUCCESS) return -1;
      const int n = self.size();
      const double eps = std::numeric_limits<double>::epsilon();
      const double f_norm = N_VWrmsNorm(fy, weights);
      const double min_inc = f_norm != 0.0 ? 1000.0 * std::abs(h) * eps * n * f_norm : 1.0;
      const double sqrt_eps = std::sqrt(eps);

      N_VScale(1.0, y, tmp1);
      double* y_perturbed = N_VGetArrayPointer(tmp1);
      const double* y0 = N_VGetArrayPointer(y);
      const double* w = N_VGetArrayPointer(weights);
      const double* f0 = N_VGetArrayPointer(fy);
      double* f1 = N_VGetArrayPointer(tmp2);
      for (int j = 0; j < n; ++j) {
        const double inc = std::max(sqrt_eps * std::abs(y0[j]), min_inc / w[j]);
        y_perturbed[j] = y0[j] + inc;
        data.problem->rhs(t, y_perturbed, f1, Partition::kAll);
        ++self.jacobian_rhs_evals_;
        y_perturbed[j] = y0[j];
        // The exact increment after rounding, so that the quotient is consistent.
        const double step = (y0[j] + inc) - y0[j];
        double* column = SUNDenseMatrix_Column(jac, j);
        for (int i = 0; i < n; ++i) column[i] = (f1[i] - f0[i]) / step;
      }
      return 0;
    } catch (...) {
      data.pending = std::current_exception();
      return -1;
    }
  }

  void module_stats(SolverStats& s) const override {
    void* mem = mem_.get();
    const auto name = ARKStepGetReturnFlagName;
    long steps = 0, fe = 0, fi = 0, test_fails = 0, solve_fails = 0, setups = 0;
    check(ARKStepGetNumSteps(mem, &steps), "ARKStepGetNumSteps", name);
    check(ARKStepGetNumRhsEvals(mem, &fe, &fi), "ARKStepGetNumRhsEvals", name);
    check(ARKStepGetNumErrTestFails(mem, &test_fails), "ARKStepGetNumErrTestFails", name);
    check(ARKStepGetNumStepSolveFails(mem, &solve_fails), "ARKStepGetNumStepSolveFails", name);
    check(ARKStepGetNumLinSolvSetups(mem, &setups), "ARKStepGetNumLinSolvSetups", name);
    s.steps = steps;
    s.rhs_evals = fe + fi + jacobian_rhs_evals_;
    s.failed_steps = test_fails + solve_fails;
    s.linear_setups = setups;
  }

  // The linear solver and its matrix are declared (created) first so that the step memory, which
  // refers to both, is freed before them.
  sundials::Matrix matrix_;
  sundials::LinearSolver linear_solver_;
  sundials::StepMemory<ARKStepFree> mem_;
  std::string description_;
  long jacobian_rhs_evals_ = 0;
};

}  // namespace

std::unique_ptr<Integrator> make_ark_integrator(const SolverSettings& settings, OdeProblem& problem,
                                                int size, int root_count,
                                                const std::vector<int>& root_directions) {
  return std::make_unique<ArkIntegrator>(settings, problem, size, root_count, root_directions);
}

}  // namespace piezosim
