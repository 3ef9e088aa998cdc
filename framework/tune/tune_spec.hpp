// What `piezosim tune` is asked to do: the objective metric, the varied parameters with their
// bounds, the constraints and the method, from the scenario's [tune] table and from the command
// line (the flags override the table). docs/tuning.md is the user's view:
//
//   [tune]
//   minimize = "err.rms_error"                 # or maximize = "…" (a /metrics name)
//   vary = { "pid.kp" = [1e5, 2e6], "pid.ki" = [1e7, 1e9] }   # LO, HI per parameter
//   constraints = ["err.max_error <= 5e-8"]    # METRIC<=VALUE or METRIC>=VALUE
//   method = "local"                           # local | global | an NLopt algorithm name
//   max_evals = 200                            # per start
//   xtol = 1e-4                                # relative step tolerance
//   threads = 1                                # 0 = every core
#pragma once

#include <string>
#include <vector>

#include "framework/error.hpp"
#include "framework/scenario.hpp"

namespace piezosim {

/// One varied parameter: "block.param" (subsystem paths too: "x_axis.pid.kp") in [lower, upper].
struct TuneVariable {
  std::string name;
  double lower = 0.0;
  double upper = 0.0;
  std::string unit;  ///< the parameter's declared unit ("" for 1), filled by check_tune
  SourceLocation where;
};

/// metric <= bound (at_most) or metric >= bound.
struct TuneConstraint {
  std::string metric;  ///< a /metrics name, "err.max_error"
  bool at_most = true;
  double bound = 0.0;
  SourceLocation where;
  /// "err.max_error <= 5e-08": for messages and the history file.
  std::string text() const;
  /// The value of the constraint in the optimiser's form c <= 0: metric − bound, or
  /// bound − metric.
  double value(double metric_value) const {
    return at_most ? metric_value - bound : bound - metric_value;
  }
};

struct TuneSpec {
  std::string metric;  ///< the objective, a /metrics name
  bool maximize = false;
  std::vector<TuneVariable> vary;
  std::vector<TuneConstraint> constraints;
  std::string method = "local";
  int max_evals = 200;
  double xtol = 1e-4;
  int threads = 1;       ///< 0 = every core
  SourceLocation where;  ///< the [tune] header, empty without one
  bool has_table = false;
};

/// Reads the [tune] table of `text` (a spec with the defaults and has_table false when there is
/// none). @throws ScenarioError, located, for anything malformed.
TuneSpec parse_tune(const std::string& text, const std::string& path);

/// "block.param=LO:HI" (--vary). @throws UserError located at `where`.
TuneVariable parse_vary(const std::string& text, const SourceLocation& where);
/// "METRIC<=VALUE" or "METRIC>=VALUE" (--constraint). @throws UserError located at `where`.
TuneConstraint parse_constraint(const std::string& text, const SourceLocation& where);

/// Checks `spec` against the scenario parsed with the user's --set `base`: an objective, at
/// least one varied parameter, each a number parameter of a block of the scenario, named once,
/// with finite LO < HI, and fills in the units. @throws ScenarioError / UserError.
void check_tune(TuneSpec& spec, const Scenario& base);
/// The part of check_tune about the varied parameters (each named once, LO < HI, a number
/// parameter of a block of `base`); fills in their units.
void check_tune_variables(TuneSpec& spec, const Scenario& base);

/// `validate`'s check of a scenario's [tune] table: reads `base.path`'s text and, when it has
/// [tune], parses it and checks it against `base` (the metrics are known only after a run: not
/// checked). @throws ScenarioError / UserError.
void check_tune_table(const Scenario& base);

/// The start value of each varied parameter: its value in `base` (after --set), clipped into
/// its bounds; a parameter without a value starts in the middle of its range.
std::vector<double> tune_start(const TuneSpec& spec, const Scenario& base);

}  // namespace piezosim
