// One factory per method, called by make_integrator() once it has validated the settings
// (methods, tolerances, step sizes, root directions); the factories trust their arguments.
#pragma once

#include <memory>
#include <vector>

#include "solvers/integrator.hpp"

namespace piezosim {

std::unique_ptr<Integrator> make_erk_integrator(const SolverSettings& settings, OdeProblem& problem,
                                                int size, int root_count,
                                                const std::vector<int>& root_directions);
std::unique_ptr<Integrator> make_ark_integrator(const SolverSettings& settings, OdeProblem& problem,
                                                int size, int root_count,
                                                const std::vector<int>& root_directions);
std::unique_ptr<Integrator> make_mri_integrator(const SolverSettings& settings, OdeProblem& problem,
                                                int size, int root_count,
                                                const std::vector<int>& root_directions);
std::unique_ptr<Integrator> make_rk4_integrator(const SolverSettings& settings, OdeProblem& problem,
                                                int size, int root_count,
                                                const std::vector<int>& root_directions);

}  // namespace piezosim
