// Helpers of the `piezosim identify` tests: record data with a run, then read the [[block]]
// that identify printed (tests/scenarios/identify_test.cpp, fit_stage_test.cpp,
// tests/framework/identify/beam_fit_test.cpp, plant_fit_test.cpp).
#pragma once

#include <doctest/doctest.h>

#include <toml++/toml.h>

#include <string>

#include "support/cli.hpp"

namespace piezosim::testing {

/// Writes `text` as NAME.toml in `dir` and runs it into NAME.h5; REQUIREs exit 0. Returns the
/// run file.
inline std::string record_run(const TempDir& dir, const std::string& name,
                              const std::string& text) {
  const std::string toml = dir.write(name + ".toml", text);
  const std::string h5 = dir.file(name + ".h5");
  const CliResult r = run_cli("run \"" + toml + "\" -q -o \"" + h5 + "\"");
  INFO(r.output);
  REQUIRE(r.status == 0);
  return h5;
}

/// The first [[block]] of identify's TOML output (its summary lines are TOML comments, so the
/// whole output parses); FAILs on invalid TOML.
inline toml::table first_block(const std::string& text) {
  toml::table t;
  try {
    t = toml::parse(text);
  } catch (const toml::parse_error& e) {
    FAIL("identify printed invalid TOML: " << e.what() << "\n" << text);
  }
  const toml::array* blocks = t["block"].as_array();
  REQUIRE(blocks != nullptr);
  REQUIRE(!blocks->empty());
  return *blocks->front().as_table();
}

}  // namespace piezosim::testing
