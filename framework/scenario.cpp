#include "framework/scenario.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <variant>

#include "framework/plugin.hpp"
#include "framework/registry.hpp"
#include "framework/scenario_reading.hpp"
#include "framework/toml_param_value.hpp"

namespace piezosim {

namespace internal {

// ---------------------------------------------------------------------------------------------
// Messages

std::string unknown_key_hint(const std::string& key, const std::vector<std::string>& valid) {
  const std::string near = nearest_name(key, valid);
  std::string hint = near.empty() ? std::string() : "did you mean '" + near + "'? ";
  return hint + "valid keys: " + join(valid);
}

}  // namespace internal

namespace {

using internal::as_number;
using internal::is_identifier;
using internal::join;
using internal::read_param;
using internal::read_string;
using internal::Reader;
using internal::toml_type_name;
using internal::unknown_key_hint;

toml::table parse_root(const std::string& text, const std::string& path) {
  return internal::parse_toml(text, path);
}

// ---------------------------------------------------------------------------------------------
// Typed readers for the framework's own tables

double read_number(const Reader& r, const toml::node& n, const std::string& key) {
  const auto v = as_number(n);
  if (!v) r.fail(r.at(n), "'" + key + "' must be a number, got " + toml_type_name(n));
  if (!std::isfinite(*v)) {
    r.fail(r.at(n), "'" + key + "' must be a finite number", "write a finite value");
  }
  return *v;
}

double read_positive(const Reader& r, const toml::node& n, const std::string& key) {
  const double v = read_number(r, n, key);
  if (!(v > 0)) {
    r.fail(r.at(n), "'" + key + "' must be > 0, got " + std::to_string(v),
           "write a positive number");
  }
  return v;
}

/// A time written as a number (50e-6) or an exact fraction string ("1/3000").
Rational read_time(const Reader& r, const toml::node& n, const std::string& key, bool allow_zero) {
  std::optional<Rational> value;
  if (const auto* s = n.as_string()) {
    value = Rational::parse(s->get());
    if (!value) {
      r.fail(r.at(n), "'" + key + "' = \"" + s->get() + "\" is not a time",
             "write a number in seconds (50e-6) or an exact fraction (\"1/3000\")");
    }
  } else if (const auto v = as_number(n)) {
    if (!std::isfinite(*v)) r.fail(r.at(n), "'" + key + "' must be a finite time in seconds");
    if (*v < 0) {
      r.fail(r.at(n), "'" + key + "' must not be negative, got " + std::to_string(*v),
             "times are in seconds from the start of the run");
    }
    value = Rational::from_double(*v);
    if (!value) r.fail(r.at(n), "'" + key + "' cannot be represented as a time");
  } else {
    r.fail(r.at(n), "'" + key + "' must be a time in seconds, got " + toml_type_name(n),
           "write a number (50e-6) or an exact fraction string (\"1/3000\")");
  }
  if (!allow_zero && value->is_zero()) {
    r.fail(r.at(n), "'" + key + "' must be > 0, got 0",
           "a duration or period must be positive, in seconds");
  }
  return *value;
}

/// A raisable limit (`[log] max_rows`, `[simulation] max_instants`): a whole number, also
/// written as a float (2e12), from 1 to 9e18 (int64 with room). `hint` names its default.
std::int64_t read_limit(const Reader& r, const toml::node& n, const std::string& key,
                        const std::string& hint) {
  const auto v = as_number(n);
  if (!v || !(*v >= 1.0 && *v <= 9e18) || *v != std::floor(*v)) {
    r.fail(r.at(n), "'" + key + "' must be a whole number from 1 to 9e18", hint);
  }
  return static_cast<std::int64_t>(*v);
}

/// "block.port" written as one string; the block may be an inner one ("x_axis.stage.y"): the
/// port is what follows the last dot.
PortRef read_signal_ref(const Reader& r, const toml::node& n, const std::string& key) {
  const std::string text = read_string(r, n, key);
  const auto target = split_target(text);
  if (!target || text.find("..") != std::string::npos) {
    r.fail(r.at(n), "'" + text + "' is not a port reference",
           "write \"block.port\", e.g. \"stage.y\" (\"x_axis.stage.y\" inside a subsystem)");
  }
  return PortRef{target->owner, target->key, r.at(n)};
}

}  // namespace

namespace internal {

std::string read_string(const Reader& r, const toml::node& n, const std::string& key) {
  const auto* s = n.as_string();
  if (s == nullptr) {
    r.fail(r.at(n), "'" + key + "' must be a string, got " + toml_type_name(n),
           "write it in double quotes");
  }
  return s->get();
}

// ---------------------------------------------------------------------------------------------
// Block parameters: TOML node → ParamValue of the declared kind

ParamValue read_param(const Reader& r, const ParamSpec& spec, const toml::node& n,
                      const std::string& block) {
  const std::string what = "parameter '" + spec.name + "' of block '" + block + "'";
  const auto wrong_kind = [&]() -> ParamValue {
    r.fail(r.at(n), what + " must be a " + kind_name(spec.kind) + ", got " + toml_type_name(n),
           spec.name + ": " + spec.doc + (spec.unit.empty() ? "" : " [" + spec.unit + "]"));
  };
  const auto number_list = [&](const toml::array& arr) {
    std::vector<double> out;
    for (const auto& el : arr) {
      const auto v = as_number(el);
      if (!v) {
        r.fail(r.at(el), what + " must hold numbers only, got " + toml_type_name(el));
      }
      out.push_back(*v);
    }
    return out;
  };
  switch (spec.kind) {
    case ParamKind::kNumber:
      if (const auto v = as_number(n)) return *v;
      return wrong_kind();
    case ParamKind::kInteger:
      if (const auto* i = n.as_integer()) return static_cast<std::int64_t>(i->get());
      if (n.is_floating_point()) {
        // The value and the range in the message: `memory_units = 1e12` is a float in TOML, and
        // the user must see both what was asked for and what is allowed.
        const double v = n.as_floating_point()->get();
        const std::string range = spec.range_text();
        std::ostringstream got;
        got << v;
        r.fail(r.at(n),
               what + " must be a whole number, got a float (" + got.str() + ")" +
                   (range.empty() ? std::string() : "; it must be " + range),
               "write it without a decimal point, e.g. 3");
      }
      return wrong_kind();
    case ParamKind::kBool:
      if (const auto* b = n.as_boolean()) return b->get();
      return wrong_kind();
    case ParamKind::kString:
      if (const auto* s = n.as_string()) {
        const std::filesystem::path value(s->get());
        const std::filesystem::path folder = std::filesystem::path(r.path).parent_path();
        if (spec.is_file_path && value.is_relative() && !value.empty() && !folder.empty() &&
            r.located_at.count(&n) == 0) {
          return (folder / value).lexically_normal().string();
        }
        return s->get();
      }
      return wrong_kind();
    case ParamKind::kNumberList:
      if (const auto* a = n.as_array()) return number_list(*a);
      return wrong_kind();
    case ParamKind::kStringList:
      if (const auto* a = n.as_array()) {
        std::vector<std::string> out;
        for (const auto& el : *a) {
          const auto* s = el.as_string();
          if (s == nullptr) {
            r.fail(r.at(el), what + " must hold strings only, got " + toml_type_name(el));
          }
          out.push_back(s->get());
        }
        return out;
      }
      return wrong_kind();
    case ParamKind::kMatrix: {
      if (const auto v = as_number(n)) return Eigen::MatrixXd::Constant(1, 1, *v);
      const auto* a = n.as_array();
      if (a == nullptr) return wrong_kind();
      if (a->empty()) return Eigen::MatrixXd(0, 0);
      if (!a->front().is_array()) {
        const auto row = number_list(*a);
        Eigen::MatrixXd m(1, static_cast<Eigen::Index>(row.size()));
        for (std::size_t c = 0; c < row.size(); ++c) m(0, static_cast<Eigen::Index>(c)) = row[c];
        return m;
      }
      std::vector<std::vector<double>> rows;
      for (const auto& el : *a) {
        const auto* row = el.as_array();
        if (row == nullptr) {
          r.fail(r.at(el), what + ": every row of a matrix must be an array of numbers",
                 "write [[a, b], [c, d]]");
        }
        rows.push_back(number_list(*row));
        if (rows.back().size() != rows.front().size()) {
          r.fail(r.at(el),
                 what + ": row " + std::to_string(rows.size() - 1) + " has " +
                     std::to_string(rows.back().size()) + " entries, row 0 has " +
                     std::to_string(rows.front().size()),
                 "every row of a matrix must have the same length");
        }
      }
      Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                        static_cast<Eigen::Index>(rows.front().size()));
      for (std::size_t i = 0; i < rows.size(); ++i) {
        for (std::size_t j = 0; j < rows[i].size(); ++j) {
          m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
        }
      }
      return m;
    }
    case ParamKind::kPeriod:
      return read_time(r, n, spec.name, true);
  }
  return wrong_kind();
}

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

}  // namespace internal

namespace {

// ---------------------------------------------------------------------------------------------
// Sections

void read_simulation(const Reader& r, const toml::table& t, Scenario& sc) {
  bool have_end = false;
  for (auto&& [key, node] : t) {
    const std::string k(key.str());
    if (k == "t_end") {
      sc.t_end = read_time(r, node, k, false);
      sc.t_end_where = r.at(node);
      have_end = true;
    } else if (k == "max_instants") {
      sc.max_instants =
          read_limit(r, node, k, "the default is 1e14 instants; write e.g. max_instants = 1e15");
    } else {
      r.fail(r.at(key), "unknown key '" + k + "' in [simulation]",
             unknown_key_hint(k, {"t_end", "max_instants"}));
    }
  }
  if (!have_end) {
    r.fail(r.at(t), "[simulation] needs 't_end'", "add `t_end = 0.2` (seconds)");
  }
}

struct SolverKey {
  SolverKeyDoc doc;
  void (*read)(const Reader&, const toml::node&, SolverSpec&);
};

const std::vector<SolverKey>& solver_keys() {
  // One table of key → reader: the loader and the docs both use it (ARKODE arkode_cli pattern).
  static const std::vector<SolverKey> keys = {
      {{"method", "string", "\"erk\"",
        "erk (ERKStep, adaptive explicit), ark (ARKStep implicit, dense linear solver, for stiff "
        "models), mri (MRIStep multirate; needs fast and max_step), rk4 (fixed step = max_step)"},
       [](const Reader& r, const toml::node& n, SolverSpec& s) {
         const std::string m = read_string(r, n, "method");
         static const std::vector<std::string> methods = {"erk", "ark", "mri", "rk4"};
         bool known = false;
         for (const auto& x : methods) known = known || x == m;
         if (!known) {
           const std::string near = nearest_name(m, methods);
           r.fail(r.at(n), "unknown solver method '" + m + "'",
                  (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
                      "methods: erk, ark, mri, rk4");
         }
         s.settings.method = m;
       }},
      {{"rtol", "number", "1e-6", "relative tolerance of the adaptive methods"},
       [](const Reader& r, const toml::node& n, SolverSpec& s) {
         s.settings.rtol = read_positive(r, n, "rtol");
       }},
      {{"atol", "number", "1e-9", "absolute tolerance (units of the states)"},
       [](const Reader& r, const toml::node& n, SolverSpec& s) {
         s.settings.atol = read_positive(r, n, "atol");
       }},
      {{"max_step", "number", "0 (unlimited; t_end/50 with zero crossings)",
        "largest step in s; the fixed step of rk4 and the slow step of mri"},
       [](const Reader& r, const toml::node& n, SolverSpec& s) {
         s.settings.max_step = read_positive(r, n, "max_step");
       }},
      {{"fast", "list of block names", "[]", "mri: the blocks whose states are integrated fast"},
       [](const Reader& r, const toml::node& n, SolverSpec& s) {
         const auto* a = n.as_array();
         if (a == nullptr) {
           r.fail(r.at(n), "'fast' must be a list of block names", "write fast = [\"rod\"]");
         }
         for (const auto& el : *a) {
           s.fast_blocks.push_back(PortRef{read_string(r, el, "fast"), "", r.at(el)});
         }
       }},
      {{"fast_step", "number", "0 (adaptive)", "mri: fixed step of the fast integrator in s"},
       [](const Reader& r, const toml::node& n, SolverSpec& s) {
         s.settings.fast_step = read_positive(r, n, "fast_step");
       }},
      {{"exact_linear", "boolean", "true",
        "advance linear plants whose inputs are all held between instants exactly (e^{AT}) "
        "instead of integrating them"},
       [](const Reader& r, const toml::node& n, SolverSpec& s) {
         const auto* b = n.as_boolean();
         if (b == nullptr) r.fail(r.at(n), "'exact_linear' must be true or false");
         s.settings.exact_linear = b->get();
       }},
      {{"dense_output", "boolean", "true",
        "log times between hits and events are read from the solver's interpolant (erk, ark, "
        "mri) instead of stopping the solver at each; false stops at every log time"},
       [](const Reader& r, const toml::node& n, SolverSpec& s) {
         const auto* b = n.as_boolean();
         if (b == nullptr) r.fail(r.at(n), "'dense_output' must be true or false");
         s.settings.dense_output = b->get();
       }},
      {{"max_internal_steps", "integer", "1000000",
        "most internal steps between two events before the run fails"},
       [](const Reader& r, const toml::node& n, SolverSpec& s) {
         const auto* i = n.as_integer();
         if (i == nullptr || i->get() < 1) {
           r.fail(r.at(n), "'max_internal_steps' must be a positive integer");
         }
         s.settings.max_internal_steps = i->get();
       }},
  };
  return keys;
}

void read_solver(const Reader& r, const toml::table& t, Scenario& sc) {
  sc.solver.where = r.at(t);
  std::vector<std::string> names;
  names.reserve(solver_keys().size());
  for (const auto& k : solver_keys()) names.emplace_back(k.doc.key);
  for (auto&& [key, node] : t) {
    const std::string k(key.str());
    const SolverKey* found = nullptr;
    for (const auto& sk : solver_keys()) {
      if (k == sk.doc.key) found = &sk;
    }
    if (found == nullptr) {
      r.fail(r.at(key), "unknown key '" + k + "' in [solver]", unknown_key_hint(k, names));
    }
    found->read(r, node, sc.solver);
  }
  const auto& s = sc.solver.settings;
  if (s.method == "rk4" && s.max_step <= 0) {
    r.fail(r.at(t), "method \"rk4\" needs 'max_step' (its fixed step)",
           "add `max_step = 5e-6` to [solver]");
  }
  if (s.method == "mri" && s.max_step <= 0) {
    r.fail(r.at(t), "method \"mri\" needs 'max_step' (its slow step)",
           "add `max_step = 5e-6` to [solver]");
  }
  if (s.method == "mri" && sc.solver.fast_blocks.empty()) {
    r.fail(r.at(t), "method \"mri\" needs 'fast', the blocks of the fast partition",
           "add `fast = [\"block\"]` to [solver]");
  }
  if (s.method != "mri" && !sc.solver.fast_blocks.empty()) {
    r.fail(r.at(t), "'fast' applies only to method \"mri\"", "remove it or set method = \"mri\"");
  }
}

void read_log(const Reader& r, const toml::table& t, Scenario& sc) {
  LogSpec& log = sc.log;
  log.where = r.at(t);
  static const std::vector<std::string> keys = {"file", "signals",     "period", "t_from",
                                                "t_to", "compression", "level",  "max_rows"};
  constexpr int kDefaultGzipLevel = 4;  // h5py's default: most of the gain, a fraction of 9's time
  std::string compression = "none";
  const toml::node* level = nullptr;
  for (auto&& [key, node] : t) {
    const std::string k(key.str());
    if (k == "file") {
      log.file = read_string(r, node, k);
      if (log.file.empty()) r.fail(r.at(node), "'file' must not be empty");
    } else if (k == "signals") {
      const auto* a = node.as_array();
      if (a == nullptr) {
        r.fail(r.at(node), "'signals' must be a list of \"block.port\" strings",
               "write signals = [\"stage.y\", \"pid.u\"]");
      }
      for (const auto& el : *a) log.signals.push_back(read_signal_ref(r, el, "signals"));
    } else if (k == "period") {
      if (const auto* s = node.as_string(); s != nullptr && s->get() == "step") {
        log.mode = LogSpec::Mode::kEveryStep;
      } else {
        log.mode = LogSpec::Mode::kPeriod;
        log.period = read_time(r, node, k, false);
      }
    } else if (k == "t_from") {
      log.t_from = read_time(r, node, k, true);
    } else if (k == "t_to") {
      // inf: no end (the default); every other non-finite time is refused by read_time.
      const auto v = as_number(node);
      if (!(v && std::isinf(*v) && *v > 0)) log.t_to = read_time(r, node, k, true);
    } else if (k == "compression") {
      compression = read_string(r, node, k);
      if (compression != "none" && compression != "gzip") {
        r.fail(r.at(node),
               "'compression' must be \"none\" or \"gzip\", got \"" + compression + "\"",
               "write compression = \"gzip\" (with level = 1 … 9) to compress the signals");
      }
    } else if (k == "level") {
      level = &node;
    } else if (k == "max_rows") {
      log.max_rows = read_limit(r, node, k, "the default is 1e10 rows; write e.g. max_rows = 2e10");
    } else {
      r.fail(r.at(key), "unknown key '" + k + "' in [log]", unknown_key_hint(k, keys));
    }
  }
  if (compression == "gzip") {
    log.gzip_level = kDefaultGzipLevel;
    if (level != nullptr) {
      const auto* i = level->as_integer();
      if (i == nullptr || i->get() < 1 || i->get() > 9) {
        r.fail(r.at(*level), "'level' must be a whole number from 1 to 9",
               "1 is fastest, 9 smallest; the default is 4");
      }
      log.gzip_level = static_cast<int>(i->get());
    }
  } else if (level != nullptr) {
    r.fail(r.at(*level), "'level' needs compression = \"gzip\"",
           "add compression = \"gzip\", or drop 'level'");
  }
}

// ---------------------------------------------------------------------------------------------
// --set overrides

/// The value of an override as the table { v = value }. The value is TOML (3e5, "1/3000",
/// [1, 2], true); a bare word is taken as a string.
toml::table parse_override_value(const std::string& value_text) {
  try {
    return toml::parse("v = " + value_text);
  } catch (const toml::parse_error&) {
    toml::table parsed;
    parsed.insert("v", value_text);
    return parsed;
  }
}

/// text_as_run of a scenario whose table is `root`, overrides applied.
std::string text_as_run_of(const std::string& text, const std::string& path,
                           const std::vector<std::string>& overrides, const toml::table& root) {
  if (overrides.empty()) return text;
  std::ostringstream os;
  os << "# " << path << " as run, with";
  for (const auto& o : overrides) os << " --set " << o;
  os << "\n" << toml::toml_formatter(root) << "\n";
  return os.str();
}

/// `value` as the TOML node its text would parse to, the table { v = value }: a ParameterSetting
/// put into a scenario table without text. A Rational is its text ("1/3000"), which read_param
/// reads back exactly for a period.
toml::table value_node(const ParamValue& value) {
  struct Visit {
    toml::table& out;
    void operator()(double v) const { out.insert("v", v); }
    void operator()(std::int64_t v) const { out.insert("v", v); }
    void operator()(bool v) const { out.insert("v", v); }
    void operator()(const std::string& v) const { out.insert("v", v); }
    void operator()(const std::vector<double>& v) const {
      toml::array a;
      for (const double x : v) a.push_back(x);
      out.insert("v", std::move(a));
    }
    void operator()(const Eigen::MatrixXd& m) const {
      toml::array rows;
      for (Eigen::Index i = 0; i < m.rows(); ++i) {
        toml::array row;
        for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
        rows.push_back(std::move(row));
      }
      out.insert("v", std::move(rows));
    }
    void operator()(const std::vector<std::string>& v) const {
      toml::array a;
      for (const auto& x : v) a.push_back(x);
      out.insert("v", std::move(a));
    }
    void operator()(const Rational& v) const { out.insert("v", v.str()); }
  };
  toml::table out;
  std::visit(Visit{out}, value);
  return out;
}

/// Sets `path` ("block.param", "solver.rtol") of `root` to `value`: the override `text`
/// ("path=value", for messages) after its value was read.
void assign_override(Reader& r, toml::table& root, const std::string& text,
                     const ParameterTarget& target_name, const toml::node& value) {
  const SourceLocation where{"--set " + text, 0, 0};
  const std::string& owner = target_name.owner;
  const std::string& key = target_name.key;
  if (internal::assign_block_key(r, root, owner, key, value, where)) return;
  if (!is_section_name(owner)) {
    throw ScenarioError(where, "override '" + text + "': no block named '" + owner + "'",
                        "name a block of the scenario (\"x_axis.pid\" inside subsystem x_axis), "
                        "or simulation / solver / log");
  }
  if (root.get(owner) == nullptr) root.insert(owner, toml::table{});
  toml::table& section = *root.get_as<toml::table>(owner);
  section.insert_or_assign(key, value);
  r.located_at[section.get(key)] = where;
}

[[noreturn]] void not_an_override(const std::string& text) {
  throw ScenarioError(SourceLocation{"--set " + text, 0, 0},
                      "override '" + text + "' is not block.param=value",
                      "write e.g. --set pid.kp=3e5 or --set solver.rtol=1e-9");
}

void apply_override(Reader& r, toml::table& root, const std::string& text) {
  const auto eq = text.find('=');
  const std::string path = eq == std::string::npos ? text : text.substr(0, eq);
  const auto target_name = split_target(path);
  if (eq == std::string::npos || !target_name) not_an_override(text);
  const toml::table parsed = parse_override_value(text.substr(eq + 1));
  assign_override(r, root, text, *target_name, *parsed.get("v"));
}

/// A ParameterSetting applied as apply_override applies its text, without the text.
void apply_setting(Reader& r, toml::table& root, const ParameterSetting& s) {
  if (!s.value) {
    apply_override(r, root, s.text);
    return;
  }
  const auto target_name = split_target(s.target);
  if (!target_name) not_an_override(s.text);
  const toml::table node = value_node(*s.value);
  assign_override(r, root, s.text, *target_name, *node.get("v"));
}

}  // namespace

namespace internal {

bool assign_block_key(Reader& r, toml::table& root, const std::string& owner,
                      const std::string& key, const toml::node& value,
                      const SourceLocation& where) {
  const auto dot = owner.find('.');
  const std::string head = owner.substr(0, dot);
  toml::table* target = nullptr;
  toml::table* subsystem = nullptr;
  if (auto* blocks = root.get_as<toml::array>("block")) {
    for (auto& el : *blocks) {
      auto* t = el.as_table();
      if (t == nullptr) continue;
      const auto* n = t->get_as<std::string>("name");
      if (n == nullptr) continue;
      if (n->get() == owner) target = t;
      const auto* type = t->get_as<std::string>("type");
      if (dot != std::string::npos && n->get() == head && type != nullptr &&
          type->get() == kSubsystemType) {
        subsystem = t;
      }
    }
  }
  std::string name = key;
  if (target == nullptr && subsystem != nullptr) {
    // "x_axis.pid" "kp": key "pid.kp" of x_axis' `set`, which the subsystem file reads in turn.
    if (subsystem->get("set") == nullptr) subsystem->insert("set", toml::table{});
    const toml::node& set = *subsystem->get("set");
    if (!set.is_table()) {
      r.fail(r.at(set), "'set' of subsystem '" + head + "' must be a table",
             "write set = { \"pid.kp\" = 2.0e5 }");
    }
    target = subsystem->get_as<toml::table>("set");
    name = owner.substr(dot + 1) + "." + key;
  }
  if (target == nullptr) return false;
  target->insert_or_assign(name, value);
  r.located_at[target->get(name)] = where;
  return true;
}

void load_plugins(const Reader& r, const toml::table& root, Scenario& sc) {
  const toml::node* plugins = root.get("plugins");
  if (plugins == nullptr) return;
  const auto* list = plugins->as_array();
  if (list == nullptr) {
    r.fail(r.at(*plugins), "'plugins' must be a list of paths",
           "write plugins = [\"build/libmyblocks.so\"] before the first table");
  }
  const std::filesystem::path folder = std::filesystem::path(r.path).parent_path();
  for (const auto& el : *list) {
    const std::string p = read_string(r, el, "plugins");
    const std::filesystem::path resolved =
        std::filesystem::path(p).is_absolute() ? std::filesystem::path(p) : folder / p;
    load_plugin(resolved.string(), r.at(el));
    sc.plugins.push_back(resolved.string());
  }
}

}  // namespace internal

std::optional<ParameterTarget> split_target(const std::string& path) {
  const auto dot = path.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == path.size()) return std::nullopt;
  return ParameterTarget{path.substr(0, dot), path.substr(dot + 1)};
}

bool is_section_name(const std::string& owner) {
  return owner == "simulation" || owner == "solver" || owner == "log";
}

const BlockEntry* Scenario::find_block(const std::string& name) const {
  for (const auto& b : blocks) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

const SubsystemEntry* Scenario::find_subsystem(const std::string& name) const {
  for (const auto& s : subsystems) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

const std::vector<SolverKeyDoc>& solver_key_docs() {
  static const std::vector<SolverKeyDoc> docs = [] {
    std::vector<SolverKeyDoc> out;
    for (const auto& k : solver_keys()) out.push_back(k.doc);
    return out;
  }();
  return docs;
}

Scenario parse_scenario(const std::string& text, const std::string& path,
                        const std::vector<std::string>& overrides) {
  return parse_scenario(text, path, overrides, {});
}

Scenario parse_scenario(const std::string& text, const std::string& path,
                        const std::vector<std::string>& overrides,
                        const std::vector<ParameterSetting>& settings) {
  Reader r{path};
  toml::table root = parse_root(text, path);
  Scenario sc;
  sc.path = path;
  sc.overrides = overrides;
  for (const auto& o : overrides) apply_override(r, root, o);
  for (const auto& s : settings) {
    apply_setting(r, root, s);
    sc.overrides.push_back(s.text);
  }
  sc.text_as_run = text_as_run_of(text, path, sc.overrides, root);

  static const std::vector<std::string> sections = {"plugins",     "simulation", "solver", "block",
                                                    "connections", "log",        "sweep",  "tune"};
  for (auto&& [key, node] : root) {
    const std::string k(key.str());
    bool known = false;
    for (const auto& s : sections) known = known || s == k;
    if (!known) {
      r.fail(r.at(key), "unknown top-level key '" + k + "'",
             unknown_key_hint(k, sections) +
                 " (a key written after a [[block]] header belongs to that block)");
    }
    if (k != "block" && k != "plugins" && !node.is_table()) {
      r.fail(r.at(node), "'" + k + "' must be a table", "write it as [" + k + "]");
    }
  }
  // Plugins first: their block types must be known when the blocks are read.
  internal::load_plugins(r, root, sc);
  const toml::table* sim = root.get_as<toml::table>("simulation");
  if (sim == nullptr) {
    r.fail(r.file_only(), "the scenario has no [simulation] table",
           "add\n    [simulation]\n    t_end = 0.2   # s");
  }
  read_simulation(r, *sim, sc);
  if (const auto* t = root.get_as<toml::table>("solver")) read_solver(r, *t, sc);
  internal::read_diagram(r, root, sc);
  if (sc.blocks.empty()) {
    r.fail(r.file_only(), "the scenario has no blocks", "add a [[block]] with name and type");
  }
  if (const auto* t = root.get_as<toml::table>("log")) read_log(r, *t, sc);
  internal::resolve_log_aliases(sc);
  // [sweep] is read by framework/sweep/spec_parsing.cpp; a single run ignores it.
  sc.has_sweep = root.get("sweep") != nullptr;
  for (const auto& f : sc.solver.fast_blocks) {
    if (sc.find_block(f.block) == nullptr) {
      r.fail(f.where, "'fast' names unknown block '" + f.block + "'",
             "list blocks defined with [[block]]");
    }
  }
  return sc;
}

// ---------------------------------------------------------------------------------------------
// Many runs of one text (sweeps)

struct ScenarioText::Impl {
  std::string text;
  std::string path;
  toml::table root;  ///< as parsed, without overrides
};

ScenarioText::ScenarioText(const std::string& text, const std::string& path)
    : impl_(std::make_unique<Impl>(Impl{text, path, parse_root(text, path)})) {}
ScenarioText::~ScenarioText() = default;
ScenarioText::ScenarioText(ScenarioText&&) noexcept = default;
ScenarioText& ScenarioText::operator=(ScenarioText&&) noexcept = default;

std::string ScenarioText::text_as_run(const std::vector<std::string>& overrides) const {
  if (overrides.empty()) return impl_->text;
  // The copy costs a fraction of a parse: no lexing, no source regions to compute.
  toml::table root = impl_->root;
  Reader r{impl_->path};
  for (const auto& o : overrides) apply_override(r, root, o);
  return text_as_run_of(impl_->text, impl_->path, overrides, root);
}

namespace {

/// A numeric array's elements as doubles (an integer converted, as the loader reads it into a
/// number list), or nullopt when an element is not a number.
std::optional<std::vector<double>> numbers_of(const toml::array& a) {
  std::vector<double> out;
  out.reserve(a.size());
  for (const auto& el : a) {
    if (const auto* f = el.as_floating_point()) {
      out.push_back(f->get());
    } else if (const auto* i = el.as_integer()) {
      out.push_back(static_cast<double>(i->get()));
    } else {
      return std::nullopt;
    }
  }
  return out;
}

std::optional<ParamValue> array_value(const toml::array& a) {
  if (auto numbers = numbers_of(a)) return ParamValue(std::move(*numbers));
  std::vector<std::string> strings;
  for (const auto& el : a) {
    if (const auto* s = el.as_string()) strings.push_back(s->get());
  }
  if (strings.size() == a.size()) return ParamValue(std::move(strings));
  std::vector<std::vector<double>> rows;
  for (const auto& el : a) {
    const auto* row = el.as_array();
    auto numbers = row == nullptr ? std::nullopt : numbers_of(*row);
    if (!numbers || (!rows.empty() && numbers->size() != rows.front().size())) return std::nullopt;
    rows.push_back(std::move(*numbers));
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(rows.front().size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < rows[i].size(); ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
    }
  }
  return ParamValue(std::move(m));
}

}  // namespace

std::optional<ParamValue> param_value_of(const toml::node& node) {
  if (const auto* f = node.as_floating_point()) return ParamValue(f->get());
  if (const auto* i = node.as_integer()) return ParamValue(i->get());
  if (const auto* b = node.as_boolean()) return ParamValue(b->get());
  if (const auto* s = node.as_string()) return ParamValue(s->get());
  if (const auto* a = node.as_array()) return array_value(*a);
  return std::nullopt;
}

ParameterSetting parse_setting(const std::string& override_text) {
  const auto eq = override_text.find('=');
  if (eq == std::string::npos) return {override_text, std::nullopt, override_text};
  const toml::table parsed = parse_override_value(override_text.substr(eq + 1));
  return {override_text.substr(0, eq), param_value_of(*parsed.get("v")), override_text};
}

namespace {

/// The declared parameter `key` of entry's type, or nullptr (`name` and `type` are not ones).
const ParamSpec* declared_param(const BlockEntry& entry, const std::string& key) {
  if (key == "name" || key == "type") return nullptr;
  const BlockRegistry::Entry* reg = BlockRegistry::instance().find(entry.type);
  return reg == nullptr ? nullptr : reg->description.find_param(key);
}

/// What parse_scenario does with an overridden block parameter: the node read by the block
/// reader and located at the override (read_blocks' r.at(value) for an overridden node).
/// The copy matters: like apply_override's insert_or_assign, it drops the source regions of
/// the value's elements, which messages about an element then (do not) show.
void set_block_param(BlockEntry& entry, const ParamSpec& spec, const std::string& key,
                     const toml::node& node, const SourceLocation& where) {
  toml::table holder;
  holder.insert_or_assign(key, node);
  const toml::node& value = *holder.get(key);
  Reader r{entry.where.file};
  r.located_at[&value] = where;
  entry.params.set(key, read_param(r, spec, value, entry.name), r.at(value));
}

}  // namespace

bool apply_parameter_override(BlockEntry& entry, const std::string& override_text) {
  const auto eq = override_text.find('=');
  const std::string path = override_text.substr(0, std::min(eq, override_text.size()));
  const auto target = split_target(path);
  if (eq == std::string::npos || !target || target->owner != entry.name) return false;
  const ParamSpec* spec = declared_param(entry, target->key);
  if (spec == nullptr) return false;
  const toml::table parsed = parse_override_value(override_text.substr(eq + 1));
  set_block_param(entry, *spec, target->key, *parsed.get("v"),
                  SourceLocation{"--set " + override_text, 0, 0});
  return true;
}

bool apply_parameter_value(BlockEntry& entry, const std::string& key, const ParamValue& value,
                           const SourceLocation& where) {
  const ParamSpec* spec = declared_param(entry, key);
  if (spec == nullptr) return false;
  const toml::table node = value_node(value);
  set_block_param(entry, *spec, key, *node.get("v"), where);
  return true;
}

std::string read_scenario_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ScenarioError(SourceLocation{path, 0, 0}, "cannot open the scenario file",
                        "check the path; scenarios/ holds the examples");
  }
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_scenario(read_scenario_file(path), path, overrides);
}

std::string default_output(const Scenario& sc) {
  if (!sc.log.file.empty()) return sc.log.file;
  std::string stem = sc.path;
  const auto slash = stem.find_last_of('/');
  if (slash != std::string::npos) stem = stem.substr(slash + 1);
  const auto dot = stem.find_last_of('.');
  if (dot != std::string::npos) stem = stem.substr(0, dot);
  return stem + ".h5";
}

}  // namespace piezosim
