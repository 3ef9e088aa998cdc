#include "solvers/solver_advice.hpp"

namespace piezosim {

std::string solver_advice(const std::string& call, const std::string& flag_name) {
  if (flag_name == "ARK_TOO_MUCH_WORK") {
    // An explicit method on a stiff problem takes steps bounded by stability, not accuracy: the
    // step budget runs out long before the horizon.
    if (call.rfind("ERKStep", 0) == 0) {
      return "the explicit method (erk) used up max_internal_steps before the next stop: the "
             "problem is probably stiff (a fast, well-damped mode); use method = \"ark\" "
             "(implicit) in [solver], or raise max_internal_steps";
    }
    return "the solver used up max_internal_steps before the next stop; raise "
           "max_internal_steps in [solver], or loosen rtol/atol";
  }
  if (flag_name == "ARK_TOO_MUCH_ACC") {
    return "rtol/atol ask for more accuracy than double precision gives; loosen them in "
           "[solver]";
  }
  if (flag_name == "ARK_ERR_FAILURE") {
    // Repeated error-test failures drive h to its minimum: at a jump of the right-hand side the
    // step size underflows instead of resolving it (sundials#258).
    return "the error test failed repeatedly and the step size fell to its minimum (it "
           "underflows at a jump of the right-hand side or a singularity): make the jump an "
           "event (a switch, a relay, a time event), loosen rtol/atol, or set max_step";
  }
  if (flag_name == "ARK_CONV_FAILURE") {
    return "the implicit solver's Newton iteration failed repeatedly; set a smaller max_step, "
           "loosen rtol/atol, or check the block named below for a singular model";
  }
  return {};
}

}  // namespace piezosim
