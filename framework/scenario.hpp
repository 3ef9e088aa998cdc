// The scenario: a TOML file read strictly into plain structs (DESIGN §4).
//
//   [simulation]  t_end, max_instants
//   [solver]      method, rtol, atol, max_step, fast, fast_step, max_internal_steps
//   [[block]]     name, type, then the type's parameters
//   [connections] input = "output", e.g. `pid.r = "ref.y"`
//   [log]         file, signals, period, t_from, t_to
//
// A [[block]] of type "subsystem" (file, set) includes a subsystem file ([ports], [[block]]s,
// [connections], plugins) and is flattened here (framework/scenario_diagram.cpp): its blocks
// join `blocks` under dotted names ("x_axis.pid"), the connections to its exposed ports join
// `connections` as connections of the inner ports, so the diagram and the engine never see it.
//
// Every problem a user can make is a ScenarioError with file:line:column and a hint. Block
// parameters are converted to their declared kinds here (value_exact semantics: no silent
// conversion), but ranges and cross-parameter checks are left to make_block(), which the
// diagram builder calls; it maps a ParameterError back to the location recorded here.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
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

/// A logged exposed output of a subsystem ("x_axis.y"): the engine logs `inner`, the log file
/// names it `subsystem`/`port` as well (or only, when the inner signal is not listed itself).
struct LogAlias {
  PortRef inner;             ///< the inner block output it is ("x_axis.stage", "y")
  std::string subsystem;     ///< "x_axis"
  std::string port;          ///< "y"
  bool inner_listed = true;  ///< the inner signal is logged under its own name too
};

struct LogSpec {
  enum class Mode { kOwnRate, kPeriod, kEveryStep };
  std::string file;              ///< empty = <scenario stem>.h5
  std::vector<PortRef> signals;  ///< empty = every output of every block
  Mode mode = Mode::kOwnRate;
  Rational period{0, 1};
  Rational t_from{0, 1};
  std::optional<Rational> t_to;  ///< absent = t_end
  /// compression = "gzip" (with the shuffle filter) at `level` 1–9; 0 = "none", the default:
  /// the fast path stays fast.
  int gzip_level = 0;
  /// The most rows the axes with known log times may write (a typo in period or t_end must
  /// not fill the disk): refused before the run when exceeded; max_rows = … raises it.
  std::int64_t max_rows = kDefaultMaxRows;
  static constexpr std::int64_t kDefaultMaxRows = 10'000'000'000;
  SourceLocation where;
  std::vector<LogAlias> aliases;  ///< exposed outputs of subsystems among the logged signals
};

/// A subsystem of the scenario after flattening: its blocks are the BlockEntrys whose names
/// start with `name` + "." (those of nested subsystems too).
struct SubsystemEntry {
  std::string name;      ///< full dotted name: "x_axis", or "xy.x_axis" when nested
  std::string file;      ///< the subsystem file, resolved from the including file's folder
  SourceLocation where;  ///< its [[block]] in the including file
  /// Exposed input → the inner block inputs it drives (full names).
  std::map<std::string, std::vector<PortRef>> inputs;
  /// Exposed output → the inner block output it is (full names).
  std::map<std::string, PortRef> outputs;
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
  /// The most instants a run may take, counted before it starts from every rate, periodic time
  /// event and log period (a 1e-9 s period with t_end = 1e9 s fits the tick counter but would
  /// run for decades): refused before the run when exceeded; [simulation] max_instants raises
  /// it. The default is about a month of CPU at the engine's fastest (~20 ns an instant).
  std::int64_t max_instants = kDefaultMaxInstants;
  static constexpr std::int64_t kDefaultMaxInstants = 100'000'000'000'000;
  SolverSpec solver;
  std::vector<BlockEntry> blocks;
  std::vector<Connection> connections;
  LogSpec log;
  std::vector<std::string> plugins;  ///< loaded plugin paths, resolved
  bool has_sweep = false;  ///< the file has a [sweep] table (see framework/sweep/sweep.hpp)
  std::vector<SubsystemEntry> subsystems;  ///< including ones before the ones they include

  const BlockEntry* find_block(const std::string& name) const;
  /// The subsystem of full name `name`, or nullptr.
  const SubsystemEntry* find_subsystem(const std::string& name) const;
};

/// A key set to a value that is already a value, not text: a sweep's swept value, the
/// optimiser's point (framework/sweep/, framework/tune/). It sets what the --set `text` sets,
/// and sets it as parse_scenario would read that text, without writing or parsing TOML.
struct ParameterSetting {
  std::string target;  ///< "pid.kp", "x_axis.pid.kp" (inside subsystem x_axis), "solver.rtol"
  /// Absent for a value no ParamValue holds (a list mixing numbers and strings, rows of
  /// different lengths: never a valid parameter): `text` is then applied as a --set is, so the
  /// message is the one --set gives.
  std::optional<ParamValue> value;
  /// "target=value" as --set writes it: where messages locate the value ("--set pid.kp=2e+05"),
  /// and the run's Scenario::overrides and text_as_run header.
  std::string text;
};

/// Parses and checks a scenario text. `path` names it in messages; `overrides` are
/// "block.param=value" (or "solver.rtol=…", "simulation.t_end=…", "log.file=…") strings
/// applied before checking. @throws ScenarioError.
Scenario parse_scenario(const std::string& text, const std::string& path,
                        const std::vector<std::string>& overrides = {});
/// parse_scenario with `settings` applied after `overrides`, each put into the scenario's table
/// as the node its text would parse to (Scenario::overrides lists `overrides`, then the
/// settings' text). @throws ScenarioError, with the messages of the same --set texts.
Scenario parse_scenario(const std::string& text, const std::string& path,
                        const std::vector<std::string>& overrides,
                        const std::vector<ParameterSetting>& settings);

/// The text of the scenario file `path` (byte for byte). @throws ScenarioError when it cannot
/// be read.
std::string read_scenario_file(const std::string& path);

/// Reads `path` and parses it. @throws ScenarioError (also when the file cannot be read).
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// The file a run (or a sweep) of `sc` writes when not told (-o): the [log] file, else the
/// scenario file's name with .h5 for its extension, in the current folder.
std::string default_output(const Scenario& sc);

/// A scenario text parsed once, for many runs of it that differ only in their overrides
/// (sweeps, framework/sweep/run_worker.cpp): text_as_run() gives what parse_scenario(text, path,
/// overrides).text_as_run would be, byte for byte, from a copy of the parsed table instead of a
/// new parse.
class ScenarioText {
 public:
  /// @throws ScenarioError on a TOML syntax error, as parse_scenario.
  ScenarioText(const std::string& text, const std::string& path);
  ~ScenarioText();
  ScenarioText(ScenarioText&&) noexcept;
  ScenarioText& operator=(ScenarioText&&) noexcept;

  /// The overrides must be valid (parse_scenario accepted them): they are applied, not checked.
  std::string text_as_run(const std::vector<std::string>& overrides) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What a "block.param" key names: split at its LAST dot, so that a block name may hold dots
/// ("x_axis.pid.kp" is parameter kp of block x_axis.pid). The owner is a block's name, or one of
/// the sections simulation, solver, log ("simulation.t_end") when no block has that name.
struct ParameterTarget {
  std::string owner;  ///< "pid", "x_axis.pid", "simulation"
  std::string key;    ///< "kp", "t_end"
};
/// The target of `path` ("block.param", without "=value"); nullopt when it has no dot or
/// nothing before or after its last dot. The one resolver of such keys (--set, [sweep], sweeps'
/// diagram reuse).
std::optional<ParameterTarget> split_target(const std::string& path);
/// Whether `owner` is one of the sections an override may name: simulation, solver, log.
bool is_section_name(const std::string& owner);

/// Sets the block parameter named by `override_text` ("block.param=value", `block` being
/// entry.name) in entry.params, read exactly as parse_scenario reads that override: the value as
/// TOML, converted to the parameter's kind, located at the override ("--set block.param=value").
/// Returns false, changing nothing, when the text does not name a declared parameter of this
/// block (`name` and `type` are not parameters) — parse_scenario is then the one to judge it.
/// @throws ScenarioError for a value of the wrong kind, with parse_scenario's message.
/// Ranges are checked later, by make_block (Diagram::build, Diagram::replace_block).
bool apply_parameter_override(BlockEntry& entry, const std::string& override_text);
/// apply_parameter_override for a value that is not text: sets parameter `key` of `entry` to
/// `value`, read by the loader's reader exactly as the same value written as TOML would be, and
/// located at `where`. Returns false, changing nothing, when `key` is not a declared parameter
/// of the block. @throws ScenarioError for a value of the wrong kind.
bool apply_parameter_value(BlockEntry& entry, const std::string& key, const ParamValue& value,
                           const SourceLocation& where);

/// The documented [solver] keys, for `piezosim describe solver` and docs.
struct SolverKeyDoc {
  const char* key;
  const char* kind;
  const char* default_text;
  const char* doc;
};
const std::vector<SolverKeyDoc>& solver_key_docs();

}  // namespace piezosim
