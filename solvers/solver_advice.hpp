// What a solver failure means in the user's terms and what to change in [solver]: the text the
// engine adds to a SolverError's message (the flag names are SUNDIALS', the advice piezosim's).
#pragma once

#include <string>

namespace piezosim {

/// Advice for the failure `flag_name` (e.g. "ARK_TOO_MUCH_WORK") of `call` (ERKStepEvolve,
/// ARKStepEvolve, MRIStepEvolve, RK4); "" when there is nothing to add.
std::string solver_advice(const std::string& call, const std::string& flag_name);

}  // namespace piezosim
