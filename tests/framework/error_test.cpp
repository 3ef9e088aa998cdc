#include "framework/error.hpp"

#include <doctest/doctest.h>

#include <string>

using piezosim::format_diagnostic;
using piezosim::ParameterError;
using piezosim::RunError;
using piezosim::ScenarioError;
using piezosim::SolverError;
using piezosim::SourceLocation;
using piezosim::UserError;

TEST_CASE("SourceLocation::str is file:line:column, or as much as is known") {
  CHECK(SourceLocation{"a.toml", 12, 5}.str() == "a.toml:12:5");
  CHECK(SourceLocation{"a.toml", 12, 0}.str() == "a.toml:12");
  CHECK(SourceLocation{"a.toml", 0, 5}.str() == "a.toml");
  CHECK(SourceLocation{"", 3, 4}.str() == "<scenario>:3:4");
  CHECK(SourceLocation{}.str() == "<scenario>");
}

TEST_CASE("format_diagnostic: 'where: error: what' and an indented hint line") {
  const SourceLocation where{"dir/s.toml", 7, 19};
  CHECK(format_diagnostic(where, "unknown block type", "") ==
        "dir/s.toml:7:19: error: unknown block type");
  CHECK(format_diagnostic(where, "unknown block type", "did you mean 'plant.second_order'?") ==
        "dir/s.toml:7:19: error: unknown block type\n  hint: did you mean 'plant.second_order'?");
}

TEST_CASE("UserError keeps its parts and what() is the located diagnostic") {
  const ScenarioError e({"s.toml", 2, 3}, "bad", "fix it");
  const UserError& user = e;
  CHECK(std::string(user.what()) == "s.toml:2:3: error: bad\n  hint: fix it");
  CHECK(user.where().str() == "s.toml:2:3");
  CHECK(user.message() == "bad");
  CHECK(user.hint() == "fix it");
}

TEST_CASE("ParameterError names the parameter first") {
  const ParameterError e("wn", "must be > 0", "use a positive frequency");
  CHECK(std::string(e.what()) == "wn: must be > 0");
  CHECK(e.parameter() == "wn");
  CHECK(e.message() == "must be > 0");
  CHECK(e.hint() == "use a positive frequency");
}

TEST_CASE("RunError and SolverError carry the time and the solver's call") {
  const RunError r(0.25, "non-finite value");
  CHECK(r.time() == 0.25);
  CHECK(std::string(r.what()) == "non-finite value");
  const SolverError s(0.5, "ARKStepEvolve", "ARK_TOO_MUCH_WORK", "mxstep reached");
  CHECK(s.time() == 0.5);
  CHECK(s.call() == "ARKStepEvolve");
  CHECK(s.flag_name() == "ARK_TOO_MUCH_WORK");
  CHECK(s.solver_message() == "mxstep reached");
  CHECK(std::string(s.what()) ==
        "ARKStepEvolve failed at t = 0.500000 s: ARK_TOO_MUCH_WORK (mxstep reached)");
  const SolverError bare(1.0, "ERKStepEvolve", "ARK_ERR_FAILURE", "");
  CHECK(std::string(bare.what()) == "ERKStepEvolve failed at t = 1.000000 s: ARK_ERR_FAILURE");
}
