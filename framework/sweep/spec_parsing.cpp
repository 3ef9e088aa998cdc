// Reading and expanding the [sweep] table (parse_sweep); spec.hpp describes the format.
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "framework/registry.hpp"
#include "framework/sweep/draws.hpp"
#include "framework/sweep/spec.hpp"
#include "framework/sweep/toml_text.hpp"
#include "framework/toml_param_value.hpp"
#include "framework/toml_reading.hpp"

namespace piezosim {

namespace {

using internal::as_number;
using internal::join;
using internal::toml_quote;
using internal::toml_type_name;

}  // namespace

namespace {

/// The [sweep] reader (its default hint: the page that documents [sweep]).
struct Reader : internal::TomlReader {
  explicit Reader(std::string p) : TomlReader{std::move(p), "docs/sweeps.md describes [sweep]"} {}
};

const char* kRangeHint =
    "write a list of values, { linspace = [first, last, n] }, { logspace = [first, last, n] }, "
    "or, with mode = \"monte_carlo\", { normal = [mean, sd] } or { uniform = [lo, hi] }";

/// An array value as TOML text (numbers exactly), for parameters that take lists or matrices.
std::string array_text(const Reader& r, const toml::array& a, const std::string& key) {
  std::string s = "[";
  bool first = true;
  for (const auto& el : a) {
    if (!first) s += ", ";
    first = false;
    if (const auto* f = el.as_floating_point()) {
      if (!std::isfinite(f->get())) r.fail(r.at(el), "'" + key + "': values must be finite");
      s += exact_number_text(f->get());
    } else if (const auto* i = el.as_integer()) {
      s += std::to_string(i->get());
    } else if (const auto* b = el.as_boolean()) {
      s += b->get() ? "true" : "false";
    } else if (const auto* str = el.as_string()) {
      s += toml_quote(str->get());
    } else if (const auto* sub = el.as_array()) {
      s += array_text(r, *sub, key);
    } else {
      r.fail(r.at(el),
             "'" + key + "': a value inside a list cannot be " + std::string(toml_type_name(el)));
    }
  }
  return s + "]";
}

SweepValue list_value(const Reader& r, const toml::node& el, const std::string& key) {
  SweepValue v;
  if (const auto* f = el.as_floating_point()) {
    if (!std::isfinite(f->get())) {
      r.fail(r.at(el), "'" + key + "': values must be finite numbers", "write a finite value");
    }
    return SweepValue::of(f->get());
  }
  if (const auto* i = el.as_integer()) return SweepValue::of_integer(i->get());
  if (const auto* b = el.as_boolean()) {
    v.kind = SweepValue::Kind::kBool;
    v.integer = b->get() ? 1 : 0;
    v.number = static_cast<double>(v.integer);
    return v;
  }
  if (const auto* s = el.as_string()) {
    v.kind = SweepValue::Kind::kString;
    v.text = s->get();
    return v;
  }
  if (const auto* a = el.as_array()) {
    v.kind = SweepValue::Kind::kOther;
    v.text = array_text(r, *a, key);
    if (auto list = param_value_of(*a)) v.list = std::make_shared<const ParamValue>(*list);
    v.number = std::numeric_limits<double>::quiet_NaN();
    return v;
  }
  r.fail(r.at(el), "'" + key + "': a swept value cannot be " + std::string(toml_type_name(el)),
         "values are numbers, strings, booleans or lists (for list and matrix parameters)");
}

/// Whether two values can share one summary column.
bool same_family(const SweepValue& a, const SweepValue& b) {
  const auto numeric = [](const SweepValue& v) {
    return v.kind == SweepValue::Kind::kNumber || v.kind == SweepValue::Kind::kInteger;
  };
  return (numeric(a) && numeric(b)) || a.kind == b.kind;
}

const char* family_name(const SweepValue& v) {
  switch (v.kind) {
    case SweepValue::Kind::kNumber:
    case SweepValue::Kind::kInteger:
      return "a number";
    case SweepValue::Kind::kBool:
      return "a boolean";
    case SweepValue::Kind::kString:
      return "a string";
    case SweepValue::Kind::kOther:
      return "a list";
  }
  return "a value";
}

/// What one key asks for, before expansion.
struct ParamRequest {
  SweepParameter param;
  enum class Kind { kList, kNormal, kUniform } kind = Kind::kList;
  std::vector<SweepValue> list;  ///< kList (also linspace/logspace, expanded)
  double a = 0, b = 0;           ///< normal: mean, sd; uniform: lo, hi
  const toml::node* node = nullptr;
  std::pair<std::uint32_t, std::uint32_t> order;  ///< source position of the key
};

bool is_range_table(const toml::table& t) {
  for (auto&& [k, v] : t) {
    (void)v;
    const std::string s(k.str());
    if (s == "linspace" || s == "logspace" || s == "normal" || s == "uniform") return true;
  }
  return false;
}

/// Numbers of a range array: exactly `count` of them, the last (when `last_is_count`) a
/// positive whole number.
std::vector<double> range_numbers(const Reader& r, const toml::node& n, const std::string& what,
                                  std::size_t count, const std::string& shape) {
  const auto* a = n.as_array();
  if (a == nullptr || a->size() != count) {
    r.fail(r.at(n),
           what + " must be " + shape + ", got " +
               (a == nullptr ? std::string(toml_type_name(n))
                             : "a list of " + std::to_string(a->size())),
           kRangeHint);
  }
  std::vector<double> out;
  for (const auto& el : *a) {
    const auto v = as_number(el);
    if (!v) {
      r.fail(r.at(el), what + " must hold numbers, got " + std::string(toml_type_name(el)),
             "write " + shape);
    }
    if (!std::isfinite(*v)) r.fail(r.at(el), what + " must hold finite numbers");
    out.push_back(*v);
  }
  return out;
}

/// A count as written, for messages: "1000000000000", "a float (1e+12)", "a string".
std::string requested_count_text(const toml::node& n) {
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* f = n.as_floating_point()) {
    std::ostringstream os;
    os << f->get();
    return "a float (" + os.str() + ")";
  }
  return std::string(toml_type_name(n));
}

std::size_t range_count(const Reader& r, const toml::array& a, const std::string& what) {
  const toml::node& n = *a.get(2);
  const auto* i = n.as_integer();
  if (i == nullptr) {
    r.fail(r.at(n),
           what + ": the count n must be a whole number, got " + requested_count_text(n) +
               " (at most " + std::to_string(kMaxSweepRuns) + ")",
           "write it without a decimal point, e.g. [1e5, 3e5, 8]");
  }
  if (i->get() < 1 || static_cast<std::uint64_t>(i->get()) > kMaxSweepRuns) {
    r.fail(r.at(n), what + ": the count n must be between 1 and " + std::to_string(kMaxSweepRuns) +
                        ", got " + std::to_string(i->get()));
  }
  return static_cast<std::size_t>(i->get());
}

ParamRequest read_request(const Reader& r, const std::string& name, const toml::key& key,
                          const toml::node& node, SweepSpec::Mode mode) {
  ParamRequest req;
  req.param.name = name;
  req.param.where = r.at(key);
  req.node = &node;
  req.order = {key.source().begin.line, key.source().begin.column};
  const std::string what = "'" + name + "'";
  const bool mc = mode == SweepSpec::Mode::kMonteCarlo;

  if (const auto* a = node.as_array()) {
    if (mc) {
      r.fail(r.at(node), what + ": mode = \"monte_carlo\" draws every parameter at random",
             "write { normal = [mean, sd] } or { uniform = [lo, hi] }, or use mode = \"grid\" "
             "or \"zip\" for lists");
    }
    if (a->empty()) r.fail(r.at(node), what + " has an empty list of values", kRangeHint);
    for (const auto& el : *a) {
      SweepValue v = list_value(r, el, name);
      if (!req.list.empty() && !same_family(req.list.front(), v)) {
        r.fail(r.at(el),
               what + ": this value is " + std::string(family_name(v)) + ", the first one is " +
                   family_name(req.list.front()),
               "every value of one parameter must be of the same kind");
      }
      req.list.push_back(std::move(v));
    }
    req.param.how = "a list of " + std::to_string(req.list.size());
    return req;
  }
  const auto* t = node.as_table();
  if (t == nullptr) {
    r.fail(r.at(node),
           what + " must be a list of values or a range, got " + std::string(toml_type_name(node)),
           std::string(kRangeHint) + "; a fixed value belongs in the block (or --set)");
  }
  if (t->size() != 1) {
    r.fail(r.at(node), what + " must hold exactly one of linspace, logspace, normal, uniform",
           kRangeHint);
  }
  const auto first_entry = t->begin();
  const toml::key& rkey = first_entry->first;
  const toml::node& rnode = first_entry->second;
  const std::string kind(rkey.str());
  const std::string rwhat = what + " " + kind;
  if (kind == "linspace" || kind == "logspace") {
    if (mc) {
      r.fail(r.at(rkey), rwhat + ": mode = \"monte_carlo\" draws every parameter at random",
             "write { normal = [mean, sd] } or { uniform = [lo, hi] }, or set mode = \"grid\"");
    }
    const auto v = range_numbers(r, rnode, rwhat, 3, "[first, last, n]");
    const std::size_t n = range_count(r, *rnode.as_array(), rwhat);
    const double first = v[0];
    const double last = v[1];
    if (kind == "logspace") {
      if (first == 0.0 || last == 0.0 || (first < 0) != (last < 0)) {
        r.fail(r.at(rnode), rwhat + " needs first and last of the same sign and not 0",
               "logspace takes the values themselves, not exponents: logspace = [1e5, 1e7, 3] "
               "gives 1e5, 1e6, 1e7");
      }
    }
    for (std::size_t k = 0; k < n; ++k) {
      double x = first;
      if (k + 1 == n && n > 1) {
        x = last;  // the end points are exact
      } else if (k > 0) {
        const double f = static_cast<double>(k) / static_cast<double>(n - 1);
        x = kind == "linspace" ? first + (last - first) * f : first * std::pow(last / first, f);
      }
      req.list.push_back(SweepValue::of(x));
    }
    std::ostringstream os;
    os << kind << " [" << exact_number_text(first) << ", " << exact_number_text(last) << ", " << n
       << "]";
    req.param.how = os.str();
    return req;
  }
  if (kind == "normal" || kind == "uniform") {
    if (!mc) {
      r.fail(r.at(rkey), rwhat + " draws values at random, which needs mode = \"monte_carlo\"",
             "add `mode = \"monte_carlo\"`, `runs = 100` and `seed = 1` to [sweep]");
    }
    const auto v = range_numbers(r, rnode, rwhat, 2, kind == "normal" ? "[mean, sd]" : "[lo, hi]");
    req.a = v[0];
    req.b = v[1];
    if (kind == "normal" && req.b < 0) {
      r.fail(r.at(rnode), rwhat + ": the standard deviation must not be negative",
             "write { normal = [mean, sd] } with sd >= 0");
    }
    if (kind == "uniform" && req.b < req.a) {
      r.fail(r.at(rnode), rwhat + ": lo must not exceed hi", "write { uniform = [lo, hi] }");
    }
    req.kind = kind == "normal" ? ParamRequest::Kind::kNormal : ParamRequest::Kind::kUniform;
    req.param.how = kind + " [" + exact_number_text(req.a) + ", " + exact_number_text(req.b) + "]";
    return req;
  }
  r.fail(r.at(rkey), what + ": unknown range '" + kind + "'",
         (nearest_name(kind, {"linspace", "logspace", "normal", "uniform"}).empty()
              ? std::string()
              : "did you mean '" +
                    nearest_name(kind, {"linspace", "logspace", "normal", "uniform"}) + "'? ") +
             kRangeHint);
}

/// Checks "block.param" against the scenario; returns the parameter's unit and sets
/// p.file_folder for a file-path parameter.
std::string check_target(const Reader& r, SweepParameter& p, const Scenario& base) {
  const ParameterTarget target = *split_target(p.name);  // parse_sweep checked the key
  const std::string& owner = target.owner;
  const std::string& key = target.key;
  if (is_section_name(owner)) {
    if (base.find_block(owner) == nullptr) {
      return owner == "simulation" && key == "t_end" ? "s" : "";
    }
  }
  const BlockEntry* block = base.find_block(owner);
  if (block == nullptr) {
    std::vector<std::string> names;
    for (const auto& b : base.blocks) names.push_back(b.name);
    const std::string near = nearest_name(owner, names);
    r.fail(p.where, "'" + p.name + "': the scenario has no block named '" + owner + "'",
           (near.empty() ? std::string() : "did you mean '" + near + "." + key + "'? ") +
               "blocks: " + join(names) + " (or simulation, solver, log)");
  }
  if (key == "name" || key == "type") {
    r.fail(p.where, "'" + p.name + "': a block's " + key + " cannot be swept",
           "sweep its parameters; write one scenario per block type");
  }
  const auto* reg = BlockRegistry::instance().find(block->type);
  if (reg == nullptr) return "";
  const ParamSpec* spec = reg->description.find_param(key);
  if (spec == nullptr) {
    std::vector<std::string> valid;
    for (const auto& q : reg->description.params) valid.push_back(q.name);
    const std::string near = nearest_name(key, valid);
    r.fail(p.where,
           "'" + p.name + "': block '" + owner + "' (" + block->type + ") has no parameter '" +
               key + "'",
           (near.empty() ? std::string() : "did you mean '" + owner + "." + near + "'? ") +
               (valid.empty() ? std::string("this type has no parameters")
                              : "parameters: " + join(valid)) +
               "; `piezosim describe " + block->type + "` documents them");
  }
  if (spec->is_file_path) p.file_folder = std::filesystem::path(r.path).parent_path().string();
  return spec->unit == "1" ? std::string() : spec->unit;
}

}  // namespace

SweepSpec parse_sweep(const std::string& text, const std::string& path, const Scenario* base) {
  const Reader r{path};
  const toml::table root = internal::parse_toml(text, path);
  const toml::node* node = root.get("sweep");
  if (node == nullptr) {
    r.fail(SourceLocation{path, 0, 0}, "the scenario has no [sweep] table",
           "add\n    [sweep]\n    \"pid.kp\" = [1e5, 2e5, 3e5]\n  (docs/sweeps.md)");
  }
  const auto* table = node->as_table();
  if (table == nullptr) r.fail(r.at(*node), "'sweep' must be a table", "write it as [sweep]");

  SweepSpec spec;
  spec.where = r.at(*table);
  const toml::node* mode_node = nullptr;
  const toml::node* runs_node = nullptr;
  const toml::node* seed_node = nullptr;
  struct Pending {
    std::string name;
    const toml::key* key;
    const toml::node* value;
  };
  std::vector<Pending> pending;
  for (auto&& [key, value] : *table) {
    const std::string k(key.str());
    if (k == "mode") {
      mode_node = &value;
    } else if (k == "runs") {
      runs_node = &value;
    } else if (k == "seed") {
      seed_node = &value;
    } else if (k.find('.') == std::string::npos && value.is_table() &&
               !is_range_table(*value.as_table())) {
      // An unquoted dotted key, pid.kp = …, is a table pid holding kp.
      for (auto&& [sub, subvalue] : *value.as_table()) {
        const std::string s(sub.str());
        if (subvalue.is_table() && !is_range_table(*subvalue.as_table())) {
          r.fail(r.at(sub), "'" + k + "." + s + "' is not \"block.param\"",
                 "a swept key names one parameter: \"block.param\"");
        }
        pending.push_back({k + "." + s, &sub, &subvalue});
      }
    } else {
      pending.push_back({k, &key, &value});
    }
  }

  if (mode_node != nullptr) {
    const auto* s = mode_node->as_string();
    static const std::vector<std::string> modes = {"grid", "zip", "monte_carlo"};
    const std::string m = s != nullptr ? s->get() : std::string();
    if (m == "grid") {
      spec.mode = SweepSpec::Mode::kGrid;
    } else if (m == "zip") {
      spec.mode = SweepSpec::Mode::kZip;
    } else if (m == "monte_carlo") {
      spec.mode = SweepSpec::Mode::kMonteCarlo;
    } else {
      const std::string near = nearest_name(m, modes);
      r.fail(r.at(*mode_node),
             s == nullptr
                 ? "'mode' must be a string, got " + std::string(toml_type_name(*mode_node))
                 : "unknown sweep mode '" + m + "'",
             (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
                 "modes: \"grid\" (every combination), \"zip\" (the lists side by side), "
                 "\"monte_carlo\" (random draws; with runs and seed)");
    }
  }
  const bool mc = spec.mode == SweepSpec::Mode::kMonteCarlo;
  std::size_t mc_runs = 0;
  if (runs_node != nullptr) {
    if (!mc) {
      r.fail(r.at(*runs_node), "'runs' applies only to mode = \"monte_carlo\"",
             "a grid has as many runs as the product of its list lengths, a zip as its lists");
    }
    const auto* i = runs_node->as_integer();
    if (i == nullptr || i->get() < 1 || static_cast<std::uint64_t>(i->get()) > kMaxSweepRuns) {
      r.fail(r.at(*runs_node),
             "'runs' must be a whole number from 1 to " + std::to_string(kMaxSweepRuns) + ", got " +
                 requested_count_text(*runs_node),
             "write e.g. runs = 100");
    }
    mc_runs = static_cast<std::size_t>(i->get());
  }
  if (seed_node != nullptr) {
    if (!mc) {
      r.fail(r.at(*seed_node), "'seed' applies only to mode = \"monte_carlo\"",
             "grid and zip sweeps are not random; remove it");
    }
    const auto* i = seed_node->as_integer();
    if (i == nullptr || i->get() < 0) {
      r.fail(r.at(*seed_node), "'seed' must be a whole number >= 0", "write e.g. seed = 1");
    }
    spec.seed = static_cast<std::uint64_t>(i->get());
  }
  if (mc && runs_node == nullptr) {
    r.fail(spec.where, "mode = \"monte_carlo\" needs 'runs', the number of draws",
           "add `runs = 100` (and `seed = 1` to choose the sample) to [sweep]");
  }

  std::vector<ParamRequest> requests;
  std::set<std::string> names;
  for (const auto& p : pending) {
    if (!split_target(p.name)) {
      static const std::vector<std::string> options = {"mode", "runs", "seed"};
      const std::string near = nearest_name(p.name, options);
      r.fail(r.at(*p.key), "unknown key '" + p.name + "' in [sweep]",
             (near.empty() ? std::string() : "did you mean '" + near + "'? ") +
                 "[sweep] holds mode, runs, seed and \"block.param\" keys (quoted), e.g. "
                 "\"pid.kp\" = [1e5, 2e5]");
    }
    requests.push_back(read_request(r, p.name, *p.key, *p.value, spec.mode));
  }
  if (requests.empty()) {
    r.fail(spec.where, "[sweep] names no parameter to sweep",
           "add e.g. \"pid.kp\" = { linspace = [1e5, 3e5, 8] }");
  }
  // TOML++ tables are sorted by key; the written order decides the grid order.
  std::stable_sort(requests.begin(), requests.end(),
                   [](const ParamRequest& a, const ParamRequest& b) { return a.order < b.order; });
  for (auto& q : requests) {
    if (!names.insert(q.param.name).second) {
      r.fail(q.param.where, "'" + q.param.name + "' is swept twice",
             "keep one entry per parameter");
    }
    if (base != nullptr) q.param.unit = check_target(r, q.param, *base);
    spec.parameters.push_back(q.param);
  }

  const std::size_t np = requests.size();
  switch (spec.mode) {
    case SweepSpec::Mode::kGrid: {
      std::size_t total = 1;
      for (const auto& q : requests) {
        if (total > kMaxSweepRuns / q.list.size()) {
          // The requested size in the message, as the product of the list lengths (a double:
          // the product itself may not fit an integer).
          double requested = 1.0;
          std::string factors;
          for (const auto& p : requests) {
            requested *= static_cast<double>(p.list.size());
            factors += (factors.empty() ? "" : " × ") + std::to_string(p.list.size());
          }
          std::ostringstream os;
          os << requested;
          r.fail(spec.where,
                 "the grid has more than " + std::to_string(kMaxSweepRuns) + " runs: " + factors +
                     " = " + os.str() + " runs, the limit is " + std::to_string(kMaxSweepRuns),
                 "sweep fewer values, split the sweep (fix a parameter with --set in each part), "
                 "or use mode = \"zip\" or \"monte_carlo\"");
        }
        total *= q.list.size();
      }
      spec.values.assign(total, std::vector<SweepValue>(np));
      for (std::size_t i = 0; i < total; ++i) {
        std::size_t rest = i;
        for (std::size_t j = np; j-- > 0;) {  // the last parameter varies fastest
          spec.values[i][j] = requests[j].list[rest % requests[j].list.size()];
          rest /= requests[j].list.size();
        }
      }
      break;
    }
    case SweepSpec::Mode::kZip: {
      const std::size_t n = requests.front().list.size();
      for (const auto& q : requests) {
        if (q.list.size() != n) {
          r.fail(q.param.where,
                 "'" + q.param.name + "' has " + std::to_string(q.list.size()) + " values but '" +
                     requests.front().param.name + "' has " + std::to_string(n),
                 "mode = \"zip\" pairs the lists one to one: give them the same length, or use "
                 "mode = \"grid\" for every combination");
        }
      }
      spec.values.assign(n, std::vector<SweepValue>(np));
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < np; ++j) spec.values[i][j] = requests[j].list[i];
      }
      break;
    }
    case SweepSpec::Mode::kMonteCarlo: {
      spec.values.assign(mc_runs, std::vector<SweepValue>(np));
      for (std::size_t i = 0; i < mc_runs; ++i) {
        for (std::size_t j = 0; j < np; ++j) {
          const auto& q = requests[j];
          const double x = q.kind == ParamRequest::Kind::kNormal
                               ? sweep_random::normal(spec.seed, q.param.name, i, q.a, q.b)
                               : sweep_random::uniform(spec.seed, q.param.name, i, q.a, q.b);
          spec.values[i][j] = SweepValue::of(x);
        }
      }
      break;
    }
  }
  return spec;
}

}  // namespace piezosim
