// The scenario loader's parts shared by framework/scenario.cpp (the file, its sections, --set)
// and framework/scenario_diagram.cpp (the [[block]]s, [connections] and subsystems, flattened).
// Internal: include only from those two.
#pragma once

#include <toml++/toml.h>

#include <map>
#include <string>
#include <vector>

#include "framework/scenario.hpp"
#include "framework/toml_reading.hpp"

namespace piezosim::internal {

/// The `type` of a [[block]] that includes a subsystem file.
inline constexpr const char* kSubsystemType = "subsystem";

/// A strict reader of one scenario or subsystem file. Nodes put in its table by --set or by a
/// subsystem's `set` have no source in the file: they are located where they were written.
struct Reader : TomlReader {
  explicit Reader(std::string p, std::string via_ = {})
      : TomlReader{std::move(p), "docs/user-guide.md describes the scenario format",
                   std::move(via_)} {}
  std::map<const toml::node*, SourceLocation> located_at;

  using TomlReader::at;
  SourceLocation at(const toml::node& node) const {
    const auto it = located_at.find(&node);
    if (it != located_at.end()) return it->second;
    return TomlReader::at(node);
  }
};

std::string unknown_key_hint(const std::string& key, const std::vector<std::string>& valid);
std::string read_string(const Reader& r, const toml::node& n, const std::string& key);
bool is_identifier(const std::string& s);

/// A block parameter's TOML node converted to the kind `spec` declares.
ParamValue read_param(const Reader& r, const ParamSpec& spec, const toml::node& n,
                      const std::string& block);

/// Sets `owner`.`key` (a block's parameter) of the file table `root` to `value`, located at
/// `where`: --set and a subsystem's `set`. An owner inside a subsystem ("x_axis.pid") goes to
/// that subsystem block's `set` table ("pid.kp"), which its file reads in turn. Returns whether
/// a [[block]] (or subsystem) of that name was found; nothing is changed when not.
bool assign_block_key(Reader& r, toml::table& root, const std::string& owner,
                      const std::string& key, const toml::node& value, const SourceLocation& where);

/// Loads `plugins` of `root` (paths relative to the file's folder) and records them in sc.
void load_plugins(const Reader& r, const toml::table& root, Scenario& sc);

/// Reads the [[block]]s and [connections] of the scenario table `root`, flattening every
/// subsystem into sc.blocks, sc.connections and sc.subsystems. @throws ScenarioError.
void read_diagram(const Reader& r, const toml::table& root, Scenario& sc);

/// Resolves the [log] signals naming a subsystem's exposed output ("x_axis.y") to the inner
/// output, recording the names in sc.log.aliases (every exposed output when the log lists no
/// signals). @throws ScenarioError for a port the subsystem does not expose.
void resolve_log_aliases(Scenario& sc);

}  // namespace piezosim::internal
