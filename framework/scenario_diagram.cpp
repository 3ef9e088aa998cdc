// The diagram part of a scenario: its [[block]]s and [connections], every subsystem flattened
// (issue #12). A [[block]] of type "subsystem" reads its file ([ports], [[block]]s,
// [connections], plugins) into the same flat lists: its blocks under dotted names
// ("x_axis.pid"), and the including file's connections of its exposed ports as connections of
// the inner ports they map to. The diagram builder and the engine see an ordinary flat
// scenario: a subsystem costs nothing at run time.
#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "framework/registry.hpp"
#include "framework/scenario_reading.hpp"

namespace piezosim::internal {

namespace {

/// The tables a subsystem file may hold, and those that belong to the scenario using it.
const std::vector<std::string> kSubsystemSections = {"ports", "block", "connections", "plugins"};
const std::vector<std::string> kScenarioOnlySections = {"simulation", "solver", "log", "sweep",
                                                        "tune"};

/// One file being read: the scenario, or a subsystem file at its place in the include chain.
struct Level {
  const Reader& r;
  std::string prefix;                ///< "" in the scenario, "x_axis." inside x_axis
  std::vector<std::string> files;    ///< the files from the scenario to this one, canonical
  std::vector<std::string> written;  ///< the same as messages show them
  std::map<std::string, std::size_t> subsystems;  ///< local name → index in sc.subsystems
  std::vector<std::string> names;                 ///< local names of its blocks and subsystems

  bool has(const std::string& local) const {
    for (const auto& n : names) {
      if (n == local) return true;
    }
    return false;
  }
  std::string chain(const std::string& last) const {
    std::string s;
    for (const auto& f : written) s += f + " → ";
    return s + last;
  }
};

std::vector<std::string> names_of(const std::map<std::string, std::vector<PortRef>>& ports) {
  std::vector<std::string> out;
  out.reserve(ports.size());
  for (const auto& p : ports) out.push_back(p.first);
  return out;
}
std::vector<std::string> names_of(const std::map<std::string, PortRef>& ports) {
  std::vector<std::string> out;
  out.reserve(ports.size());
  for (const auto& p : ports) out.push_back(p.first);
  return out;
}

std::string listed(const char* what, const std::vector<std::string>& names) {
  return names.empty() ? std::string("it exposes no ") + what
                       : std::string("exposed ") + what + ": " + join(names);
}

/// `table`'s entries as (dotted key, leaf node) pairs: `set = { pid = { kp = 1 } }` is the
/// same as `set = { "pid.kp" = 1 }`.
void leaves(const toml::table& table, const std::string& prefix,
            std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (auto&& [key, node] : table) {
    const std::string k = prefix + std::string(key.str());
    if (const auto* sub = node.as_table()) {
      leaves(*sub, k + ".", out);
    } else {
      out.emplace_back(k, &node);
    }
  }
}

/// The parameters of a block of a registered type.
void read_block_params(const Reader& r, const toml::table& t, BlockEntry& entry,
                       const BlockRegistry::Entry& reg) {
  std::vector<std::string> valid;
  for (const auto& p : reg.description.params) valid.push_back(p.name);
  for (auto&& [key, value] : t) {
    const std::string k(key.str());
    if (k == "name" || k == "type") continue;
    const ParamSpec* spec = reg.description.find_param(k);
    if (spec == nullptr) {
      const std::string near = nearest_name(k, valid);
      // A key put there by --set or `set` is located where it was written.
      r.fail(r.located_at.count(&value) != 0 ? r.at(value) : r.at(key),
             "unknown parameter '" + k + "' for block '" + entry.name + "' (" + entry.type + ")",
             (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
                 (valid.empty() ? std::string("this type has no parameters")
                                : "parameters: " + join(valid)) +
                 "; `piezosim describe " + entry.type + "` documents them");
    }
    entry.params.set(k, read_param(r, *spec, value, entry.name), r.at(value));
  }
  for (const auto& p : reg.description.params) {
    if (p.is_required && !entry.params.has(p.name)) {
      r.fail(entry.where,
             "block '" + entry.name + "' (" + entry.type + ") is missing required parameter '" +
                 p.name + "'",
             "add `" + p.name + " = …`: " + p.doc + (p.unit.empty() ? "" : " [" + p.unit + "]"));
    }
  }
}

class Flattener {
 public:
  explicit Flattener(Scenario& sc) : sc_(sc) {}

  /// Reads the blocks, connections and (for a subsystem, `self`) ports of one file.
  void read_file(Level& lv, const toml::table& root, const SubsystemEntry* self);

 private:
  void read_blocks(Level& lv, const toml::node& node);
  void include(Level& lv, const toml::table& t, const std::string& local);
  void read_connections(const Level& lv, const toml::table& t);
  void read_ports(const Level& lv, const toml::node& node, std::size_t self);
  /// The inner block inputs that the local input `block`.`port` stands for.
  std::vector<PortRef> inputs_of(const Level& lv, const std::string& block, const std::string& port,
                                 const SourceLocation& where) const;
  /// The inner block output that the local output `block`.`port` stands for.
  PortRef output_of(const Level& lv, const std::string& block, const std::string& port,
                    const SourceLocation& where) const;
  /// A local "block.port" string, split at its first dot (the port may hold more dots, which
  /// output_of refuses).
  static std::pair<std::string, std::string> local_ref(const Reader& r, const toml::node& n,
                                                       const std::string& key);
  void connect(const PortRef& input, const PortRef& output);

  Scenario& sc_;
  std::map<std::string, SourceLocation> driven_;  ///< inner input → where it is driven
};

void Flattener::read_file(Level& lv, const toml::table& root, const SubsystemEntry* self) {
  const std::size_t self_index =
      self == nullptr ? 0 : static_cast<std::size_t>(self - sc_.subsystems.data());
  if (const toml::node* b = root.get("block")) read_blocks(lv, *b);
  if (const toml::node* c = root.get("connections")) {
    if (!c->is_table()) {
      lv.r.fail(lv.r.at(*c), "'connections' must be a table", "write it as [connections]");
    }
    read_connections(lv, *c->as_table());
  }
  if (self != nullptr) {
    if (const toml::node* p = root.get("ports")) read_ports(lv, *p, self_index);
  }
}

void Flattener::read_blocks(Level& lv, const toml::node& node) {
  const Reader& r = lv.r;
  const auto* arr = node.as_array();
  if (arr == nullptr || !arr->is_array_of_tables()) {
    r.fail(r.at(node), "'block' must be an array of tables", "write each block as [[block]]");
  }
  std::map<std::string, SourceLocation> seen;
  for (const auto& el : *arr) {
    const toml::table& t = *el.as_table();
    const SourceLocation where = r.at(t);
    const toml::node* name = t.get("name");
    const toml::node* type = t.get("type");
    if (name == nullptr) {
      r.fail(where, "a [[block]] has no 'name'", "add `name = \"stage\"` to the block");
    }
    const std::string local = read_string(r, *name, "name");
    if (!is_identifier(local)) {
      r.fail(r.at(*name), "block name '" + local + "' is not a plain identifier",
             "use letters, digits and '_', starting with a letter (e.g. \"stage_x\")");
    }
    const std::string full = lv.prefix + local;
    if (type == nullptr) {
      r.fail(where, "block '" + full + "' has no 'type'",
             "add `type = \"...\"`; `piezosim blocks` lists the types");
    }
    const std::string type_name = read_string(r, *type, "type");
    if (const auto it = seen.find(local); it != seen.end()) {
      r.fail(r.at(*name),
             "duplicate block name '" + local + "' (first defined at " + it->second.str() + ")",
             "give every block a unique name");
    }
    seen.emplace(local, r.at(*name));
    lv.names.push_back(local);
    if (type_name == kSubsystemType) {
      include(lv, t, local);
      continue;
    }
    BlockEntry entry;
    entry.where = where;
    entry.name = full;
    entry.type = type_name;
    entry.type_where = r.at(*type);
    const BlockRegistry::Entry* reg = BlockRegistry::instance().find(entry.type);
    if (reg == nullptr) {
      const std::string near = BlockRegistry::instance().nearest(entry.type);
      r.fail(entry.type_where, "unknown block type '" + entry.type + "'",
             (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
                 "`piezosim blocks` lists every type (and `subsystem` includes a file)");
    }
    read_block_params(r, t, entry, *reg);
    sc_.blocks.push_back(std::move(entry));
  }
}

void Flattener::include(Level& lv, const toml::table& t, const std::string& local) {
  const Reader& r = lv.r;
  const std::string full = lv.prefix + local;
  static const std::vector<std::string> keys = {"name", "type", "file", "set"};
  for (auto&& [key, node] : t) {
    const std::string k(key.str());
    if (k != "name" && k != "type" && k != "file" && k != "set") {
      r.fail(r.at(key), "unknown key '" + k + "' in subsystem block '" + full + "'",
             unknown_key_hint(k, keys) +
                 "; parameters inside it are set with set = { \"block.param\" = value }");
    }
  }
  const toml::node* file_node = t.get("file");
  if (file_node == nullptr) {
    r.fail(r.at(t), "subsystem block '" + full + "' has no 'file'",
           "add `file = \"models/axis.toml\"` (relative to this file's folder)");
  }
  const std::string written = read_string(r, *file_node, "file");
  const std::filesystem::path folder = std::filesystem::path(r.path).parent_path();
  const std::filesystem::path resolved = std::filesystem::path(written).is_absolute()
                                             ? std::filesystem::path(written).lexically_normal()
                                             : (folder / written).lexically_normal();
  std::error_code ec;
  const std::string canonical = std::filesystem::weakly_canonical(resolved, ec).string();
  const SourceLocation file_where = r.at(*file_node);
  for (const auto& f : lv.files) {
    if (f == canonical) {
      r.fail(file_where,
             "subsystem file '" + resolved.string() +
                 "' includes itself: " + lv.chain(resolved.string()),
             "a subsystem cannot contain itself, directly or through others; break the chain");
    }
  }
  std::string text;
  try {
    text = read_scenario_file(resolved.string());
  } catch (const ScenarioError&) {
    r.fail(file_where, "cannot open subsystem file '" + resolved.string() + "'",
           "`file` is relative to the folder of the file that includes it (" +
               (folder.empty() ? std::string(".") : folder.string()) + ")");
  }
  // Locations inside the subsystem file: "scenario.toml:12 → axis.toml:7:9".
  std::string via = r.via + r.path;
  if (file_where.line > 0) via += ":" + std::to_string(file_where.line);
  via += " → ";
  Reader sub{resolved.string(), via};
  toml::table root = parse_toml(text, sub.path, sub.via);
  for (auto&& [key, node] : root) {
    const std::string k(key.str());
    bool scenario_only = false;
    for (const auto& s : kScenarioOnlySections) scenario_only = scenario_only || s == k;
    if (scenario_only) {
      sub.fail(sub.at(key),
               "[" + k + "] in subsystem file '" + sub.path +
                   "': a subsystem holds only [ports], [[block]]s, [connections] and plugins",
               "[" + k + "] belongs in the scenario that uses the subsystem; move it there");
    }
    bool known = false;
    for (const auto& s : kSubsystemSections) known = known || s == k;
    if (!known) {
      sub.fail(sub.at(key), "unknown top-level key '" + k + "' in subsystem file",
               unknown_key_hint(k, kSubsystemSections) +
                   " (a key written after a [[block]] header belongs to that block)");
    }
  }
  // `set`: overrides of inner parameters, located where they are written (or at their --set).
  if (const toml::node* set = t.get("set")) {
    if (!set->is_table()) {
      r.fail(r.at(*set), "'set' of subsystem '" + full + "' must be a table",
             "write set = { \"pid.kp\" = 2.0e5 }");
    }
    std::vector<std::pair<std::string, const toml::node*>> entries;
    leaves(*set->as_table(), "", entries);
    for (const auto& [path, value] : entries) {
      const SourceLocation where = r.at(*value);
      const auto target = split_target(path);
      if (!target) {
        r.fail(where, "'set' of subsystem '" + full + "': '" + path + "' is not block.param",
               "write set = { \"pid.kp\" = 2.0e5 }: an inner block's name, a dot, a parameter");
      }
      if (!assign_block_key(sub, root, target->owner, target->key, *value, where)) {
        std::vector<std::string> inner;
        if (const auto* blocks = root.get_as<toml::array>("block")) {
          for (const auto& el : *blocks) {
            const auto* b = el.as_table();
            const auto* n = b == nullptr ? nullptr : b->get_as<std::string>("name");
            if (n != nullptr) inner.push_back(n->get());
          }
        }
        const std::string near = nearest_name(target->owner, inner);
        r.fail(
            where,
            "'set' of subsystem '" + full + "': " + sub.path + " has no block named '" +
                target->owner + "'",
            (near.empty() ? std::string() : "did you mean '" + near + "." + target->key + "'? ") +
                "its blocks: " + join(inner));
      }
    }
  }
  load_plugins(sub, root, sc_);
  SubsystemEntry entry;
  entry.name = full;
  entry.file = resolved.string();
  entry.where = r.at(t);
  sc_.subsystems.push_back(std::move(entry));
  const std::size_t index = sc_.subsystems.size() - 1;
  Level inner{sub, full + ".", lv.files, lv.written, {}, {}};
  inner.files.push_back(canonical);
  inner.written.push_back(resolved.string());
  read_file(inner, root, &sc_.subsystems[index]);
  lv.subsystems[local] = index;
}

std::pair<std::string, std::string> Flattener::local_ref(const Reader& r, const toml::node& n,
                                                         const std::string& key) {
  const std::string text = read_string(r, n, key);
  const auto dot = text.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
    r.fail(r.at(n), "'" + text + "' is not a port reference",
           "write \"block.port\", e.g. \"stage.y\"");
  }
  return {text.substr(0, dot), text.substr(dot + 1)};
}

std::vector<PortRef> Flattener::inputs_of(const Level& lv, const std::string& block,
                                          const std::string& port,
                                          const SourceLocation& where) const {
  const auto it = lv.subsystems.find(block);
  if (it == lv.subsystems.end()) {
    if (port.find('.') != std::string::npos) {
      throw ScenarioError(where, "'" + block + "." + port + "' is not a port",
                          "write `block.port = \"block.port\"`");
    }
    return {PortRef{lv.prefix + block, port, where}};
  }
  const SubsystemEntry& s = sc_.subsystems[it->second];
  const auto names = names_of(s.inputs);
  if (port.find('.') != std::string::npos) {
    throw ScenarioError(where,
                        "'" + block + "." + port + "' is inside subsystem '" + s.name +
                            "': only its exposed inputs can be wired from outside",
                        listed("inputs", names) + " (expose more in [ports] of " + s.file + ")");
  }
  const auto found = s.inputs.find(port);
  if (found == s.inputs.end()) {
    const std::string near = nearest_name(port, names);
    throw ScenarioError(
        where, "subsystem '" + s.name + "' (" + s.file + ") has no exposed input '" + port + "'",
        (near.empty() ? std::string() : "did you mean '" + near + "'? ") + listed("inputs", names) +
            "; inner ports cannot be wired from outside");
  }
  std::vector<PortRef> out = found->second;
  for (auto& ref : out) ref.where = where;
  return out;
}

PortRef Flattener::output_of(const Level& lv, const std::string& block, const std::string& port,
                             const SourceLocation& where) const {
  const auto it = lv.subsystems.find(block);
  if (it == lv.subsystems.end()) {
    if (port.find('.') != std::string::npos) {
      throw ScenarioError(where, "'" + block + "." + port + "' is not a port reference",
                          "write \"block.port\", e.g. \"stage.y\"");
    }
    return PortRef{lv.prefix + block, port, where};
  }
  const SubsystemEntry& s = sc_.subsystems[it->second];
  const auto names = names_of(s.outputs);
  if (port.find('.') != std::string::npos) {
    throw ScenarioError(where,
                        "'" + block + "." + port + "' is inside subsystem '" + s.name +
                            "': only its exposed outputs can be wired from outside",
                        listed("outputs", names) + " (expose more in [ports] of " + s.file + ")");
  }
  const auto found = s.outputs.find(port);
  if (found == s.outputs.end()) {
    const std::string near = nearest_name(port, names);
    throw ScenarioError(
        where, "subsystem '" + s.name + "' (" + s.file + ") has no exposed output '" + port + "'",
        (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
            listed("outputs", names) + "; inner ports cannot be wired from outside");
  }
  PortRef out = found->second;
  out.where = where;
  return out;
}

void Flattener::connect(const PortRef& input, const PortRef& output) {
  const std::string key = input.str();
  if (const auto it = driven_.find(key); it != driven_.end()) {
    throw ScenarioError(input.where,
                        "input '" + key + "' is driven twice (also at " + it->second.str() + ")",
                        "an input has exactly one driver; use math.sum to add signals");
  }
  driven_.emplace(key, input.where);
  sc_.connections.push_back(Connection{input, output});
}

void Flattener::read_connections(const Level& lv, const toml::table& t) {
  const Reader& r = lv.r;
  const auto add = [&](const std::string& block, const std::string& port,
                       const SourceLocation& where, const toml::node& value) {
    const std::string key = block + "." + port;
    const auto [from_block, from_port] = local_ref(r, value, key);
    const PortRef output = output_of(lv, from_block, from_port, r.at(value));
    for (const PortRef& input : inputs_of(lv, block, port, where)) connect(input, output);
  };
  for (auto&& [key, node] : t) {
    const std::string k(key.str());
    if (const auto* sub = node.as_table()) {
      // `pid.r = "ref.y"` is a dotted key: table pid, key r (`x_axis.pid.r`: tables x_axis, pid).
      for (auto&& [port, value] : *sub) {
        if (value.is_table()) {
          std::vector<std::pair<std::string, const toml::node*>> inner;
          leaves(*value.as_table(), std::string(port.str()) + ".", inner);
          // Only the first leaf matters: the message is the same for all.
          if (!inner.empty()) inputs_of(lv, k, inner.front().first, r.at(port));
          r.fail(r.at(port), "'" + k + "." + std::string(port.str()) + "' is not a port",
                 "write `block.port = \"block.port\"`");
        }
        add(k, std::string(port.str()), r.at(port), value);
      }
    } else {
      const auto dot = k.find('.');
      if (dot == std::string::npos) {
        r.fail(r.at(key), "connection key '" + k + "' is not a port",
               "write `block.port = \"block.port\"`, e.g. `stage.u = \"pid.u\"`");
      }
      add(k.substr(0, dot), k.substr(dot + 1), r.at(key), node);
    }
  }
}

void Flattener::read_ports(const Level& lv, const toml::node& node, std::size_t self) {
  const Reader& r = lv.r;
  const auto* ports = node.as_table();
  if (ports == nullptr) r.fail(r.at(node), "'ports' must be a table", "write it as [ports]");
  const auto check_block = [&](const std::string& block, const toml::node& at) {
    if (lv.has(block)) return;
    const std::string near = nearest_name(block, lv.names);
    r.fail(r.at(at), "[ports] names unknown block '" + block + "'",
           (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
               "blocks of this file: " + join(lv.names));
  };
  const auto check_name = [&](const toml::key& key) {
    const std::string k(key.str());
    if (!is_identifier(k)) {
      r.fail(r.at(key), "exposed port name '" + k + "' is not a plain identifier",
             "use letters, digits and '_', starting with a letter (e.g. \"r\")");
    }
  };
  SubsystemEntry result;
  for (auto&& [key, value] : *ports) {
    const std::string k(key.str());
    if (k != "inputs" && k != "outputs") {
      r.fail(r.at(key), "unknown key '" + k + "' in [ports]",
             unknown_key_hint(k, {"inputs", "outputs"}));
    }
    const auto* table = value.as_table();
    if (table == nullptr) {
      r.fail(r.at(value), "'" + k + "' of [ports] must be a table",
             k == "inputs" ? "write inputs = { r = [\"pid.r\", \"ff.r\"] }"
                           : "write outputs = { y = \"stage.y\" }");
    }
    for (auto&& [port, target] : *table) {
      check_name(port);
      const std::string name(port.str());
      if (k == "outputs") {
        const auto [block, inner] = local_ref(r, target, name);
        check_block(block, target);
        result.outputs[name] = output_of(lv, block, inner, r.at(target));
        continue;
      }
      std::vector<const toml::node*> refs;
      if (const auto* list = target.as_array()) {
        for (const auto& el : *list) refs.push_back(&el);
        if (refs.empty()) {
          r.fail(r.at(target), "exposed input '" + name + "' maps to no inner input",
                 "write " + name + " = [\"pid.r\", \"ff.r\"] (or one \"block.port\")");
        }
      } else {
        refs.push_back(&target);
      }
      auto& list = result.inputs[name];
      for (const toml::node* ref : refs) {
        const auto [block, inner] = local_ref(r, *ref, name);
        check_block(block, *ref);
        for (PortRef& in : inputs_of(lv, block, inner, r.at(*ref))) list.push_back(std::move(in));
      }
    }
  }
  sc_.subsystems[self].inputs = std::move(result.inputs);
  sc_.subsystems[self].outputs = std::move(result.outputs);
}

}  // namespace

void read_diagram(const Reader& r, const toml::table& root, Scenario& sc) {
  Flattener flat(sc);
  std::error_code ec;
  Level top{r, "", {std::filesystem::weakly_canonical(r.path, ec).string()}, {r.path}, {}, {}};
  flat.read_file(top, root, nullptr);
}

void resolve_log_aliases(Scenario& sc) {
  if (sc.subsystems.empty()) return;
  LogSpec& log = sc.log;
  if (log.signals.empty()) {
    // Every output is logged: the exposed ones under their subsystem's name too.
    for (const auto& s : sc.subsystems) {
      for (const auto& [port, inner] : s.outputs) log.aliases.push_back({inner, s.name, port});
    }
    return;
  }
  std::vector<PortRef> signals;
  signals.reserve(log.signals.size());
  for (const PortRef& ref : log.signals) {
    const SubsystemEntry* s = sc.find_subsystem(ref.block);
    if (s == nullptr) {
      signals.push_back(ref);
      continue;
    }
    const auto found = s->outputs.find(ref.port);
    if (found == s->outputs.end()) {
      const auto names = names_of(s->outputs);
      const std::string near = nearest_name(ref.port, names);
      throw ScenarioError(ref.where,
                          "[log]: subsystem '" + s->name + "' (" + s->file +
                              ") has no exposed output '" + ref.port + "'",
                          (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
                              listed("outputs", names) + "; an inner signal is logged as \"" +
                              s->name + ".block.port\"");
    }
    for (const auto& a : log.aliases) {
      if (a.subsystem == s->name && a.port == ref.port) {
        throw ScenarioError(ref.where, "[log] lists '" + ref.str() + "' twice",
                            "list each signal once");
      }
    }
    PortRef inner = found->second;
    inner.where = ref.where;
    log.aliases.push_back({inner, s->name, ref.port, false});
  }
  // The engine logs each inner output once; the log file names it as listed.
  const std::size_t own = signals.size();
  for (auto& a : log.aliases) {
    const auto same = [&](const PortRef& p) {
      return p.block == a.inner.block && p.port == a.inner.port;
    };
    a.inner_listed = std::any_of(signals.begin(), signals.begin() + static_cast<long>(own), same);
    if (std::none_of(signals.begin(), signals.end(), same)) signals.push_back(a.inner);
  }
  log.signals = std::move(signals);
}

}  // namespace piezosim::internal
