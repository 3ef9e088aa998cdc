// Validates the solver settings once, then dispatches to the factory of the method.
#include <cmath>
#include <string>

#include "framework/error.hpp"
#include "solvers/integrator_factories.hpp"

namespace piezosim {
namespace {

[[noreturn]] void invalid(const SolverSettings& settings, const std::string& what) {
  throw Error("solver '" + settings.method + "': " + what);
}

void validate(const SolverSettings& settings, int size, int root_count,
              const std::vector<int>& root_directions) {
  if (size < 1)
    invalid(settings, "needs at least one continuous state (size = " + std::to_string(size) + ")");
  if (root_count < 0) invalid(settings, "negative zero-crossing count");
  if (!root_directions.empty() && root_directions.size() != static_cast<std::size_t>(root_count)) {
    invalid(settings, std::to_string(root_directions.size()) + " root directions for " +
                          std::to_string(root_count) + " zero-crossing functions");
  }
  for (int d : root_directions) {
    if (d < -1 || d > 1)
      invalid(settings, "root direction " + std::to_string(d) + " (expected -1, 0 or +1)");
  }
  if (!(std::isfinite(settings.rtol) && settings.rtol >= 0.0) ||
      !(std::isfinite(settings.atol) && settings.atol >= 0.0) ||
      (settings.rtol == 0.0 && settings.atol == 0.0)) {
    invalid(settings, "rtol and atol must be finite, >= 0 and not both 0");
  }
  if (!(std::isfinite(settings.max_step) && settings.max_step >= 0.0)) {
    invalid(settings, "max_step must be finite and >= 0");
  }
  if (!(std::isfinite(settings.fast_step) && settings.fast_step >= 0.0)) {
    invalid(settings, "fast_step must be finite and >= 0");
  }
  if (settings.max_internal_steps < 1) invalid(settings, "max_internal_steps must be >= 1");
}

}  // namespace

std::unique_ptr<Integrator> make_integrator(const SolverSettings& settings, OdeProblem& problem,
                                            int size, int root_count,
                                            const std::vector<int>& root_directions) {
  const std::string& method = settings.method;
  if (method != "erk" && method != "ark" && method != "mri" && method != "rk4") {
    throw Error("unknown solver method '" + method + "' (expected erk, ark, mri or rk4)");
  }
  validate(settings, size, root_count, root_directions);

  if (method == "erk") {
    return make_erk_integrator(settings, problem, size, root_count, root_directions);
  }
  if (method == "ark") {
    return make_ark_integrator(settings, problem, size, root_count, root_directions);
  }
  if (method == "mri") {
    if (settings.max_step <= 0.0) {
      invalid(settings, "mri needs max_step > 0: it is the fixed slow step of MRIStep");
    }
    if (!settings.fast_mask.empty() &&
        settings.fast_mask.size() != static_cast<std::size_t>(size)) {
      invalid(settings, "fast_mask has " + std::to_string(settings.fast_mask.size()) +
                            " entries for " + std::to_string(size) + " states");
    }
    return make_mri_integrator(settings, problem, size, root_count, root_directions);
  }
  if (settings.max_step <= 0.0) {
    invalid(settings, "rk4 needs max_step > 0: it is the fixed step h");
  }
  return make_rk4_integrator(settings, problem, size, root_count, root_directions);
}

}  // namespace piezosim
