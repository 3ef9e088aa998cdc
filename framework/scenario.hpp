// The scenario: a TOML file read strictly into plain structs (DESIGN §4).
//
//   [simulation]  t_end
//   [solver]      method, rtol, atol, max_step, fast, fast_step, max_internal_steps
//   [[block]]     name, type, then the type's parameters
//   [connections] input = "output", e.g. `pid.r = "ref.y"`
//   [log]         file, signals, period, t_from, t_to
//
// Every problem a user can make is a ScenarioError with file:line:column and a hint. Block
// parameters are converted to their declared kinds here (value_exact semantics: no silent
// conversion), but ranges and cross-parameter checks are left to make_block(), which the
// diagram builder calls; it maps a ParameterError back to the location recorded here.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "framework/error.hpp"
#include "framework/parameter.hpp"
#include "framework/rational.hpp"
#include "solvers/integrator.hpp"

namespace piezosim {

struct BlockEntry {
  std::string name;
  std::string type;
  SourceLocation where;       ///< the [[block]] header
  SourceLocation type_where;  ///< the `type = …` value
  Parameters params;
};

struct PortRef {
  std::string block;
  std::string port;
  SourceLocation where;
  std::string str() const { return block + "." + port; }
};

struct Connection {
  PortRef input;   ///< driven port (the key)
  PortRef output;  ///< driver (the value)
};

struct LogSpec {
  enum class Mode { kOwnRate, kPeriod, kEveryStep };
  std::string file;  ///< empty = <scenario stem>.h5
  std::vector<PortRef> signals;  ///< empty = every output of every block
  Mode mode = Mode::kOwnRate;
  Rational period{0, 1};
  Rational t_from{0, 1};
  std::optional<Rational> t_to;  ///< absent = t_end
  SourceLocation where;
};

struct SolverSpec {
  SolverSettings settings;
  std::vector<PortRef> fast_blocks;  ///< mri: blocks whose states form the fast partition
  SourceLocation where;
};

struct Scenario {
  std::string path;  ///< as given on the command line
  std::string text_as_run;
  std::vector<std::string> overrides;  ///< the --set arguments, as typed
  Rational t_end{0, 1};
  SourceLocation t_end_where;
  SolverSpec solver;
  std::vector<BlockEntry> blocks;
  std::vector<Connection> connections;
  LogSpec log;
  std::vector<std::string> plugins;  ///< loaded plugin paths, resolved
  bool has_sweep = false;  ///< the file has a [sweep] table (see framework/sweep.hpp)

  const BlockEntry* find_block(const std::string& name) const;
};

/// Parses and checks a scenario text. `path` names it in messages; `overrides` are
/// "block.param=value" (or "solver.rtol=…", "simulation.t_end=…", "log.file=…") strings
/// applied before checking. @throws ScenarioError.
Scenario parse_scenario(const std::string& text, const std::string& path,
                        const std::vector<std::string>& overrides = {});

/// Reads `path` and parses it. @throws ScenarioError (also when the file cannot be read).
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// The documented [solver] keys, for `piezosim describe solver` and docs.
struct SolverKeyDoc {
  const char* key;
  const char* kind;
  const char* default_text;
  const char* doc;
};
const std::vector<SolverKeyDoc>& solver_key_docs();

}  // namespace piezosim
