#include "solvers/arkode_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "framework/error.hpp"
#include "solvers/zero_crossing.hpp"

namespace piezosim::sundials {

ArkodeIntegrator::ArkodeIntegrator(OdeProblem& problem, int size, int root_count,
                                   const std::vector<int>& root_directions, const StepperApi& api)
    : y_(make_vector(size, context_)),
      api_(api),
      size_(size),
      root_count_(root_count),
      root_directions_(root_directions.empty() ? std::vector<int>(root_count, 0) : root_directions),
      root_info_(root_count, 0),
      slope_(size),
      g_before_(root_count),
      g_after_(root_count),
      dense_(make_vector(size, context_)) {
  callbacks_.problem = &problem;
  callbacks_.size = size;
}

void ArkodeIntegrator::configure_common(void* mem, const StepperApi& api,
                                        const SolverSettings& settings) {
  check(api.set_err_handler(mem, &ErrorSink::handle, &errors_), api.set_err_handler_name,
        api.flag_name);
  check(api.set_user_data(mem, &callbacks_), api.set_user_data_name, api.flag_name);
  check(api.ss_tolerances(mem, settings.rtol, settings.atol), api.ss_tolerances_name,
        api.flag_name);
  check(api.set_max_num_steps(mem, settings.max_internal_steps), api.set_max_num_steps_name,
        api.flag_name);
}

void ArkodeIntegrator::attach(void* mem, const SolverSettings& settings) {
  driven_mem_ = mem;
  configure_common(mem, api_, settings);
  if (root_count_ > 0) {
    check(api_.root_init(driven_mem_, root_count_, &sundials::roots), api_.root_init_name,
          api_.flag_name);
    check(api_.set_root_direction(driven_mem_, root_directions_.data()),
          api_.set_root_direction_name, api_.flag_name);
    // A function that is zero at a restart is expected (the engine resets on the event itself);
    // ARKODE would warn about it.
    check(api_.set_no_inactive_root_warn(driven_mem_), api_.set_no_inactive_root_warn_name,
          api_.flag_name);
  }
}

void ArkodeIntegrator::reinit(double t, const double* x) {
  double* y = N_VGetArrayPointer(y_.get());
  if (x != y) std::copy(x, x + size_, y);
  bridged_ = false;
  callbacks_.pending = nullptr;
  errors_.clear();
  t_ = t;
  check(api_.reset(driven_mem_, t, y_.get()), api_.reset_name, api_.flag_name);
  std::fill(root_info_.begin(), root_info_.end(), 0);
  initialized_ = true;
}

void ArkodeIntegrator::initialize(double t0, const double* x0) { reinit(t0, x0); }

void ArkodeIntegrator::reset(double t, const double* x) {
  reinit(t, x);
  ++resets_;
}

AdvanceOutcome ArkodeIntegrator::advance(double t_stop, bool one_step) {
  if (!initialized_) throw Error("Integrator::advance called before initialize");
  if (!(t_stop >= t_)) {
    throw Error("Integrator::advance: t_stop = " + std::to_string(t_stop) +
                " is not after the current time " + std::to_string(t_));
  }
  if (t_stop == t_) return AdvanceOutcome::kReachedStop;

  // After a root return ARKODE's last step may already cover t_stop. Setting a stop time behind
  // its internal time is an error, and none is needed: NORMAL mode then interpolates at t_stop
  // (after checking the rest of that step for further roots).
  double t_internal = t_;
  check(api_.get_current_time(driven_mem_, &t_internal), api_.get_current_time_name,
        api_.flag_name);
  const bool covered = t_stop <= t_internal;
  const double sliver = kSliverUlps * std::numeric_limits<double>::epsilon() *
                        std::max(std::abs(t_), std::abs(t_stop));
  if (!covered && t_stop - t_ <= sliver) return bridge(t_stop);
  bridged_ = false;
  if (!covered) {
    check(api_.set_stop_time(driven_mem_, t_stop), api_.set_stop_time_name, api_.flag_name);
  }
  const int task = one_step && !covered ? ARK_ONE_STEP : ARK_NORMAL;

  for (;;) {
    errors_.clear();
    double t_ret = t_;
    const int flag = api_.evolve(driven_mem_, t_stop, y_.get(), &t_ret, task);
    // On failure ARKODE reports where it gave up (possibly a stage time of the failed step) and
    // copies its last accepted state into y_.
    t_ = t_ret;
    callbacks_.rethrow_pending();
    if (flag < 0) throw_solver_error(flag, api_.evolve_name, t_ret, errors_, api_.flag_name);
    check_finite(api_.evolve_name);

    switch (flag) {
      case ARK_ROOT_RETURN:
        check(api_.get_root_info(driven_mem_, root_info_.data()), api_.get_root_info_name,
              api_.flag_name);
        ++root_events_;
        return AdvanceOutcome::kRoot;
      case ARK_TSTOP_RETURN:
        // ARKODE 6.4 reports tstop itself; assign anyway so that exactness does not depend on it.
        t_ = t_stop;
        return AdvanceOutcome::kReachedStop;
      default:
        // ARK_SUCCESS: NORMAL mode reached tout (== t_stop, returned exactly), or ONE_STEP mode
        // took one step.
        if (t_ret >= t_stop) {
          t_ = t_stop;
          return AdvanceOutcome::kReachedStop;
        }
        if (task == ARK_ONE_STEP) return AdvanceOutcome::kStep;
        // NORMAL mode short of tout: not expected from ARKODE 6.4; keep going with the same
        // (still armed) stop time.
        break;
    }
  }
}

void ArkodeIntegrator::check_finite(const char* call) const {
  // Fixed slow steps (mri) have no error test that would reject a NaN; ERKStep/ARKStep reject
  // it, but a "successful" non-finite state must never reach the engine.
  const double* y = N_VGetArrayPointer(y_.get());
  for (int i = 0; i < size_; ++i) {
    if (!std::isfinite(y[i])) {
      throw SolverError(t_, call, "NONFINITE_STATE",
                        "state entry " + std::to_string(i) + " is " + std::to_string(y[i]));
    }
  }
}

AdvanceOutcome ArkodeIntegrator::bridge(double t_stop) {
  double* y = N_VGetArrayPointer(y_.get());
  OdeProblem& problem = *callbacks_.problem;
  if (root_count_ > 0) problem.roots(t_, y, g_before_.data());
  problem.rhs(t_, y, slope_.data(), Partition::kAll);
  ++bridge_rhs_evals_;
  // Over a few hundred ulps of time the Euler error (dt² |x''| / 2) is far below any tolerance.
  const double dt = t_stop - t_;
  for (int i = 0; i < size_; ++i) y[i] += dt * slope_[i];
  bridged_ = true;
  bridge_from_ = t_;
  check_finite("explicit Euler bridge");
  errors_.clear();
  check(api_.reset(driven_mem_, t_stop, y_.get()), api_.reset_name, api_.flag_name);
  t_ = t_stop;
  if (root_count_ == 0) return AdvanceOutcome::kReachedStop;

  // The restart forgets the signs before it, so the crossing test is done here.
  problem.roots(t_stop, y, g_after_.data());
  bool fired = false;
  for (int i = 0; i < root_count_; ++i) {
    root_info_[i] = zero_crossing(root_directions_[i], g_before_[i], g_after_[i]);
    fired = fired || root_info_[i] != 0;
  }
  if (!fired) return AdvanceOutcome::kReachedStop;
  ++root_events_;
  return AdvanceOutcome::kRoot;
}

void ArkodeIntegrator::interpolate(double t, double* x) const {
  const double* y = N_VGetArrayPointer(y_.get());
  if (bridged_) {
    // The Euler bridge is the dense output of its own sliver: linear in t.
    for (int i = 0; i < size_; ++i) x[i] = y[i] - (t_ - t) * slope_[i];
    return;
  }
  check(api_.get_dky(driven_mem_, t, 0, dense_.get()), api_.get_dky_name, api_.flag_name);
  const double* d = N_VGetArrayPointer(dense_.get());
  std::copy(d, d + size_, x);
}

void ArkodeIntegrator::root_info(int* fired) const {
  std::copy(root_info_.begin(), root_info_.end(), fired);
}

SolverStats ArkodeIntegrator::stats() const {
  SolverStats s;
  module_stats(s);
  s.rhs_evals += bridge_rhs_evals_;
  s.root_events = root_events_;
  s.resets = resets_;
  return s;
}

}  // namespace piezosim::sundials
