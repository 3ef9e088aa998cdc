// Parameter sweeps; see sweep.hpp for the format, the output layout and the threading contract.
#include "framework/sweep.hpp"

#include <hdf5.h>
#include <toml++/toml.h>

#include <Eigen/Core>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/registry.hpp"
#include "framework/toml_reading.hpp"
#include "output/hdf5_handle.hpp"

namespace piezosim {

// =============================================================================================
// Values

std::string exact_number_text(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  std::string s(buf, res.ptr);
  // A float stays a float in TOML ("300.0", not the integer "300"), as Python's repr writes it.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

namespace {

using internal::as_number;
using internal::join;
using internal::toml_type_name;

std::string toml_quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace

SweepValue SweepValue::of(double v) {
  SweepValue s;
  s.kind = Kind::kNumber;
  s.number = v;
  return s;
}

SweepValue SweepValue::of_integer(std::int64_t v) {
  SweepValue s;
  s.kind = Kind::kInteger;
  s.integer = v;
  s.number = static_cast<double>(v);
  return s;
}

std::string SweepValue::toml() const {
  switch (kind) {
    case Kind::kNumber:
      return exact_number_text(number);
    case Kind::kInteger:
      return std::to_string(integer);
    case Kind::kBool:
      return integer != 0 ? "true" : "false";
    case Kind::kString:
      return toml_quote(text);
    case Kind::kOther:
      return text;
  }
  return text;
}

std::string SweepValue::display() const { return kind == Kind::kString ? text : toml(); }

bool SweepValue::operator==(const SweepValue& o) const {
  if (kind != o.kind) return false;
  switch (kind) {
    case Kind::kNumber:
      return std::memcmp(&number, &o.number, sizeof number) == 0;
    case Kind::kInteger:
    case Kind::kBool:
      return integer == o.integer;
    default:
      return text == o.text;
  }
}

std::vector<std::string> SweepSpec::overrides(std::size_t i) const {
  std::vector<std::string> out;
  out.reserve(parameters.size());
  for (std::size_t j = 0; j < parameters.size(); ++j) {
    const SweepParameter& p = parameters[j];
    const SweepValue& v = values[i][j];
    // Overrides are read like --set (from the current directory); a path written in the
    // scenario's [sweep] is the scenario's, like one written in the block.
    if (!p.file_folder.empty() && v.kind == SweepValue::Kind::kString && !v.text.empty() &&
        std::filesystem::path(v.text).is_relative()) {
      SweepValue resolved = v;
      resolved.text = (std::filesystem::path(p.file_folder) / v.text).lexically_normal().string();
      out.push_back(p.name + "=" + resolved.toml());
      continue;
    }
    out.push_back(p.name + "=" + v.toml());
  }
  return out;
}

const char* mode_name(SweepSpec::Mode mode) {
  switch (mode) {
    case SweepSpec::Mode::kGrid:
      return "grid";
    case SweepSpec::Mode::kZip:
      return "zip";
    case SweepSpec::Mode::kMonteCarlo:
      return "monte_carlo";
  }
  return "grid";
}

// =============================================================================================
// Random draws

namespace sweep_random {

std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

namespace {
constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ULL;  // SplitMix64's increment

/// SplitMix64 (Steele, Lea, Flood 2014): a 64-bit state advanced by kGamma, output mix(state).
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() { return mix(state += kGamma); }
  /// Top 53 bits as a double in [0, 1): exact.
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}
}  // namespace

std::uint64_t stream_seed(std::uint64_t seed, const std::string& name, std::uint64_t run) {
  return mix(mix(seed + kGamma) ^ fnv1a(name)) + mix(run * kGamma + 1);
}

double portable_log(double x) {
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF  // a fused multiply-add would change the last bits per platform
#endif
  // x = m·2^e with m in [√½, √2), r = (m − 1)/(m + 1), |r| ≤ 0.1716: ln m = 2 atanh r =
  // 2(r + r³/3 + r⁵/5 + …); r²⁴ < 1e-18, so 13 terms suffice. frexp and the scaling are exact.
  int e = 0;
  double m = std::frexp(x, &e);
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    --e;
  }
  const double r = (m - 1.0) / (m + 1.0);
  const double r2 = r * r;
  double p = 1.0 / 25.0;
  for (int k = 11; k >= 0; --k) p = p * r2 + 1.0 / static_cast<double>(2 * k + 1);
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // fdlibm's split of ln 2
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double de = static_cast<double>(e);
  return de * kLn2Hi + (de * kLn2Lo + 2.0 * r * p);
}

double uniform(std::uint64_t seed, const std::string& name, std::uint64_t run, double lo,
               double hi) {
  SplitMix64 g{stream_seed(seed, name, run)};
  return lo + (hi - lo) * g.unit();
}

double normal(std::uint64_t seed, const std::string& name, std::uint64_t run, double mean,
              double sd) {
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif
  SplitMix64 g{stream_seed(seed, name, run)};
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {                         // a point uniform in the unit disc (accepted with probability π/4)
    u = 2.0 * g.unit() - 1.0;  // exact
    v = 2.0 * g.unit() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * portable_log(s) / s);  // sqrt is correctly rounded (IEEE)
  return mean + sd * (u * f);
}

}  // namespace sweep_random

// =============================================================================================
// Parsing [sweep]

namespace {

struct Reader {
  std::string path;
  SourceLocation at(const toml::node& n) const {
    return SourceLocation{path, n.source().begin.line, n.source().begin.column};
  }
  SourceLocation at(const toml::key& k) const {
    return SourceLocation{path, k.source().begin.line, k.source().begin.column};
  }
  [[noreturn]] void fail(const SourceLocation& where, const std::string& what,
                         const std::string& hint = {}) const {
    throw ScenarioError(where, what, hint.empty() ? "docs/sweeps.md describes [sweep]" : hint);
  }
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

std::size_t range_count(const Reader& r, const toml::array& a, const std::string& what) {
  const toml::node& n = *a.get(2);
  const auto* i = n.as_integer();
  if (i == nullptr) {
    r.fail(r.at(n),
           what + ": the count n must be a whole number, got " + std::string(toml_type_name(n)),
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
  const auto dot = p.name.find('.');
  const std::string owner = p.name.substr(0, dot);
  const std::string key = p.name.substr(dot + 1);
  if (owner == "simulation" || owner == "solver" || owner == "log") {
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
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw ScenarioError(SourceLocation{path, src.begin.line, src.begin.column},
                        "TOML syntax: " + std::string(e.description()),
                        "see https://toml.io for the syntax; strings need double quotes");
  }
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
             "'runs' must be a whole number from 1 to " + std::to_string(kMaxSweepRuns) +
                 (i == nullptr ? ", got " + std::string(toml_type_name(*runs_node))
                               : ", got " + std::to_string(i->get())),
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
    const auto dot = p.name.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == p.name.size() ||
        p.name.find('.', dot + 1) != std::string::npos) {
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
          r.fail(spec.where, "the grid has more than " + std::to_string(kMaxSweepRuns) + " runs",
                 "sweep fewer values, or use mode = \"zip\" or \"monte_carlo\"");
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

// =============================================================================================
// Planning

std::vector<std::string> SweepPlan::run_overrides(std::size_t i) const {
  std::vector<std::string> out = sets;
  for (auto& o : spec.overrides(i)) out.push_back(std::move(o));
  return out;
}

SweepPlan plan_sweep(const std::string& text, const std::string& path,
                     const std::vector<std::string>& sets) {
  SweepPlan p;
  p.text = text;
  p.path = path;
  p.sets = sets;
  p.base = parse_scenario(text, path, sets);
  p.spec = parse_sweep(text, path, &p.base);
  for (const auto& s : sets) {
    const std::string key = s.substr(0, s.find('='));
    for (const auto& q : p.spec.parameters) {
      if (q.name == key) {
        throw ScenarioError(q.where, "'" + key + "' is swept and also set by --set " + s,
                            "drop the --set, or the key from [sweep]");
      }
    }
  }
  // The first combination must be a valid scenario: an error there (a misspelt solver key, a
  // value of the wrong kind) would be the same in every run. Later combinations that are not
  // valid (a value out of range) become runs with status "invalid".
  const auto overrides = p.run_overrides(0);
  try {
    const Scenario sc = parse_scenario(text, path, overrides);
    auto diagram = Diagram::build(sc);
    Simulator sim(*diagram, sc);
  } catch (const UserError& e) {
    throw ScenarioError(
        e.where(), "run 0 of the sweep (" + join(p.spec.overrides(0), " ") + "): " + e.message(),
        e.hint());
  }
  return p;
}

SweepPlan load_sweep(const std::string& path, const std::vector<std::string>& sets) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ScenarioError(SourceLocation{path, 0, 0}, "cannot open the scenario file",
                        "check the path; scenarios/ holds the examples");
  }
  std::ostringstream os;
  os << in.rdbuf();
  return plan_sweep(os.str(), path, sets);
}

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kInvalid:
      return "invalid";
    case RunStatus::kInterrupted:
      return "interrupted";
    case RunStatus::kNotRun:
      return "not run";
  }
  return "not run";
}

// =============================================================================================
// HDF5 helpers (every call under hdf5_mutex())

std::mutex& hdf5_mutex() {
  static std::mutex m;
  return m;
}

bool hdf5_is_threadsafe() {
  static const bool safe = [] {
    // For tests of the serialised path: behave as with a libhdf5 that is not thread-safe.
    if (const char* v = std::getenv("PIEZOSIM_HDF5_ASSUME_UNSAFE"); v != nullptr && *v == '1') {
      return false;
    }
    hbool_t ts = 0;
    return H5is_library_threadsafe(&ts) >= 0 && ts != 0;
  }();
  return safe;
}

namespace {

static_assert(std::is_same_v<hid_t, std::int64_t>, "H5Id assumes hid_t is int64_t");

[[noreturn]] void h5fail(const std::string& file, const std::string& what) {
  H5Eclear2(H5E_DEFAULT);
  throw Error("HDF5 file '" + file + "': " + what);
}

H5Id h5own(hid_t id, H5Id::CloseFn close, const std::string& file, const std::string& what) {
  if (id < 0) h5fail(file, what);
  return H5Id(id, close);
}

void h5check(herr_t status, const std::string& file, const std::string& what) {
  if (status < 0) h5fail(file, what);
}

/// A UTF-8 string type: variable-length (size 0), or fixed-length of `size` bytes.
H5Id utf8_type(const std::string& file, std::size_t size = 0) {
  H5Id t = h5own(H5Tcopy(H5T_C_S1), H5Tclose, file, "cannot create a string type");
  h5check(H5Tset_size(t.get(), size == 0 ? H5T_VARIABLE : size), file, "cannot size a string type");
  h5check(H5Tset_cset(t.get(), H5T_CSET_UTF8), file, "cannot set a string type's encoding");
  return t;
}

H5Id untimed(hid_t cls, const std::string& file) {
  H5Id p = h5own(H5Pcreate(cls), H5Pclose, file, "cannot create a property list");
  h5check(H5Pset_obj_track_times(p.get(), false), file, "cannot disable time tracking");
  return p;
}

H5Id ordered_gcpl(const std::string& file) {
  H5Id p = untimed(H5P_GROUP_CREATE, file);
  h5check(H5Pset_link_creation_order(p.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), file,
          "cannot track link order");
  return p;
}

void attr_string(hid_t obj, const std::string& name, const std::string& value,
                 const std::string& file) {
  H5Id type = utf8_type(file);
  H5Id space = h5own(H5Screate(H5S_SCALAR), H5Sclose, file, "cannot create a dataspace");
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  H5Id a = h5own(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose, file, "cannot create attribute '" + name + "'");
  const char* p = value.c_str();
  h5check(H5Awrite(a.get(), type.get(), &p), file, "cannot write attribute '" + name + "'");
}

void attr_strings(hid_t obj, const std::string& name, const std::vector<std::string>& values,
                  const std::string& file) {
  H5Id type = utf8_type(file);
  const hsize_t n[1] = {values.size()};
  H5Id space = h5own(H5Screate_simple(1, n, nullptr), H5Sclose, file, "cannot create a dataspace");
  H5Id a = h5own(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose, file, "cannot create attribute '" + name + "'");
  std::vector<const char*> p;
  for (const auto& v : values) p.push_back(v.c_str());
  if (!p.empty()) {
    h5check(H5Awrite(a.get(), type.get(), p.data()), file, "cannot write attribute '" + name + "'");
  }
}

void attr_double(hid_t obj, const std::string& name, double v, const std::string& file) {
  H5Id space = h5own(H5Screate(H5S_SCALAR), H5Sclose, file, "cannot create a dataspace");
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  H5Id a =
      h5own(H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
            H5Aclose, file, "cannot create attribute '" + name + "'");
  h5check(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &v), file, "cannot write attribute '" + name + "'");
}

void attr_int(hid_t obj, const std::string& name, std::int64_t v, const std::string& file) {
  H5Id space = h5own(H5Screate(H5S_SCALAR), H5Sclose, file, "cannot create a dataspace");
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  H5Id a =
      h5own(H5Acreate2(obj, name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
            H5Aclose, file, "cannot create attribute '" + name + "'");
  h5check(H5Awrite(a.get(), H5T_NATIVE_INT64, &v), file, "cannot write attribute '" + name + "'");
}

void attr_meta(hid_t obj, const std::string& name, const MetaValue& v, const std::string& file) {
  switch (v.kind) {
    case MetaValue::Kind::kNumber:
      attr_double(obj, name, v.number, file);
      break;
    case MetaValue::Kind::kInteger:
      attr_int(obj, name, v.integer, file);
      break;
    case MetaValue::Kind::kString:
      attr_string(obj, name, v.text, file);
      break;
  }
}

void attr_value(hid_t obj, const std::string& name, const SweepValue& v, const std::string& file) {
  switch (v.kind) {
    case SweepValue::Kind::kNumber:
      attr_double(obj, name, v.number, file);
      break;
    case SweepValue::Kind::kInteger:
    case SweepValue::Kind::kBool:
      attr_int(obj, name, v.integer, file);
      break;
    default:
      attr_string(obj, name, v.display(), file);
      break;
  }
}

/// Root attributes of a run file: its index and its parameter values.
void write_run_attributes(const std::string& file, std::size_t index, const SweepSpec& spec) {
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  H5Id f = h5own(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, file,
                 "cannot reopen the run file");
  attr_int(f.get(), "sweep_index", static_cast<std::int64_t>(index), file);
  for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
    attr_value(f.get(), spec.parameters[j].name, spec.values[index][j], file);
  }
  h5check(f.reset(), file, "cannot close the run file");
}

}  // namespace

// =============================================================================================
// One run

std::map<std::string, MetaValue> run_meta(const Scenario& sc, const Simulator& sim,
                                          const RunResult& r) {
  // The /meta of every run file, `piezosim run`'s and each sweep run's alike.
  std::map<std::string, MetaValue> m;
  const auto& s = r.stats;
  const char* status = r.status == RunResult::Status::kCompleted ? "completed"
                       : r.status == RunResult::Status::kFailed  ? "failed"
                                                                 : "interrupted";
  m["version"] = MetaValue::of(std::string(PIEZOSIM_VERSION));
  m["status"] = MetaValue::of(std::string(status));
  m["message"] = MetaValue::of(r.message);
  m["scenario_path"] = MetaValue::of(sc.path);
  m["overrides"] = MetaValue::of(join(sc.overrides, " "));
  m["t_end"] = MetaValue::of(sc.t_end.to_double());
  m["t_reached"] = MetaValue::of(s.t_reached);
  m["ticks_per_second"] =
      MetaValue::of(static_cast<std::int64_t>(sim.time_base().ticks_per_second()));
  m["solver_method"] = MetaValue::of(sim.solver_settings().method);
  m["solver"] = MetaValue::of(sim.solver_description());
  m["solver_rtol"] = MetaValue::of(sim.solver_settings().rtol);
  m["solver_atol"] = MetaValue::of(sim.solver_settings().atol);
  m["solver_max_step"] = MetaValue::of(sim.solver_settings().max_step);
  m["steps"] = MetaValue::of(static_cast<std::int64_t>(s.solver.steps));
  m["rhs_evals"] = MetaValue::of(static_cast<std::int64_t>(s.solver.rhs_evals));
  m["failed_steps"] = MetaValue::of(static_cast<std::int64_t>(s.solver.failed_steps));
  m["resets"] = MetaValue::of(static_cast<std::int64_t>(s.solver.resets));
  m["zero_crossings"] = MetaValue::of(static_cast<std::int64_t>(s.zero_crossings));
  m["time_events"] = MetaValue::of(static_cast<std::int64_t>(s.time_events));
  m["sample_hits"] = MetaValue::of(static_cast<std::int64_t>(s.sample_hits));
  m["instants"] = MetaValue::of(static_cast<std::int64_t>(s.instants));
  m["logged_rows"] = MetaValue::of(static_cast<std::int64_t>(s.logged_rows));
  m["dense_rows"] = MetaValue::of(static_cast<std::int64_t>(s.dense_rows));
  m["cycle_instants"] = MetaValue::of(static_cast<std::int64_t>(s.cycle_instants));
  m["wall_time"] = MetaValue::of(s.wall_time);
  return m;
}

namespace {

/// The block of `base` whose declared parameter the override "block.param=value" sets, or −1
/// when it sets anything else (a framework key, a block's name or type, an unknown key).
int overridden_block(const Scenario& base, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) return -1;
  const auto dot = text.find('.');
  if (dot == std::string::npos || dot > eq) return -1;
  const std::string owner = text.substr(0, dot);
  const std::string key = text.substr(dot + 1, eq - dot - 1);
  if (key == "name" || key == "type") return -1;
  // parse_scenario looks for a block of that name first, then [simulation], [solver], [log].
  for (std::size_t b = 0; b < base.blocks.size(); ++b) {
    const BlockEntry& e = base.blocks[b];
    if (e.name != owner) continue;
    const BlockRegistry::Entry* reg = BlockRegistry::instance().find(e.type);
    return reg != nullptr && reg->description.find_param(key) != nullptr ? static_cast<int>(b) : -1;
  }
  return -1;
}

}  // namespace

struct RunWorker::Kept {
  Scenario sc;  ///< plan.base with the block overrides of the last run (the diagram points in)
  std::unique_ptr<Diagram> diagram;
  std::vector<char> changed;  ///< per block: its parameters are not plan.base's
};

RunWorker::RunWorker(const SweepPlan& plan, bool reuse) : plan_(plan), reuse_(reuse) {}
RunWorker::~RunWorker() = default;

bool RunWorker::reuse_kept(const std::vector<std::string>& own,
                           const std::vector<std::string>& overrides,
                           const std::vector<int>& blocks) {
  Kept& k = *kept_;
  const std::size_t n = plan_.base.blocks.size();
  if (k.sc.blocks.size() != n || k.diagram->size() != static_cast<int>(n)) return false;
  std::vector<char> affected(n, 0);
  for (const int b : blocks) affected[static_cast<std::size_t>(b)] = 1;
  // Every block this run sets, and every block an earlier run set: back to the plan's values,
  // then this run's overrides in order (the last of a key wins, as in parse_scenario).
  for (std::size_t b = 0; b < n; ++b) {
    if (affected[b] || k.changed[b]) k.sc.blocks[b].params = plan_.base.blocks[b].params;
  }
  for (std::size_t j = 0; j < own.size(); ++j) {
    if (!apply_parameter_override(k.sc.blocks[static_cast<std::size_t>(blocks[j])], own[j])) {
      return false;
    }
  }
  for (std::size_t b = 0; b < n; ++b) {
    if (!affected[b] && !k.changed[b]) continue;
    if (!k.diagram->replace_block(static_cast<int>(b), k.sc.blocks[b])) return false;
    k.changed[b] = affected[b];
  }
  k.sc.overrides = overrides;
  k.sc.text_as_run.clear();  // made only for a run file (RunWorker::run_one)
  return true;
}

RunRecord RunWorker::run_one(std::size_t index, const std::string& file,
                             const std::atomic<bool>* interrupt) {
  RunRecord rec;
  rec.index = index;
  if (interrupt != nullptr && interrupt->load()) return rec;  // kNotRun

  // 1. The combination as a scenario, built: on the kept diagram when only block parameters
  //    change, else parsed and built from scratch.
  const std::vector<std::string> own = plan_.spec.overrides(index);  // without plan_.sets
  std::vector<std::string> overrides = plan_.sets;
  overrides.insert(overrides.end(), own.begin(), own.end());
  std::vector<int> blocks;  // the block of each of the run's own overrides
  bool block_parameters_only = reuse_;
  for (const auto& o : own) {
    blocks.push_back(overridden_block(plan_.base, o));
    block_parameters_only = block_parameters_only && blocks.back() >= 0;
  }
  Kept* use = nullptr;
  std::unique_ptr<Kept> fresh;
  std::unique_ptr<Simulator> sim;
  if (block_parameters_only && kept_ != nullptr) {
    try {
      if (reuse_kept(own, overrides, blocks)) {
        sim = std::make_unique<Simulator>(*kept_->diagram, kept_->sc);
        use = kept_.get();
        ++reused_;
      }
    } catch (const std::exception&) {
      // A value the loader or a block rejects: the full path below reports it with exactly the
      // message a single run would give (several bad values: the one parse_scenario finds first).
      sim.reset();
    }
    if (use == nullptr) kept_.reset();  // part-way changed: start again from a fresh build
  }
  if (use == nullptr) {
    try {
      fresh = std::make_unique<Kept>();
      fresh->sc = parse_scenario(plan_.text, plan_.path, overrides);
      fresh->diagram = Diagram::build(fresh->sc);
      sim = std::make_unique<Simulator>(*fresh->diagram, fresh->sc);
    } catch (const std::exception& e) {
      rec.status = RunStatus::kInvalid;
      rec.message = e.what();
      return rec;
    }
    ++built_;
    use = fresh.get();
    if (block_parameters_only) {
      // Structurally the plan's scenario: keep it for the next runs (kept_ owns it now; the
      // Simulator refers to the Scenario and Diagram objects, which do not move).
      fresh->changed.assign(fresh->sc.blocks.size(), 0);
      for (const int b : blocks) fresh->changed[static_cast<std::size_t>(b)] = 1;
      kept_ = std::move(fresh);
    }
  }
  Scenario& sc = use->sc;
  if (!file.empty() && sc.text_as_run.empty()) {
    // The run file's /scenario: the text as parse_scenario would have written it.
    try {
      if (text_ == nullptr) text_ = std::make_unique<ScenarioText>(plan_.text, plan_.path);
      sc.text_as_run = text_->text_as_run(overrides);
    } catch (const std::exception& e) {
      rec.status = RunStatus::kInvalid;
      rec.message = e.what();
      return rec;
    }
  }

  // 2. The simulation, logged to its own file.
  const auto apply = [&rec](const RunResult& r) {
    rec.status = r.status == RunResult::Status::kCompleted ? RunStatus::kCompleted
                 : r.status == RunResult::Status::kFailed  ? RunStatus::kFailed
                                                           : RunStatus::kInterrupted;
    rec.message = r.message;
    rec.metrics = r.metrics;
    rec.t_reached = r.stats.t_reached;
    rec.wall_time = r.stats.wall_time;
    rec.steps = static_cast<std::int64_t>(r.stats.solver.steps);
  };
  try {
    if (file.empty()) {
      sim->set_log_only_outputs(false);  // a metrics-only run: nothing looks at its signals
      apply(sim->run(nullptr, interrupt));
      return rec;
    }
    // A thread-safe libhdf5 serialises its own calls, so runs log concurrently; otherwise the
    // whole logged run holds the one HDF5 mutex.
    std::unique_lock<std::mutex> serial(hdf5_mutex(), std::defer_lock);
    if (!hdf5_is_threadsafe()) serial.lock();
    {
      Hdf5Log log(file, sc.text_as_run);
      rec.has_file = true;
      const RunResult r = sim->run(&log, interrupt);
      apply(r);
      log.close(run_meta(sc, *sim, r), r.metrics);
    }
    if (serial.owns_lock()) serial.unlock();
    write_run_attributes(file, index, plan_.spec);
  } catch (const std::exception& e) {
    rec.status = RunStatus::kFailed;
    rec.message = std::string("cannot write the run file: ") + e.what();
  }
  return rec;
}

// =============================================================================================
// Records as bytes

namespace {

struct ByteWriter {
  std::string out;
  template <typename T>
  void raw(const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void str(const std::string& s) {
    raw(static_cast<std::uint64_t>(s.size()));
    out += s;
  }
};

struct ByteReader {
  const std::string& in;
  std::size_t pos = 0;
  template <typename T>
  T raw() {
    if (pos + sizeof(T) > in.size()) throw Error("sweep: truncated run records");
    T v;
    std::memcpy(&v, in.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  std::string str() {
    const auto n = raw<std::uint64_t>();
    if (n > in.size() - pos) throw Error("sweep: truncated run records");
    std::string s = in.substr(pos, n);
    pos += n;
    return s;
  }
};

}  // namespace

std::string serialize_records(const std::vector<RunRecord>& records) {
  ByteWriter w;
  w.raw(static_cast<std::uint64_t>(records.size()));
  for (const auto& r : records) {
    w.raw(static_cast<std::uint64_t>(r.index));
    w.raw(static_cast<std::uint8_t>(r.status));
    w.str(r.message);
    w.raw(r.t_reached);
    w.raw(r.wall_time);
    w.raw(r.steps);
    w.raw(static_cast<std::uint8_t>(r.has_file));
    w.raw(static_cast<std::uint64_t>(r.metrics.size()));
    for (const auto& m : r.metrics) {
      w.str(m.block);
      w.str(m.name);
      w.str(m.unit);
      w.raw(m.value);
    }
  }
  return w.out;
}

std::vector<RunRecord> deserialize_records(const std::string& blob) {
  ByteReader r{blob};
  std::vector<RunRecord> out(r.raw<std::uint64_t>());
  for (auto& rec : out) {
    rec.index = static_cast<std::size_t>(r.raw<std::uint64_t>());
    const auto status = r.raw<std::uint8_t>();
    if (status > static_cast<std::uint8_t>(RunStatus::kNotRun)) throw Error("sweep: bad record");
    rec.status = static_cast<RunStatus>(status);
    rec.message = r.str();
    rec.t_reached = r.raw<double>();
    rec.wall_time = r.raw<double>();
    rec.steps = r.raw<std::int64_t>();
    rec.has_file = r.raw<std::uint8_t>() != 0;
    rec.metrics.resize(r.raw<std::uint64_t>());
    for (auto& m : rec.metrics) {
      m.block = r.str();
      m.name = r.str();
      m.unit = r.str();
      m.value = r.raw<double>();
    }
  }
  if (r.pos != blob.size()) throw Error("sweep: trailing bytes after the run records");
  return out;
}

// =============================================================================================
// Summary

SummaryTable summary_table(const SweepPlan& plan, const std::vector<RunRecord>& runs) {
  SummaryTable t;
  t.rows = runs.size();
  const auto add = [&t](std::string name, std::string kind, std::string unit, bool numeric,
                        bool integer) -> SummaryTable::Column& {
    SummaryTable::Column c;
    c.name = std::move(name);
    c.kind = std::move(kind);
    c.unit = std::move(unit);
    c.numeric = numeric;
    c.integer = integer;
    t.columns.push_back(std::move(c));
    return t.columns.back();
  };
  const auto put_number = [](SummaryTable::Column& c, double v) {
    c.numbers.push_back(v);
    c.texts.push_back(std::isnan(v) ? "nan" : exact_number_text(v));
  };
  const auto put_integer = [](SummaryTable::Column& c, std::int64_t v) {
    c.integers.push_back(v);
    c.texts.push_back(std::to_string(v));
  };

  {
    auto& c = add("index", "index", "", true, true);
    for (const auto& r : runs) put_integer(c, static_cast<std::int64_t>(r.index));
  }
  {
    auto& c = add("status", "status", "", false, false);
    for (const auto& r : runs) c.texts.emplace_back(status_name(r.status));
  }
  const auto& spec = plan.spec;
  for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
    bool all_integer = true;
    bool all_numeric = true;
    for (const auto& row : spec.values) {
      const auto k = row[j].kind;
      all_integer =
          all_integer && (k == SweepValue::Kind::kInteger || k == SweepValue::Kind::kBool);
      all_numeric =
          all_numeric && (k == SweepValue::Kind::kNumber || k == SweepValue::Kind::kInteger ||
                          k == SweepValue::Kind::kBool);
    }
    auto& c = add(spec.parameters[j].name, "parameter", spec.parameters[j].unit, all_numeric,
                  all_integer);
    for (const auto& r : runs) {
      const SweepValue& v = spec.values[r.index][j];
      if (!all_numeric) {
        c.texts.push_back(v.display());
      } else if (all_integer) {
        put_integer(c, v.integer);
      } else {
        put_number(c, v.number);
      }
    }
  }
  // Metrics: every (block, name) any run reported, in the order of first appearance.
  std::vector<std::pair<std::string, std::string>> keys;
  std::map<std::pair<std::string, std::string>, std::string> units;
  for (const auto& r : runs) {
    for (const auto& m : r.metrics) {
      const auto key = std::make_pair(m.block, m.name);
      if (units.emplace(key, m.unit).second) keys.push_back(key);
    }
  }
  for (const auto& key : keys) {
    auto& c = add(key.first + "." + key.second, "metric", units[key], true, false);
    for (const auto& r : runs) {
      double v = std::numeric_limits<double>::quiet_NaN();
      for (const auto& m : r.metrics) {
        if (m.block == key.first && m.name == key.second) v = m.value;
      }
      put_number(c, v);
    }
  }
  {
    auto& c = add("t_reached", "statistic", "s", true, false);
    for (const auto& r : runs) put_number(c, r.t_reached);
  }
  {
    auto& c = add("steps", "statistic", "", true, true);
    for (const auto& r : runs) put_integer(c, r.steps);
  }
  {
    auto& c = add("wall_time", "statistic", "s", true, false);
    for (const auto& r : runs) put_number(c, r.wall_time);
  }
  {
    auto& c = add("message", "message", "", false, false);
    for (const auto& r : runs) c.texts.push_back(r.message);
  }
  return t;
}

namespace {

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos &&
      (s.empty() || (s.front() != ' ' && s.back() != ' '))) {
    return s;
  }
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string file_name_of(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

}  // namespace

void write_summary(const SweepPlan& plan, const std::vector<RunRecord>& runs,
                   const std::string& out, const std::string& csv, const std::string& runs_dir,
                   const std::map<std::string, MetaValue>& sweep_attributes) {
  const SummaryTable table = summary_table(plan, runs);

  // CSV: one header row, then one row per run; numbers exact; RFC 4180 quoting.
  {
    std::ofstream f(csv, std::ios::binary | std::ios::trunc);
    if (!f) throw Error("cannot write the summary table '" + csv + "'");
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      f << (c ? "," : "") << csv_cell(table.columns[c].name);
    }
    f << "\n";
    for (std::size_t i = 0; i < table.rows; ++i) {
      for (std::size_t c = 0; c < table.columns.size(); ++c) {
        f << (c ? "," : "") << csv_cell(table.columns[c].texts[i]);
      }
      f << "\n";
    }
    if (!f.flush()) throw Error("cannot write the summary table '" + csv + "'");
  }

  std::lock_guard<std::mutex> lock(hdf5_mutex());
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  H5Id fcpl = untimed(H5P_FILE_CREATE, out);
  H5Id file = h5own(H5Fcreate(out.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose, out,
                    "cannot create the sweep file");
  const hid_t f = file.get();
  H5Id dcpl = untimed(H5P_DATASET_CREATE, out);
  {
    // Fixed-length, as in a run file: a variable-length string would set up the global heap.
    const std::string& text = plan.base.text_as_run;
    H5Id text_type = utf8_type(out, text.size() + 1);
    H5Id space = h5own(H5Screate(H5S_SCALAR), H5Sclose, out, "cannot create a dataspace");
    H5Id ds = h5own(H5Dcreate2(f, "scenario", text_type.get(), space.get(), H5P_DEFAULT, dcpl.get(),
                               H5P_DEFAULT),
                    H5Dclose, out, "cannot create /scenario");
    h5check(H5Dwrite(ds.get(), text_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str()), out,
            "cannot write /scenario");
  }
  H5Id gcpl = ordered_gcpl(out);
  {
    H5Id g = h5own(H5Gcreate2(f, "sweep", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose, out,
                   "cannot create /sweep");
    for (const auto& [name, value] : sweep_attributes) attr_meta(g.get(), name, value, out);
    std::vector<std::string> names, hows, units;
    for (const auto& p : plan.spec.parameters) {
      names.push_back(p.name);
      hows.push_back(p.how);
      units.push_back(p.unit);
    }
    attr_strings(g.get(), "parameters", names, out);
    attr_strings(g.get(), "parameter_ranges", hows, out);
    attr_strings(g.get(), "parameter_units", units, out);
  }
  {
    H5Id g = h5own(H5Gcreate2(f, "summary", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose, out,
                   "cannot create /summary");
    std::vector<std::string> names;
    for (const auto& c : table.columns) names.push_back(c.name);
    attr_strings(g.get(), "columns", names, out);
    const hsize_t n[1] = {table.rows};
    H5Id space = h5own(H5Screate_simple(1, n, nullptr), H5Sclose, out, "cannot create a dataspace");
    for (const auto& c : table.columns) {
      const std::string where = "/summary/" + c.name;
      // Text columns (status, message, non-numeric parameters) are fixed-length strings as
      // wide as their longest entry: a variable-length string is an object in HDF5's global
      // heap (the 201 strings of a 100-run summary took 6.7 M instructions to write).
      std::size_t width = 1;
      if (!c.numeric) {
        for (const auto& text : c.texts) width = std::max(width, text.size() + 1);
      }
      H5Id fixed_type = c.numeric ? H5Id() : utf8_type(out, width);
      const hid_t file_type = !c.numeric  ? fixed_type.get()
                              : c.integer ? H5T_STD_I64LE
                                          : H5T_IEEE_F64LE;
      H5Id ds = h5own(H5Dcreate2(g.get(), c.name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                 dcpl.get(), H5P_DEFAULT),
                      H5Dclose, out, "cannot create " + where);
      if (table.rows > 0) {
        herr_t st = 0;
        if (!c.numeric) {
          std::vector<char> cells(width * table.rows, '\0');  // null-terminated, padded
          for (std::size_t i = 0; i < table.rows; ++i) {
            std::copy(c.texts[i].begin(), c.texts[i].end(), cells.begin() + i * width);
          }
          st = H5Dwrite(ds.get(), fixed_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, cells.data());
        } else if (c.integer) {
          st = H5Dwrite(ds.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                        c.integers.data());
        } else {
          st = H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                        c.numbers.data());
        }
        h5check(st, out, "cannot write " + where);
      }
      attr_string(ds.get(), "kind", c.kind, out);
      attr_string(ds.get(), "unit", c.unit, out);
    }
  }
  {
    H5Id g = h5own(H5Gcreate2(f, "runs", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose, out,
                   "cannot create /runs");
    // Relative to the sweep file's folder, so the folder can move as a whole.
    const std::string dir = file_name_of(runs_dir);
    for (const auto& r : runs) {
      if (!r.has_file || runs_dir.empty()) continue;
      const std::string target = dir + "/" + std::to_string(r.index) + ".h5";
      h5check(H5Lcreate_external(target.c_str(), "/", g.get(), std::to_string(r.index).c_str(),
                                 H5P_DEFAULT, H5P_DEFAULT),
              out, "cannot link /runs/" + std::to_string(r.index));
    }
  }
  h5check(file.reset(), out, "cannot close the sweep file");
}

// =============================================================================================
// Running the sweep

std::size_t SweepOutcome::count(RunStatus s) const {
  return static_cast<std::size_t>(
      std::count_if(runs.begin(), runs.end(), [s](const RunRecord& r) { return r.status == s; }));
}

std::vector<std::size_t> runs_of_rank(std::size_t runs, int rank, int ranks) {
  std::vector<std::size_t> out;
  for (std::size_t i = static_cast<std::size_t>(rank); i < runs;
       i += static_cast<std::size_t>(ranks)) {
    out.push_back(i);
  }
  return out;
}

std::string default_sweep_output(const Scenario& sc) {
  if (!sc.log.file.empty()) return sc.log.file;
  std::string stem = sc.path;
  const auto slash = stem.find_last_of('/');
  if (slash != std::string::npos) stem = stem.substr(slash + 1);
  const auto dot = stem.find_last_of('.');
  if (dot != std::string::npos) stem = stem.substr(0, dot);
  return stem + ".h5";
}

std::string output_stem(const std::string& out) {
  for (const char* ext : {".h5", ".hdf5", ".H5", ".he5"}) {
    const std::size_t n = std::strlen(ext);
    if (out.size() > n && out.compare(out.size() - n, n, ext) == 0) {
      return out.substr(0, out.size() - n);
    }
  }
  return out;
}

namespace {

/// Removes run files of an earlier sweep (<digits>.h5) from the runs folder; leaves the rest.
void clear_old_runs(const std::string& dir) {
  static const std::regex run_file("[0-9]+\\.h5");
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.is_regular_file(ec) && std::regex_match(e.path().filename().string(), run_file)) {
      std::filesystem::remove(e.path(), ec);
    }
  }
}

class ProgressBar {
 public:
  ProgressBar(bool on, std::size_t total, std::string label)
      : on_(on), total_(total), label_(std::move(label)) {}
  void draw(std::size_t done, std::size_t failed, bool force = false) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const std::size_t finished = done + failed;
    const int width = 30;
    const int filled =
        total_ == 0
            ? width
            : static_cast<int>(width * static_cast<double>(finished) / static_cast<double>(total_));
    std::fprintf(stderr, "\r  %s[%s%s] %zu/%zu  done %zu  failed %zu  left %zu ", label_.c_str(),
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), finished,
                 total_, done, failed, total_ - finished);
    std::fflush(stderr);
    drawn_ = true;
  }
  void clear() {
    if (on_ && drawn_) std::fprintf(stderr, "\r%100s\r", "");
  }

 private:
  bool on_;
  std::size_t total_;
  std::string label_;
  std::chrono::steady_clock::time_point last_{};
  bool drawn_ = false;
};

}  // namespace

SweepOutcome run_sweep(const SweepPlan& plan, const SweepOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  SweepComm single;
  SweepComm& comm = opt.comm != nullptr ? *opt.comm : single;
  const int rank = comm.rank();
  const int ranks = comm.size();
  const std::size_t n = plan.size();

  SweepOutcome outcome;
  outcome.ranks = ranks;
  outcome.output = opt.output.empty() ? default_sweep_output(plan.base) : opt.output;
  const std::string stem = output_stem(outcome.output);
  outcome.csv = stem + ".csv";
  outcome.runs_dir = opt.write_runs ? stem + ".runs" : std::string();

  // Rank 0 checks that the outputs can be written (before hours of computing) and clears the
  // run files of an earlier sweep; every rank learns whether that worked.
  std::string prepare_error;
  if (rank == 0) {
    try {
      if (!outcome.runs_dir.empty()) {
        // Only the folder itself: a missing parent is a mistake in -o, not something to create.
        std::error_code ec;
        std::filesystem::create_directory(outcome.runs_dir, ec);
        if (!std::filesystem::is_directory(outcome.runs_dir)) {
          throw Error("cannot create the folder '" + outcome.runs_dir + "'" +
                      (ec ? ": " + ec.message() : std::string()));
        }
        clear_old_runs(outcome.runs_dir);
      }
      std::ofstream probe(outcome.csv, std::ios::binary | std::ios::app);
      if (!probe) throw Error("cannot write '" + outcome.csv + "'");
      std::lock_guard<std::mutex> lock(hdf5_mutex());
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
      // A placeholder until the summary replaces it: /sweep status = "running".
      H5Id f = h5own(H5Fcreate(outcome.output.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                     H5Fclose, outcome.output, "cannot create the file");
      H5Id g = h5own(H5Gcreate2(f.get(), "sweep", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                     outcome.output, "cannot create /sweep");
      attr_string(g.get(), "status", "running", outcome.output);
      g.reset();
      h5check(f.reset(), outcome.output, "cannot close the file");
    } catch (const std::exception& e) {
      prepare_error = e.what();
    }
  }
  if (comm.broadcast(prepare_error.empty() ? 1 : 0) == 0) {
    throw UserError(SourceLocation{outcome.output, 0, 0},
                    "cannot create the sweep output" +
                        (prepare_error.empty() ? std::string() : ": " + prepare_error),
                    "check that the folder exists and is writable, or pass -o");
  }
  if (rank != 0 && !outcome.runs_dir.empty()) {
    std::error_code ec;  // without a shared file system each node makes its own folder
    std::filesystem::create_directory(outcome.runs_dir, ec);
  }

  // This rank's runs, on its worker threads (dynamic: the next free worker takes the next run).
  const std::vector<std::size_t> mine = runs_of_rank(n, rank, ranks);
  int threads = opt.threads > 0
                    ? opt.threads
                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::max<std::size_t>(
      1, std::min<std::size_t>(static_cast<std::size_t>(threads), mine.size())));
  outcome.threads = threads;
  // Lazily initialised statics, initialised here before the workers read them: ours, and
  // Eigen's cache sizes (Eigen asks for initParallel() before threads call it).
  (void)hdf5_is_threadsafe();
  Eigen::initParallel();
  std::vector<RunRecord> records(mine.size());
  std::atomic<std::size_t> next{0};
  std::mutex m;
  std::condition_variable cv;
  std::size_t done = 0;
  std::size_t failed = 0;
  std::atomic<std::size_t> reused{0}, built{0};
  const auto worker = [&] {
    RunWorker w(plan, opt.reuse_diagrams);
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= mine.size()) {
        reused += w.reused_runs();
        built += w.built_runs();
        return;
      }
      const std::size_t index = mine[k];
      const std::string file = outcome.runs_dir.empty()
                                   ? std::string()
                                   : outcome.runs_dir + "/" + std::to_string(index) + ".h5";
      records[k] = w.run_one(index, file, opt.interrupt);
      {
        std::lock_guard<std::mutex> lock(m);
        if (records[k].status == RunStatus::kCompleted) {
          ++done;
        } else {
          ++failed;
        }
        // Only the last run wakes the main thread: the bar redraws on its 200 ms timeout, and a
        // wake-up per run costs the worker a few per cent of a millisecond-long run.
        if (done + failed == mine.size()) cv.notify_one();
      }
    }
  };
  ProgressBar bar(opt.progress, mine.size(),
                  ranks > 1 ? "rank 0 of " + std::to_string(ranks) + " " : std::string());
  {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    std::unique_lock<std::mutex> lock(m);
    while (done + failed < mine.size()) {
      bar.draw(done, failed);
      cv.wait_for(lock, std::chrono::milliseconds(200));
    }
    bar.draw(done, failed, true);
    lock.unlock();
    for (auto& t : pool) t.join();
  }
  bar.clear();
  outcome.reused_runs = reused.load();
  outcome.built_runs = built.load();

  // Rank 0 collects every record and writes the summary.
  const auto blobs = comm.gather(serialize_records(records));
  int status = 0;
  std::string summary_error;
  if (rank == 0) {
    outcome.runs.assign(n, RunRecord{});
    for (std::size_t i = 0; i < n; ++i) outcome.runs[i].index = i;
    for (const auto& blob : blobs) {
      for (auto& r : deserialize_records(blob)) {
        if (r.index < n) outcome.runs[r.index] = std::move(r);
      }
    }
    outcome.wall_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    const bool interrupted = opt.interrupt != nullptr && opt.interrupt->load();
    const std::size_t ok = outcome.count(RunStatus::kCompleted);
    status = interrupted ? 130 : ok == n ? 0 : 3;
    std::map<std::string, MetaValue> attrs;
    attrs["version"] = MetaValue::of(std::string(PIEZOSIM_VERSION));
    attrs["status"] = MetaValue::of(std::string(interrupted ? "interrupted"
                                                : ok == n   ? "completed"
                                                            : "some runs failed"));
    attrs["scenario_path"] = MetaValue::of(plan.path);
    attrs["overrides"] = MetaValue::of(join(plan.sets, " "));
    attrs["mode"] = MetaValue::of(std::string(mode_name(plan.spec.mode)));
    if (plan.spec.mode == SweepSpec::Mode::kMonteCarlo) {
      attrs["seed"] = MetaValue::of(static_cast<std::int64_t>(plan.spec.seed));
    }
    attrs["runs"] = MetaValue::of(static_cast<std::int64_t>(n));
    for (const RunStatus s : {RunStatus::kCompleted, RunStatus::kFailed, RunStatus::kInvalid,
                              RunStatus::kInterrupted, RunStatus::kNotRun}) {
      std::string key = status_name(s);
      std::replace(key.begin(), key.end(), ' ', '_');
      attrs[key] = MetaValue::of(static_cast<std::int64_t>(outcome.count(s)));
    }
    attrs["threads"] = MetaValue::of(static_cast<std::int64_t>(threads));
    attrs["ranks"] = MetaValue::of(static_cast<std::int64_t>(ranks));
    attrs["wall_time"] = MetaValue::of(outcome.wall_time);
    attrs["runs_folder"] = MetaValue::of(file_name_of(outcome.runs_dir));
    try {
      write_summary(plan, outcome.runs, outcome.output, outcome.csv, outcome.runs_dir, attrs);
    } catch (const std::exception& e) {
      summary_error = e.what();
      status = 3;
    }
  } else {
    outcome.runs = std::move(records);
  }
  outcome.exit_status = comm.broadcast(status);
  if (!summary_error.empty()) throw Error("cannot write the sweep summary: " + summary_error);
  outcome.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return outcome;
}

}  // namespace piezosim
