// A sweep ready to run: the scenario, the user's --set overrides and the expanded [sweep].
#pragma once

#include <string>
#include <vector>

#include "framework/engine.hpp"
#include "framework/scenario.hpp"
#include "framework/sweep/spec.hpp"

namespace piezosim {

/// A sweep ready to run: the scenario text, the user's --set overrides (applied before every
/// run's own values), the scenario parsed with them, and the expanded [sweep].
struct SweepPlan {
  std::string text;
  std::string path;
  std::vector<std::string> sets;
  Scenario base;
  SweepSpec spec;

  std::size_t size() const { return spec.size(); }
  /// `sets` followed by run i's "block.param=value" strings (what `piezosim run --set` of the
  /// run takes; the runs themselves set spec.settings(i), not this text).
  std::vector<std::string> run_overrides(std::size_t i) const;
};

/// Parses the scenario (with `sets`) and its [sweep]; checks that a --set does not also name a
/// swept parameter, and that run 0 parses and builds; `warn` receives run 0's warnings (the
/// time base's rounding, the same for every run unless a period is swept).
/// @throws ScenarioError / UserError.
SweepPlan plan_sweep(const std::string& text, const std::string& path,
                     const std::vector<std::string>& sets = {}, const WarningCallback& warn = {});
/// A plan without [sweep] combinations (spec empty; a [sweep] table in the text is ignored),
/// for callers that choose every run's values themselves (RunWorker::run_overrides: the
/// optimiser's points). Parses the scenario with `sets` and checks that it builds; `warn`
/// receives its warnings. @throws ScenarioError / UserError.
SweepPlan plan_points(const std::string& text, const std::string& path,
                      const std::vector<std::string>& sets = {}, const WarningCallback& warn = {});
/// Reads `path` and plans it. @throws ScenarioError (also when the file cannot be read).
SweepPlan load_sweep(const std::string& path, const std::vector<std::string>& sets = {},
                     const WarningCallback& warn = {});

}  // namespace piezosim
