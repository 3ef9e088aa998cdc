// The [tune] table and the --vary / --constraint texts; see tune_spec.hpp.
#include "framework/tune/tune_spec.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>

#include "framework/registry.hpp"
#include "framework/sweep/spec.hpp"  // exact_number_text
#include "framework/toml_reading.hpp"

namespace piezosim {

namespace {

using Reader = internal::TomlReader;
using internal::join;

const char* const kTuneHint =
    "[tune] holds minimize or maximize, vary, constraints, method, max_evals, xtol, threads "
    "(docs/tuning.md)";

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

/// `text` as a finite double, the whole of it; false otherwise.
bool read_number(const std::string& text, double& out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v)) return false;
  out = v;
  return true;
}

/// A TOML number (integer or float) as a double.
bool number_of(const toml::node& n, double& out) {
  if (const auto* f = n.as_floating_point()) {
    out = f->get();
    return std::isfinite(out);
  }
  if (const auto* i = n.as_integer()) {
    out = static_cast<double>(i->get());
    return true;
  }
  return false;
}

}  // namespace

std::string TuneConstraint::text() const {
  return metric + (at_most ? " <= " : " >= ") + exact_number_text(bound);
}

TuneVariable parse_vary(const std::string& text, const SourceLocation& where) {
  const auto eq = text.find('=');
  const auto colon = eq == std::string::npos ? std::string::npos : text.find(':', eq);
  TuneVariable v;
  v.where = where;
  if (eq == std::string::npos || colon == std::string::npos) {
    throw UserError(where, "'" + text + "' is not block.param=LO:HI",
                    "write e.g. --vary pid.kp=1e5:2e6");
  }
  v.name = trim(text.substr(0, eq));
  if (!split_target(v.name)) {
    throw UserError(where, "'" + v.name + "' is not a block.param name",
                    "write e.g. --vary pid.kp=1e5:2e6 (x_axis.pid.kp inside a subsystem)");
  }
  if (!read_number(text.substr(eq + 1, colon - eq - 1), v.lower) ||
      !read_number(text.substr(colon + 1), v.upper)) {
    throw UserError(where, "the bounds of '" + text + "' are not two finite numbers LO:HI",
                    "write e.g. --vary " + v.name + "=1e5:2e6");
  }
  return v;
}

TuneConstraint parse_constraint(const std::string& text, const SourceLocation& where) {
  TuneConstraint c;
  c.where = where;
  auto op = text.find("<=");
  c.at_most = true;
  if (op == std::string::npos) {
    op = text.find(">=");
    c.at_most = false;
  }
  if (op == std::string::npos) {
    throw UserError(where, "'" + text + "' is not METRIC<=VALUE or METRIC>=VALUE",
                    "write e.g. --constraint err.max_error<=5e-8");
  }
  c.metric = trim(text.substr(0, op));
  if (c.metric.empty() || !read_number(text.substr(op + 2), c.bound)) {
    throw UserError(where, "'" + text + "' is not METRIC<=VALUE or METRIC>=VALUE",
                    "write e.g. --constraint err.max_error<=5e-8 (a /metrics name, a number)");
  }
  return c;
}

TuneSpec parse_tune(const std::string& text, const std::string& path) {
  const Reader r{path, kTuneHint};
  const toml::table root = internal::parse_toml(text, path);
  TuneSpec spec;
  const toml::node* node = root.get("tune");
  if (node == nullptr) return spec;
  const auto* table = node->as_table();
  if (table == nullptr) r.fail(r.at(*node), "'tune' must be a table", "write it as [tune]");
  spec.has_table = true;
  spec.where = r.at(*table);
  static const std::vector<std::string> keys = {"minimize", "maximize",  "vary", "constraints",
                                                "method",   "max_evals", "xtol", "threads"};
  for (auto&& [key, node_value] : *table) {
    const toml::node& value = node_value;  // a plain reference: the lambdas below capture it
    const std::string k(key.str());
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
      const std::string near = nearest_name(k, keys);
      r.fail(r.at(key), "unknown key '" + k + "' in [tune]",
             (near.empty() ? std::string() : "did you mean '" + near + "'? ") + kTuneHint);
    }
    const auto string_of = [&]() {
      const auto* s = value.as_string();
      if (s == nullptr || s->get().empty()) {
        r.fail(r.at(value), "'" + k + "' must be a non-empty string, got " +
                                std::string(internal::toml_type_name(value)));
      }
      return s->get();
    };
    const auto integer_of = [&](std::int64_t lo, std::int64_t hi) {
      const auto* i = value.as_integer();
      if (i == nullptr || i->get() < lo || i->get() > hi) {
        r.fail(r.at(value), "'" + k + "' must be a whole number from " + std::to_string(lo) +
                                " to " + std::to_string(hi));
      }
      return static_cast<int>(i->get());
    };
    if (k == "minimize" || k == "maximize") {
      if (!spec.metric.empty()) {
        r.fail(r.at(key), "[tune] has both minimize and maximize", "keep one objective");
      }
      spec.metric = string_of();
      spec.maximize = k == "maximize";
    } else if (k == "method") {
      spec.method = string_of();
    } else if (k == "max_evals") {
      spec.max_evals = integer_of(1, 100000000);
    } else if (k == "threads") {
      spec.threads = integer_of(0, 4096);
    } else if (k == "xtol") {
      double x = 0.0;
      if (!number_of(value, x) || x < 0.0) {
        r.fail(r.at(value), "'xtol' must be a number >= 0", "write e.g. xtol = 1e-4");
      }
      spec.xtol = x;
    } else if (k == "constraints") {
      const auto* list = value.as_array();
      if (list == nullptr) {
        r.fail(r.at(value), "'constraints' must be a list of strings",
               "write e.g. constraints = [\"err.max_error <= 5e-8\"]");
      }
      for (const auto& item : *list) {
        const auto* s = item.as_string();
        if (s == nullptr) {
          r.fail(r.at(item), "a constraint must be a string METRIC<=VALUE",
                 "write e.g. constraints = [\"err.max_error <= 5e-8\"]");
        }
        spec.constraints.push_back(parse_constraint(s->get(), r.at(item)));
      }
    } else if (k == "vary") {
      const auto* vary = value.as_table();
      if (vary == nullptr) {
        r.fail(r.at(value), "'vary' must be a table of \"block.param\" = [LO, HI]",
               "write e.g. vary = { \"pid.kp\" = [1e5, 2e6] }");
      }
      for (auto&& [pkey, range] : *vary) {
        TuneVariable v;
        v.name = std::string(pkey.str());
        v.where = r.at(pkey);
        const auto* pair = range.as_array();
        if (pair == nullptr || pair->size() != 2 || !number_of(*pair->get(0), v.lower) ||
            !number_of(*pair->get(1), v.upper)) {
          r.fail(r.at(range), "'" + v.name + "' must be [LO, HI], two finite numbers",
                 "write e.g. \"" + v.name + "\" = [1e5, 2e6]");
        }
        spec.vary.push_back(v);
      }
    }
  }
  // TOML++ tables are sorted by key; keep the order written.
  std::stable_sort(spec.vary.begin(), spec.vary.end(),
                   [](const TuneVariable& a, const TuneVariable& b) {
                     return a.where.line != b.where.line ? a.where.line < b.where.line
                                                         : a.where.column < b.where.column;
                   });
  return spec;
}

void check_tune(TuneSpec& spec, const Scenario& base) {
  const SourceLocation where = spec.where.file.empty() ? SourceLocation{base.path} : spec.where;
  if (spec.metric.empty()) {
    throw UserError(where, "nothing to optimise",
                    "give --minimize METRIC or --maximize METRIC (a /metrics name such as "
                    "err.rms_error), or minimize = \"…\" in [tune]");
  }
  if (spec.vary.empty()) {
    throw UserError(where, "no parameter to vary",
                    "give --vary block.param=LO:HI, or vary = { \"block.param\" = [LO, HI] } in "
                    "[tune]");
  }
  check_tune_variables(spec, base);
}

void check_tune_variables(TuneSpec& spec, const Scenario& base) {
  std::set<std::string> seen;
  for (TuneVariable& v : spec.vary) {
    if (!seen.insert(v.name).second) {
      throw UserError(v.where, "'" + v.name + "' is varied twice", "keep one range per parameter");
    }
    if (!(v.lower < v.upper)) {
      throw UserError(v.where,
                      "the range of '" + v.name + "' is empty: LO must be below HI (" +
                          exact_number_text(v.lower) + ":" + exact_number_text(v.upper) + ")",
                      "write the lower bound first");
    }
    const auto target = split_target(v.name);
    const BlockEntry* block = target ? base.find_block(target->owner) : nullptr;
    if (block == nullptr) {
      std::vector<std::string> names;
      for (const auto& b : base.blocks) names.push_back(b.name);
      const std::string owner = target ? target->owner : v.name;
      const std::string near = nearest_name(owner, names);
      throw UserError(v.where, "'" + v.name + "': the scenario has no block named '" + owner + "'",
                      (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
                          "blocks: " + join(names));
    }
    const auto* reg = BlockRegistry::instance().find(block->type);
    const ParamSpec* ps = reg == nullptr ? nullptr : reg->description.find_param(target->key);
    if (ps == nullptr) {
      std::vector<std::string> valid;
      if (reg != nullptr) {
        for (const auto& q : reg->description.params) valid.push_back(q.name);
      }
      const std::string near = nearest_name(target->key, valid);
      throw UserError(v.where,
                      "'" + v.name + "': block '" + target->owner + "' (" + block->type +
                          ") has no parameter '" + target->key + "'",
                      (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
                          "`piezosim describe " + block->type + "` lists them");
    }
    if (ps->kind != ParamKind::kNumber) {
      throw UserError(
          v.where,
          "'" + v.name + "' is " + kind_name(ps->kind) + "; only a number parameter can be tuned",
          "vary a number parameter (`piezosim describe " + block->type + "`)");
    }
    v.unit = ps->unit == "1" ? std::string() : ps->unit;
  }
}

void check_tune_table(const Scenario& base) {
  TuneSpec spec = parse_tune(read_scenario_file(base.path), base.path);
  // Without an objective or a varied parameter the table is still valid: flags may give them.
  if (spec.has_table) check_tune_variables(spec, base);
}

std::vector<double> tune_start(const TuneSpec& spec, const Scenario& base) {
  std::vector<double> x;
  for (const TuneVariable& v : spec.vary) {
    double value = 0.5 * (v.lower + v.upper);
    const auto target = split_target(v.name);
    const BlockEntry* block = target ? base.find_block(target->owner) : nullptr;
    if (block != nullptr && block->params.has(target->key)) {
      value = block->params.number(target->key);
    }
    x.push_back(std::clamp(value, v.lower, v.upper));
  }
  return x;
}

}  // namespace piezosim
