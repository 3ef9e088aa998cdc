// Planning a sweep: the scenario and its [sweep] parsed, run 0 checked; see plan.hpp.
#include "framework/sweep/plan.hpp"

#include <toml++/toml.h>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/toml_reading.hpp"

namespace piezosim {

using internal::join;

std::vector<std::string> SweepPlan::run_overrides(std::size_t i) const {
  std::vector<std::string> out = sets;
  for (auto& o : spec.overrides(i)) out.push_back(std::move(o));
  return out;
}

namespace {
/// The part of a plan that sweeps and tunes share: the scenario's text and its parse with `sets`.
SweepPlan base_plan(const std::string& text, const std::string& path,
                    const std::vector<std::string>& sets) {
  SweepPlan p;
  p.text = text;
  p.path = path;
  p.sets = sets;
  p.base = parse_scenario(text, path, sets);
  return p;
}
}  // namespace

SweepPlan plan_sweep(const std::string& text, const std::string& path,
                     const std::vector<std::string>& sets, const WarningCallback& warn) {
  SweepPlan p = base_plan(text, path, sets);
  p.spec = parse_sweep(text, path, &p.base);
  for (const auto& s : sets) {
    const std::string key = s.substr(0, s.find('='));
    for (const auto& q : p.spec.parameters) {
      if (q.name == key) {
        throw ScenarioError(q.where, "'" + key + "' is swept and also set by --set " + s,
                            "drop the --set, or the key from [sweep]");
      }
    }
  }
  // The first combination must be a valid scenario: an error there (a misspelt solver key, a
  // value of the wrong kind) would be the same in every run. Later combinations that are not
  // valid (a value out of range) become runs with status "invalid".
  try {
    const Scenario sc = parse_scenario(text, path, sets, p.spec.settings(0));
    auto diagram = Diagram::build(sc);
    Simulator sim(*diagram, sc, warn);
  } catch (const UserError& e) {
    throw ScenarioError(
        e.where(), "run 0 of the sweep (" + join(p.spec.overrides(0), " ") + "): " + e.message(),
        e.hint());
  }
  return p;
}

SweepPlan plan_points(const std::string& text, const std::string& path,
                      const std::vector<std::string>& sets, const WarningCallback& warn) {
  SweepPlan p = base_plan(text, path, sets);
  auto diagram = Diagram::build(p.base);
  Simulator sim(*diagram, p.base, warn);
  return p;
}

SweepPlan load_sweep(const std::string& path, const std::vector<std::string>& sets,
                     const WarningCallback& warn) {
  return plan_sweep(read_scenario_file(path), path, sets, warn);
}

}  // namespace piezosim
