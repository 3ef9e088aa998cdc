// Runs a scenario given as text through the whole engine (loader, builder, simulator), without
// an output file unless asked; for engine and scenario tests.
#pragma once

#include <memory>
#include <string>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/scenario.hpp"

namespace piezosim::testing {

struct ScenarioRun {
  Scenario scenario;
  std::unique_ptr<Diagram> diagram;
  std::unique_ptr<Simulator> simulator;
  RunResult result;

  Block& block(const std::string& name) { return diagram->block(diagram->find(name)); }
};

/// Parses, builds and runs `text`; `log` optional.
inline std::unique_ptr<ScenarioRun> run_text(const std::string& text, LogSink* log = nullptr,
                                             const std::vector<std::string>& overrides = {}) {
  auto run = std::make_unique<ScenarioRun>();
  run->scenario = parse_scenario(text, "test.toml", overrides);
  run->diagram = Diagram::build(run->scenario);
  run->simulator = std::make_unique<Simulator>(*run->diagram, run->scenario);
  run->result = run->simulator->run(log);
  return run;
}

}  // namespace piezosim::testing
