// Plumbing shared by the ARKODE-based integrators: RAII owners for SUNDIALS objects, the C
// callbacks that forward to an OdeProblem, error-message capture and flag checking.
//
// Exceptions never cross into C: the callbacks are noexcept, park whatever the problem threw in
// CallbackData::pending and return -1 (unrecoverable) so ARKODE unwinds; the caller rethrows it
// after the SUNDIALS call returns, in preference to the failure flag that it caused.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <exception>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "solvers/integrator.hpp"
#include "solvers/sundials_compat.hpp"

namespace piezosim::sundials {

/// Owns a SUNContext. Must outlive every object created with it, so it is declared first.
class Context {
 public:
  Context();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  operator SUNContext() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

struct VectorDeleter {
  void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const noexcept { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};
using Vector = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using Matrix = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolver = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;

/// Owns integrator memory (void*) released by one of the *StepFree(void**) functions.
template <void (*Free)(void**)>
class StepMemory {
 public:
  StepMemory() = default;
  explicit StepMemory(void* mem) : mem_(mem) {}
  ~StepMemory() {
    if (mem_ != nullptr) Free(&mem_);
  }
  StepMemory(const StepMemory&) = delete;
  StepMemory& operator=(const StepMemory&) = delete;
  void* get() const { return mem_; }

 private:
  void* mem_ = nullptr;
};

/// A serial vector of `size` entries, all zero.
Vector make_vector(int size, SUNContext ctx);

/// Collects the text ARKODE reports through its error handler instead of printing it to stderr.
/// Warnings are dropped: the outcome of a call is judged by its return flag alone.
class ErrorSink {
 public:
  ErrorSink();
  /// Forgets earlier messages; called before each SUNDIALS call whose failure is reported.
  void clear() noexcept { message_.clear(); }
  const std::string& message() const { return message_; }
  /// The handler to install with *SetErrHandlerFn, with `this` as its data pointer.
  static void handle(int error_code, const char* module, const char* function, char* msg,
                     void* sink) noexcept;

 private:
  std::string message_;
};

/// The user data every callback receives.
struct CallbackData {
  OdeProblem* problem = nullptr;
  /// What the problem threw inside a callback, waiting to be rethrown by the caller.
  std::exception_ptr pending;
  /// mri only: per state entry 1 = fast, 0 = slow; the callbacks zero the other partition so
  /// that a problem which fills every entry still yields a clean split. Null = trust the problem.
  const unsigned char* fast_mask = nullptr;
  int size = 0;
  /// The integrator itself, for callbacks that need more than the problem (ark's Jacobian).
  void* owner = nullptr;

  /// Rethrows (and clears) a pending exception; a no-op when there is none.
  void rethrow_pending() {
    if (pending) std::rethrow_exception(std::exchange(pending, nullptr));
  }
};

// ARKODE callbacks (user_data = CallbackData*). They return -1 once an exception is pending so
// that SUNDIALS stops instead of retrying with a smaller step.
int rhs_all(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept;
int rhs_slow(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept;
int rhs_fast(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept;
int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* user_data) noexcept;

/// Returns the malloc'd string of a *GetReturnFlagName function.
using FlagNameFn = char* (*)(long int);

/// Throws SolverError for a negative SUNDIALS flag: the call, the flag's name and the message the
/// solver reported (if any).
[[noreturn]] void throw_solver_error(int flag, const char* call, double time, const ErrorSink& sink,
                                     FlagNameFn flag_name);

/// Throws unless `flag` is a success (>= 0) return of `call`.
inline void check_flag(int flag, const char* call, double time, const ErrorSink& sink,
                       FlagNameFn flag_name) {
  if (flag < 0) throw_solver_error(flag, call, time, sink, flag_name);
}

/// Throws SolverError when a create function returned NULL.
void check_created(const void* object, const char* call, const ErrorSink& sink);

/// "1e-06": a tolerance as shown in descriptions.
std::string format_number(double value);

/// "rtol=1e-06, atol=1e-09" and, when `with_max_step` and one is set, ", max_step=…": the
/// adaptive step's settings as a description shows them.
std::string tolerances_text(const SolverSettings& settings, bool with_max_step);

}  // namespace piezosim::sundials
