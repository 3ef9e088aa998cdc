// Fuzz target (c), one input: the value parsers of `--set block.param=value` and of [sweep].
// The first byte picks which: even, the rest is one --set argument per line, applied to the
// quickstart loop; odd, the rest is the body of a [sweep] table appended to it, planned as
// `piezosim sweep` plans it (run 0 parsed and built) and its next runs built too. Shared by
// overrides_fuzzer.cpp and the regression tests.
//
// Besides "accepted or a UserError", one property holds for every accepted --set:
// ScenarioText::text_as_run (the sweeps' cached parse) gives parse_scenario's text_as_run byte
// for byte (std::abort otherwise: a finding).
#pragma once

#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/scenario.hpp"
#include "framework/sweep/plan.hpp"
#include "fuzz/fuzz_support.hpp"
#include "support/quickstart_adc_loop.hpp"

namespace piezosim::fuzz {

/// The quickstart loop (tests/support/quickstart_adc_loop.hpp), made once.
inline const std::string& base_text() {
  static const std::string text = testing::QuickstartAdcLoop{}.text();
  return text;
}

/// The scenario's path: in the work folder, so that a relative file value resolves there.
inline std::string base_path() { return work_dir().file("quickstart.toml"); }

inline std::vector<std::string> lines_of(std::string_view text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto nl = text.find('\n', start);
    lines.emplace_back(text.substr(start, nl == std::string_view::npos ? nl : nl - start));
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
  return lines;
}

inline void build(const std::string& text, const std::vector<std::string>& overrides) {
  const Scenario sc = parse_scenario(text, base_path(), overrides);
  auto diagram = Diagram::build(sc);
  const Simulator sim(*diagram, sc);
}

inline void fuzz_set(std::string_view body) {
  const std::vector<std::string> overrides = lines_of(body);
  const Scenario sc = parse_scenario(base_text(), base_path(), overrides);
  // Property: the sweeps' cached parse applies the same overrides to the same text.
  const ScenarioText cached(base_text(), base_path());
  if (cached.text_as_run(overrides) != sc.text_as_run) std::abort();
  auto diagram = Diagram::build(sc);
  const Simulator sim(*diagram, sc);
}

inline void fuzz_sweep(std::string_view body) {
  const std::string text = base_text() + "\n[sweep]\n" + std::string(body) + "\n";
  const SweepPlan plan = plan_sweep(text, base_path());
  // Runs 1–3 too (plan_sweep built run 0): a value out of a parameter's range is refused here.
  for (std::size_t i = 1; i < plan.size() && i < 4; ++i) build(text, plan.run_overrides(i));
}

/// @throws UserError when the input is refused.
inline void overrides_input(std::string_view input) {
  if (input.empty()) return;
  if (static_cast<unsigned char>(input[0]) % 2 == 0) {
    fuzz_set(input.substr(1));
  } else {
    fuzz_sweep(input.substr(1));
  }
}

}  // namespace piezosim::fuzz
