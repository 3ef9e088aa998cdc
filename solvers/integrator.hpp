// One interface over the continuous solvers: ARKODE ERKStep (erk), ARKStep implicit (ark),
// MRIStep (mri) and a hand-written fixed-step RK4 (rk4).
//
// The engine owns the state vector semantics; an Integrator owns a copy of the state it
// advances. The engine drives it event to event: `advance(t_stop)` never steps past t_stop
// (ARKODE tstop, re-armed before every call since SUNDIALS 6.4 disarms it once reached), and
// `reset()` is called after every discontinuity so no stale FSAL stage or error history
// crosses a jump of the inputs.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "framework/error.hpp"

namespace piezosim {

/// Which derivatives an RHS call must produce (MRI splits the state into slow and fast parts).
enum class Partition { kAll, kSlow, kFast };

/// The ODE the engine hands to a solver. Implementations may throw; the integrator catches the
/// exception inside the C callback, returns a failure to SUNDIALS and rethrows it afterwards.
class OdeProblem {
 public:
  virtual ~OdeProblem() = default;
  /// dx/dt at (t, x). With kSlow/kFast, the entries of the other partition must be zero.
  virtual void rhs(double t, const double* x, double* dxdt, Partition part) = 0;
  /// Zero-crossing functions g(t, x), `root_count` values.
  virtual void roots(double t, const double* x, double* g) = 0;
};

struct SolverSettings {
  std::string method = "erk";  ///< erk | ark | mri | rk4
  double rtol = 1e-6;
  double atol = 1e-9;
  double max_step = 0.0;        ///< 0 = unlimited (adaptive); the fixed step h for rk4 (required)
  double fast_step = 0.0;       ///< mri: fixed fast step; 0 = adaptive inner ERK
  std::vector<bool> fast_mask;  ///< mri: which state entries belong to the fast partition
  long max_internal_steps = 1000000;  ///< per advance() call
  bool exact_linear = true;           ///< engine: advance linear blocks with held inputs exactly
  bool dense_output = true;  ///< engine: log between events from the interpolant, not stops
};

struct SolverStats {
  long steps = 0;          ///< accepted internal steps
  long rhs_evals = 0;      ///< right-hand-side evaluations (all partitions)
  long failed_steps = 0;   ///< error-test and convergence failures
  long root_events = 0;    ///< zero crossings located
  long resets = 0;         ///< reinitialisations at discontinuities
  long linear_setups = 0;  ///< ark: Jacobian/linear-solver setups
};

/// Why advance() returned.
enum class AdvanceOutcome {
  kReachedStop,  ///< t == t_stop exactly
  kRoot,         ///< a zero crossing at t < t_stop (root_info() says which)
  kStep,         ///< one_step mode: one accepted internal step ended at t < t_stop
};

class Integrator {
 public:
  virtual ~Integrator() = default;

  /// Starts at (t0, x0); `size` entries, `root_count` zero-crossing functions with
  /// `root_directions` (+1 rising only, −1 falling only, 0 both; empty = all 0).
  virtual void initialize(double t0, const double* x0) = 0;
  /// Restarts at (t, x) after a discontinuity, dropping step history.
  virtual void reset(double t, const double* x) = 0;
  /// Advances toward t_stop (> current time). In one_step mode returns after each accepted
  /// step. @returns the outcome; time() and state() give where it stopped.
  /// @throws SolverError (a RunError) when the solver fails, with its own reason.
  virtual AdvanceOutcome advance(double t_stop, bool one_step) = 0;
  virtual double time() const = 0;
  virtual const double* state() const = 0;
  virtual int size() const = 0;
  /// Whether interpolate() works: the method keeps a dense output of its last step.
  virtual bool has_dense_output() const { return false; }
  /// The state at `t` from the dense output of the last accepted step, for t inside it
  /// ([time() − h, time()]; after kRoot, up to ARKODE's internal time). Writes size() values.
  /// @throws SolverError when t is outside the step or there is no dense output.
  virtual void interpolate(double t, double* x) const {
    (void)t;
    (void)x;
    throw Error("this integrator has no dense output");
  }
  /// After kRoot: for each function +1 (rising), −1 (falling) or 0 (did not fire).
  virtual void root_info(int* fired) const = 0;
  virtual SolverStats stats() const = 0;
  /// Solver name as stored in the output ("ERKStep (ARKODE 6.4.1), Dormand–Prince 5(4)").
  virtual std::string description() const = 0;
};

/// Creates the integrator for settings.method.
/// @throws UserError-like Error for an unknown method (the loader validates first).
std::unique_ptr<Integrator> make_integrator(const SolverSettings& settings, OdeProblem& problem,
                                            int size, int root_count,
                                            const std::vector<int>& root_directions);

}  // namespace piezosim
