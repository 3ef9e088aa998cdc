// Fits of a linear plant block to a logged input/output pair (issue 17): plant.second_order's
// wn, zeta, gain and plant.transfer_function's num, den, each through the fit scenario
// (fit_scenario.hpp) and the one optimiser layer (framework/tune/optimizer.hpp).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "framework/identify/logged_pair.hpp"
#include "framework/parameter.hpp"

namespace piezosim::identify {

struct PlantFitOptions {
  double from = 0.0;             ///< s: the window the error is measured over
  double to = 0.0;               ///< s (the end of the record when ≤ from)
  bool hold_input = false;       ///< replay the input held between samples (a DAC), else linear
  std::string method = "local";  ///< the optimiser layer's method
  int max_evals = 600;
  double xtol_rel = 1e-9;
};

/// One fitted quantity with its conditioning. J = ∂r/∂ln p (central differences on the residual
/// r = measured − model at the logged rows), so the sensitivity is relative:
///   sensitivity = ‖J_j‖ / ‖y‖       (output change per unit relative change of p, relative to y)
///   uncertainty = sqrt(s²·[(JᵀJ)⁻¹]_jj), s² = ‖r‖²/(N − n): the 1σ relative standard error
/// that the residual's size allows (a white-residual estimate).
struct FittedValue {
  std::string name;  ///< "wn", "zeta", "gain", "den_wn1", …
  std::string unit;
  double value = 0.0;
  double sensitivity = 0.0;
  double uncertainty = 0.0;
};

struct PlantFit {
  std::string type;  ///< "plant.second_order", "plant.transfer_function"
  std::vector<std::pair<std::string, ParamValue>> params;  ///< the block's, for the TOML
  std::vector<FittedValue> values;
  double rms_residual = 0.0;      ///< err.rms_error of the fitted model, output units
  double output_rms = 0.0;        ///< RMS of the logged output in the window
  double condition_number = 0.0;  ///< of JᵀJ at the optimum (relative parameters)
  std::size_t samples = 0;        ///< residual rows in the window
  int evaluations = 0;            ///< the optimiser's runs
  std::string algorithm;          ///< what the layer ran ("LN_SBPLX", …)
  std::string return_code;        ///< NLopt's result
  std::vector<double> start;      ///< the fitted values' start point (from the ARX estimate)
};

/// wn, zeta, gain of plant.second_order. The start is the least-squares ARX(2, 2) model of the
/// samples mapped to continuous time (s = ln z / Δt); the bounds come from the data's
/// bandwidth: wn from 2π/T (T the record length) to π/Δt (Nyquist), zeta from 1e-4 to 10, gain
/// within a factor 20 of the start's. @throws UserError for a record that cannot be fitted.
PlantFit fit_second_order(const LoggedPair& pair, const PlantFitOptions& options);

/// num, den of plant.transfer_function with `order` poles and a numerator of degree
/// order − 1 (strictly proper), parameterised stably: den(s) = Π (s² + 2ζ_i ω_i s + ω_i²)
/// (· (s + ω_0) for an odd order), every ω > 0 and ζ > 0, so every pole is in the open left half
/// plane whatever the optimiser tries; num(s) = den(0)·Σ c_k (s/ω_ref)^k with ω_ref the start's
/// mean pole frequency, so c_0 is the static gain and every c_k is of the gain's size.
PlantFit fit_transfer_function(const LoggedPair& pair, int order, const PlantFitOptions& options);

}  // namespace piezosim::identify
