// mri: ARKODE MRIStep. The slow partition takes fixed steps of settings.max_step with the
// explicit MRI-GARK-ERK45a coupling; the fast partition is integrated inside each slow stage by an
// explicit ARKStep, adaptive with rtol/atol or with the fixed step settings.fast_step.
#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_mristep.h>

#include "solvers/arkode_integrator.hpp"
#include "solvers/integrator_factories.hpp"

namespace piezosim {
namespace {

/// Owns the MRIStepInnerStepper wrapping the fast ARKStep memory.
class InnerStepper {
 public:
  explicit InnerStepper(void* arkstep_mem)
      : flag_(ARKStepCreateMRIStepInnerStepper(arkstep_mem, &stepper_)) {}
  ~InnerStepper() {
    if (stepper_ != nullptr) MRIStepInnerStepper_Free(&stepper_);
  }
  InnerStepper(const InnerStepper&) = delete;
  InnerStepper& operator=(const InnerStepper&) = delete;
  MRIStepInnerStepper get() const { return stepper_; }
  int creation_flag() const { return flag_; }

 private:
  MRIStepInnerStepper stepper_ = nullptr;
  int flag_;
};

struct CouplingDeleter {
  void operator()(MRIStepCoupling c) const noexcept { MRIStepCoupling_Free(c); }
};

std::vector<unsigned char> to_mask(const std::vector<bool>& fast_mask) {
  return {fast_mask.begin(), fast_mask.end()};
}

class MriIntegrator final : public sundials::ArkodeIntegrator {
 public:
  MriIntegrator(const SolverSettings& settings, OdeProblem& problem, int size, int root_count,
                const std::vector<int>& root_directions)
      : ArkodeIntegrator(problem, size, root_count, root_directions, PZ_STEPPER_API(MRIStep)),
        fast_mask_(to_mask(settings.fast_mask)),
        inner_mem_(ARKStepCreate(&sundials::rhs_fast, nullptr, 0.0, y_.get(), context_)),
        inner_stepper_(inner_mem_.get()),
        mem_(inner_stepper_.get() != nullptr
                 ? MRIStepCreate(&sundials::rhs_slow, nullptr, 0.0, y_.get(), inner_stepper_.get(),
                                 context_)
                 : nullptr) {
    if (!fast_mask_.empty()) callbacks_.fast_mask = fast_mask_.data();
    sundials::check_created(inner_mem_.get(), "ARKStepCreate", errors_);
    check(inner_stepper_.creation_flag(), "ARKStepCreateMRIStepInnerStepper",
          ARKStepGetReturnFlagName);
    sundials::check_created(mem_.get(), "MRIStepCreate", errors_);

    void* inner = inner_mem_.get();
    configure_common(inner, PZ_STEPPER_API(ARKStep), settings);
    check(ARKStepSetTableNum(inner, ARKODE_DIRK_NONE, ARKODE_ZONNEVELD_5_3_4), "ARKStepSetTableNum",
          ARKStepGetReturnFlagName);
    if (settings.fast_step > 0.0) {
      check(ARKStepSetFixedStep(inner, settings.fast_step), "ARKStepSetFixedStep",
            ARKStepGetReturnFlagName);
    }

    attach(mem_.get(), settings);
    // MRIStep 6.x has no adaptive slow step: max_step is the slow step (validated to be > 0).
    check(MRIStepSetFixedStep(mem_.get(), settings.max_step), "MRIStepSetFixedStep",
          MRIStepGetReturnFlagName);
    const std::unique_ptr<MRIStepCouplingMem, CouplingDeleter> coupling(
        MRIStepCoupling_LoadTable(ARKODE_MRI_GARK_ERK45a));
    sundials::check_created(coupling.get(), "MRIStepCoupling_LoadTable", errors_);
    // MRIStep keeps its own copy of the coupling table.
    check(MRIStepSetCoupling(mem_.get(), coupling.get()), "MRIStepSetCoupling",
          MRIStepGetReturnFlagName);

    description_ = std::string("MRIStep (SUNDIALS ") + sundials_compat::kVersion +
                   "), MRI-GARK-ERK45a, slow step " + sundials::format_number(settings.max_step) +
                   " s; fast: ARKStep ERK 4(3) [ARKODE_ZONNEVELD_5_3_4], ";
    if (settings.fast_step > 0.0) {
      description_ += "fixed step " + sundials::format_number(settings.fast_step) + " s";
    } else {
      description_ += sundials::tolerances_text(settings, false);
    }
  }

  std::string description() const override { return description_; }

 private:
  void module_stats(SolverStats& s) const override {
    const auto mri_name = MRIStepGetReturnFlagName;
    const auto ark_name = ARKStepGetReturnFlagName;
    long steps = 0, slow_e = 0, slow_i = 0, fast_e = 0, fast_i = 0, fast_fails = 0;
    check(MRIStepGetNumSteps(mem_.get(), &steps), "MRIStepGetNumSteps", mri_name);
    check(MRIStepGetNumRhsEvals(mem_.get(), &slow_e, &slow_i), "MRIStepGetNumRhsEvals", mri_name);
    check(ARKStepGetNumRhsEvals(inner_mem_.get(), &fast_e, &fast_i), "ARKStepGetNumRhsEvals",
          ark_name);
    check(ARKStepGetNumErrTestFails(inner_mem_.get(), &fast_fails), "ARKStepGetNumErrTestFails",
          ark_name);
    s.steps = steps;
    s.rhs_evals = slow_e + slow_i + fast_e + fast_i;
    s.failed_steps = fast_fails;  // fixed slow steps are never rejected
  }

  std::vector<unsigned char> fast_mask_;
  // Creation order = declaration order: the fast ARKStep, its inner-stepper wrapper, then the
  // MRIStep memory that uses the wrapper (freed first).
  sundials::StepMemory<ARKStepFree> inner_mem_;
  InnerStepper inner_stepper_;
  sundials::StepMemory<MRIStepFree> mem_;
  std::string description_;
};

}  // namespace

std::unique_ptr<Integrator> make_mri_integrator(const SolverSettings& settings, OdeProblem& problem,
                                                int size, int root_count,
                                                const std::vector<int>& root_directions) {
  return std::make_unique<MriIntegrator>(settings, problem, size, root_count, root_directions);
}

}  // namespace piezosim
