// The part of the erk, ark and mri integrators that does not depend on the time-stepping module:
// tstop handling, root reporting, reset and exception forwarding around *Evolve.
//
// Semantics the engine relies on (SUNDIALS 6.4.1):
//  - advance(t_stop) re-arms the stop time before every *Evolve, because ARKODE disarms it once
//    reached. On kReachedStop, time() == t_stop bitwise; the state there is ARKODE's value at
//    t_stop (its last step is shortened onto t_stop, or the dense output is evaluated there).
//  - after kRoot, time() is the located root and state() the dense-output state there; ARKODE's
//    internal time may already be past it. A following advance() may use any t_stop > time(),
//    even one the last internal step already passed (then it is served from dense output).
//  - reset(t, x) reinitialises the stepper (no step size, error or FSAL history survives) and
//    re-evaluates the zero-crossing functions at t; a function that is exactly zero there stays
//    quiet until it moves away from zero.
//  - an interval shorter than kSliverUlps ulps of t is not handed to ARKODE (a fresh start
//    refuses it as ARK_TOO_CLOSE, and MRIStep's inner stages would have zero length): it is
//    bridged by one explicit Euler step plus a silent *Reset at t_stop, with zero crossings
//    checked between its ends (such a kRoot is reported at time() == t_stop).
//  - on a SolverError or a rethrown exception, state() is ARKODE's last accepted state, time()
//    the time ARKODE reported with the failure (which can be a stage time inside the failed
//    step); reset() before advancing again.
#pragma once

#include <vector>

#include "solvers/integrator.hpp"
#include "solvers/sundials_common.hpp"

namespace piezosim::sundials {

/// The *Step functions the shared driver needs. ERKStep, ARKStep and MRIStep export each of them
/// with the same signature; the names are kept for error messages.
struct StepperApi {
  const char* evolve_name;
  int (*evolve)(void*, sunrealtype, N_Vector, sunrealtype*, int);
  const char* set_stop_time_name;
  int (*set_stop_time)(void*, sunrealtype);
  const char* reset_name;
  int (*reset)(void*, sunrealtype, N_Vector);
  const char* get_current_time_name;
  int (*get_current_time)(void*, sunrealtype*);
  const char* get_root_info_name;
  int (*get_root_info)(void*, int*);
  const char* root_init_name;
  int (*root_init)(void*, int, ARKRootFn);
  const char* set_root_direction_name;
  int (*set_root_direction)(void*, int*);
  const char* set_no_inactive_root_warn_name;
  int (*set_no_inactive_root_warn)(void*);
  const char* set_user_data_name;
  int (*set_user_data)(void*, void*);
  const char* set_err_handler_name;
  int (*set_err_handler)(void*, sundials_compat::ErrorHandlerFn, void*);
  const char* set_max_num_steps_name;
  int (*set_max_num_steps)(void*, long int);
  const char* ss_tolerances_name;
  int (*ss_tolerances)(void*, sunrealtype, sunrealtype);
  const char* get_dky_name;
  int (*get_dky)(void*, sunrealtype, int, N_Vector);
  FlagNameFn flag_name;
};

// Fills a StepperApi from a module prefix (ERKStep, ARKStep, MRIStep), so that each recorded
// call name is exactly the function called.
// clang-format off
#define PZ_STEPPER_API(P)                                            \
  ::piezosim::sundials::StepperApi {                                 \
    #P "Evolve", P##Evolve,                                          \
    #P "SetStopTime", P##SetStopTime,                                \
    #P "Reset", P##Reset,                                            \
    #P "GetCurrentTime", P##GetCurrentTime,                          \
    #P "GetRootInfo", P##GetRootInfo,                                \
    #P "RootInit", P##RootInit,                                      \
    #P "SetRootDirection", P##SetRootDirection,                      \
    #P "SetNoInactiveRootWarn", P##SetNoInactiveRootWarn,            \
    #P "SetUserData", P##SetUserData,                                \
    #P "SetErrHandlerFn", P##SetErrHandlerFn,                        \
    #P "SetMaxNumSteps", P##SetMaxNumSteps,                          \
    #P "SStolerances", P##SStolerances,                              \
    #P "GetDky", P##GetDky,                                          \
    P##GetReturnFlagName                                             \
  }
// clang-format on

class ArkodeIntegrator : public Integrator {
 public:
  /// Intervals up to this many ulps of max(|t|, |t_stop|) are bridged without ARKODE.
  static constexpr double kSliverUlps = 1024.0;

  void initialize(double t0, const double* x0) override;
  void reset(double t, const double* x) override;
  AdvanceOutcome advance(double t_stop, bool one_step) override;
  double time() const override { return t_; }
  const double* state() const override { return N_VGetArrayPointer(y_.get()); }
  int size() const override { return size_; }
  void root_info(int* fired) const override;
  bool has_dense_output() const override { return true; }
  void interpolate(double t, double* x) const override;
  SolverStats stats() const override;

 protected:
  ArkodeIntegrator(OdeProblem& problem, int size, int root_count,
                   const std::vector<int>& root_directions, const StepperApi& api);

  /// Hands over the (outer) integrator memory owned by the derived class and applies what every
  /// module shares: error capture, user data, tolerances, step budget and zero crossings.
  void attach(void* mem, const SolverSettings& settings);
  /// Configures a memory the derived class owns the same way, without taking it over (the MRI
  /// inner stepper).
  void configure_common(void* mem, const StepperApi& api, const SolverSettings& settings);

  /// steps, rhs_evals, failed_steps, linear_setups of the time-stepping module (cumulative:
  /// *Reset keeps the counters).
  virtual void module_stats(SolverStats& stats) const = 0;

  /// Throws SolverError for a failed setup call of a module.
  void check(int flag, const char* call, FlagNameFn flag_name) const {
    check_flag(flag, call, t_, errors_, flag_name);
  }

  // Creation order is declaration order: the context first, the state it templates next; the
  // derived class declares its step memories after these, so they are freed first.
  Context context_;
  Vector y_;
  ErrorSink errors_;
  CallbackData callbacks_;

 private:
  void reinit(double t, const double* x);
  AdvanceOutcome bridge(double t_stop);
  /// Throws SolverError (flag NONFINITE_STATE) if the state holds a NaN or an infinity.
  void check_finite(const char* call) const;

  StepperApi api_;
  void* driven_mem_ = nullptr;
  int size_;
  int root_count_;
  std::vector<int> root_directions_;
  std::vector<int> root_info_;
  // bridge() work space, allocated once.
  std::vector<double> slope_;
  std::vector<double> g_before_;
  std::vector<double> g_after_;
  Vector dense_;              ///< interpolate()'s output, allocated once
  bool bridged_ = false;      ///< the last advance was bridge(): interpolate linearly across it
  double bridge_from_ = 0.0;  ///< where that bridge started
  double t_ = 0.0;
  bool initialized_ = false;
  long root_events_ = 0;
  long resets_ = 0;
  long bridge_rhs_evals_ = 0;
};

}  // namespace piezosim::sundials
