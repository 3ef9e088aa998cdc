// The few SUNDIALS names piezosim uses that differ between the 6.x and 7.x series.
//
// The solvers are written against the SUNDIALS 6.x ARKODE API (ERKStep*/ARKStep*/MRIStep*, which
// 7.x deprecates in favour of ARKode*). What 7.x removed or changed outright — how a context is
// created and how error messages reach the caller — is isolated here, so a port to 7.x starts in
// this file (7.x: SUNContext_Create(SUN_COMM_NULL, ...), SUNContext_PushErrHandler instead of
// *SetErrHandlerFn, ARKodeGetReturnFlagName).
#pragma once

#include <arkode/arkode.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_types.h>

#if SUNDIALS_VERSION_MAJOR != 6
#error "solvers/ targets the SUNDIALS 6.x ARKODE API; port solvers/sundials_compat.hpp first"
#endif

namespace piezosim::sundials_compat {

/// "6.4.1": the library version the headers describe, for Integrator::description().
inline constexpr const char* kVersion = SUNDIALS_VERSION;

/// 6.x takes a plain `void*` communicator (NULL without MPI); 7.x takes SUN_COMM_NULL.
inline int create_context(SUNContext* ctx) { return SUNContext_Create(nullptr, ctx); }

/// 6.x reports errors per integrator memory through this callback, installed with
/// ERKStepSetErrHandlerFn / ARKStepSetErrHandlerFn / MRIStepSetErrHandlerFn.
using ErrorHandlerFn = ARKErrHandlerFn;

/// ARKODE passes warnings through the same callback with this code.
inline constexpr int kWarningCode = ARK_WARNING;

}  // namespace piezosim::sundials_compat
