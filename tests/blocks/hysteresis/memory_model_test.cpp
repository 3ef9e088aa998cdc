// The parameters every memory-based model shares (blocks/hysteresis/memory_model.cpp): the
// memory_units limit a typo cannot blow through.
#include <doctest/doctest.h>

#include <string>

#include "framework/diagram.hpp"
#include "framework/scenario.hpp"
#include "support/pid_loop_fixture.hpp"

namespace {

using namespace piezosim;
using piezosim::testing::pid_loop_block;
using piezosim::testing::PidLoop;

/// The error of building the loop with a memory model whose memory_units line is `units`.
std::string build_error(const std::string& units) {
  const std::string text =
      PidLoop{.blocks = pid_loop_block("m", "hysteresis.memory_exponential",
                                       "a_ascending = 0.37\ntau_ascending = -0.019\n"
                                       "a_descending = 0.58\ntau_descending = 0.0074\n"
                                       "range = [-1.0, 1.0]\noutput_range = [-1.0, 1.0]\n" +
                                           units),
              .connections = "m.u = \"ref.y\""}
          .text();
  try {
    const Scenario sc = parse_scenario(text, "units.toml");
    (void)Diagram::build(sc);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("memory models: memory_units = 1e12 is refused with the limit and the request") {
  // As TOML writes it, 1e12 is a float: the message still gives the value and the range.
  std::string what = build_error("memory_units = 1e12");
  CAPTURE(what);
  CHECK(what.find("units.toml:") != std::string::npos);
  CHECK(what.find("memory_units") != std::string::npos);
  CHECK(what.find("got a float (1e+12)") != std::string::npos);
  CHECK(what.find("[1.0, 1000000.0]") != std::string::npos);
  // As a whole number: the range check names both.
  what = build_error("memory_units = 1000000000000");
  CAPTURE(what);
  CHECK(what.find("1000000000000") != std::string::npos);
  CHECK(what.find("[1.0, 1000000.0]") != std::string::npos);
  CHECK(build_error("memory_units = 1000000").empty());
  CHECK(build_error("memory_units = 3").empty());
}
