// erk: ARKODE ERKStep with the Dormand–Prince 5(4) pair, adaptive steps.
#include <arkode/arkode_erkstep.h>

#include "solvers/arkode_integrator.hpp"
#include "solvers/integrator_factories.hpp"

namespace piezosim {
namespace {

class ErkIntegrator final : public sundials::ArkodeIntegrator {
 public:
  ErkIntegrator(const SolverSettings& settings, OdeProblem& problem, int size, int root_count,
                const std::vector<int>& root_directions)
      : ArkodeIntegrator(problem, size, root_count, root_directions, PZ_STEPPER_API(ERKStep)),
        mem_(ERKStepCreate(&sundials::rhs_all, 0.0, y_.get(), context_)) {
    sundials::check_created(mem_.get(), "ERKStepCreate", errors_);
    attach(mem_.get(), settings);
    // Named explicitly: ERKStep's default 5th-order table is not guaranteed across versions.
    check(ERKStepSetTableNum(mem_.get(), ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum",
          ERKStepGetReturnFlagName);
    check(ERKStepSetInterpolantDegree(mem_.get(), 3), "ERKStepSetInterpolantDegree",
          ERKStepGetReturnFlagName);
    // 0 = unlimited, which is also how ERKStep reads a non-positive hmax.
    check(ERKStepSetMaxStep(mem_.get(), settings.max_step), "ERKStepSetMaxStep",
          ERKStepGetReturnFlagName);
    description_ = std::string("ERKStep (SUNDIALS ") + sundials_compat::kVersion +
                   "), Dormand-Prince 5(4) [ARKODE_DORMAND_PRINCE_7_4_5], " +
                   sundials::tolerances_text(settings, true);
  }

  std::string description() const override { return description_; }

 private:
  void module_stats(SolverStats& s) const override {
    long steps = 0, evals = 0, test_fails = 0;
    check(ERKStepGetNumSteps(mem_.get(), &steps), "ERKStepGetNumSteps", ERKStepGetReturnFlagName);
    check(ERKStepGetNumRhsEvals(mem_.get(), &evals), "ERKStepGetNumRhsEvals",
          ERKStepGetReturnFlagName);
    check(ERKStepGetNumErrTestFails(mem_.get(), &test_fails), "ERKStepGetNumErrTestFails",
          ERKStepGetReturnFlagName);
    s.steps = steps;
    s.rhs_evals = evals;
    s.failed_steps = test_fails;
  }

  sundials::StepMemory<ERKStepFree> mem_;
  std::string description_;
};

}  // namespace

std::unique_ptr<Integrator> make_erk_integrator(const SolverSettings& settings, OdeProblem& problem,
                                                int size, int root_count,
                                                const std::vector<int>& root_directions) {
  return std::make_unique<ErkIntegrator>(settings, problem, size, root_count, root_directions);
}

}  // namespace piezosim
