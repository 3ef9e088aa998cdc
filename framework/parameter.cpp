#include "framework/parameter.hpp"

#include <cmath>
#include <sstream>

namespace piezosim {

const char* kind_name(ParamKind kind) {
  switch (kind) {
    case ParamKind::kNumber:
      return "number";
    case ParamKind::kInteger:
      return "integer";
    case ParamKind::kBool:
      return "boolean";
    case ParamKind::kString:
      return "string";
    case ParamKind::kNumberList:
      return "list of numbers";
    case ParamKind::kMatrix:
      return "matrix (number, list, or list of rows)";
    case ParamKind::kStringList:
      return "list of strings";
    case ParamKind::kPeriod:
      return "time (number or \"p/q\" string)";
  }
  return "?";
}

namespace {

ParamSpec make(std::string name, ParamKind kind, std::string unit, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = kind;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  return s;
}

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  std::string s = os.str();
  // Keep it a TOML float so that it reads back as one.
  if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
  if (s == "inf") return "inf";
  if (s == "-inf") return "-inf";
  return s;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

ParamSpec Param::number(std::string n, std::string u, std::string d) {
  return make(std::move(n), ParamKind::kNumber, std::move(u), std::move(d));
}
ParamSpec Param::integer(std::string n, std::string u, std::string d) {
  return make(std::move(n), ParamKind::kInteger, std::move(u), std::move(d));
}
ParamSpec Param::boolean(std::string n, std::string d) {
  return make(std::move(n), ParamKind::kBool, "", std::move(d));
}
ParamSpec Param::string(std::string n, std::string d) {
  return make(std::move(n), ParamKind::kString, "", std::move(d));
}
ParamSpec Param::numbers(std::string n, std::string u, std::string d) {
  return make(std::move(n), ParamKind::kNumberList, std::move(u), std::move(d));
}
ParamSpec Param::matrix(std::string n, std::string u, std::string d) {
  return make(std::move(n), ParamKind::kMatrix, std::move(u), std::move(d));
}
ParamSpec Param::strings(std::string n, std::string d) {
  return make(std::move(n), ParamKind::kStringList, "", std::move(d));
}
ParamSpec Param::period(std::string n, std::string d) {
  ParamSpec s = make(std::move(n), ParamKind::kPeriod, "s", std::move(d));
  return s;
}

std::string ParamSpec::range_text() const {
  if (!choices.empty()) {
    std::string s = "one of: ";
    for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
    return s;
  }
  std::string s;
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    s = std::string(min_exclusive ? "(" : "[") + number_text(min) + ", " + number_text(max) +
        (max_exclusive ? ")" : "]");
  } else if (has_min) {
    s = std::string(min_exclusive ? "> " : ">= ") + number_text(min);
  } else if (has_max) {
    s = std::string(max_exclusive ? "< " : "<= ") + number_text(max);
  }
  // The infinities a spec admits outright (an infinite default is shown as the default).
  const bool plus = admits_inf && !std::isfinite(max);
  const bool minus = admits_minus_inf && !std::isfinite(min);
  if (plus || minus) {
    s += std::string(s.empty() ? "finite" : "") + " or " +
         (plus && minus ? "±inf" : (plus ? "inf" : "-inf"));
  }
  if (length >= 0) s += std::string(s.empty() ? "" : ", ") + std::to_string(length) + " values";
  return s;
}

std::string ParamSpec::default_text() const {
  if (is_required) return "required";
  if (!default_value) return "(none)";
  return to_toml_text(*default_value);
}

std::string to_toml_text(const ParamValue& value) {
  struct Visitor {
    std::string operator()(double v) const { return number_text(v); }
    std::string operator()(std::int64_t v) const { return std::to_string(v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const { return quoted(v); }
    std::string operator()(const std::vector<double>& v) const {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + number_text(v[i]);
      return s + "]";
    }
    std::string operator()(const Eigen::MatrixXd& m) const {
      if (m.rows() == 1 && m.cols() == 1) return number_text(m(0, 0));
      std::string s = "[";
      for (Eigen::Index r = 0; r < m.rows(); ++r) {
        s += (r ? ", [" : "[");
        for (Eigen::Index c = 0; c < m.cols(); ++c) s += (c ? ", " : "") + number_text(m(r, c));
        s += "]";
      }
      return s + "]";
    }
    std::string operator()(const std::vector<std::string>& v) const {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + quoted(v[i]);
      return s + "]";
    }
    std::string operator()(const Rational& r) const {
      return r.den == 1 ? number_text(static_cast<double>(r.num)) : quoted(r.str());
    }
  };
  return std::visit(Visitor{}, value);
}

void Parameters::set(const std::string& name, ParamValue value, SourceLocation where) {
  values_[name] = {std::move(value), std::move(where)};
}

const ParamValue& Parameters::get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) {
    throw ParameterError(name, "parameter has no value", "set '" + name + "' in the block");
  }
  return it->second.first;
}

namespace {
template <typename T>
const T& typed(const ParamValue& v, const std::string& name) {
  if (const T* p = std::get_if<T>(&v)) return *p;
  throw ParameterError(name, "internal: parameter read with the wrong kind");
}
}  // namespace

double Parameters::number(const std::string& n) const {
  const ParamValue& v = get(n);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  if (const auto* r = std::get_if<Rational>(&v)) return r->to_double();
  return typed<double>(v, n);
}
std::int64_t Parameters::integer(const std::string& n) const {
  return typed<std::int64_t>(get(n), n);
}
bool Parameters::boolean(const std::string& n) const { return typed<bool>(get(n), n); }
const std::string& Parameters::string(const std::string& n) const {
  return typed<std::string>(get(n), n);
}
const std::vector<double>& Parameters::numbers(const std::string& n) const {
  return typed<std::vector<double>>(get(n), n);
}
const Eigen::MatrixXd& Parameters::matrix(const std::string& n) const {
  return typed<Eigen::MatrixXd>(get(n), n);
}
const std::vector<std::string>& Parameters::strings(const std::string& n) const {
  return typed<std::vector<std::string>>(get(n), n);
}
Rational Parameters::period(const std::string& n) const { return typed<Rational>(get(n), n); }

SourceLocation Parameters::location(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? SourceLocation{} : it->second.second;
}

}  // namespace piezosim

namespace piezosim {

namespace {
/// Whether `v` is the infinity that a "no limit" default stands for (u_max = inf, t_to = inf):
/// writing it out means the default and is accepted; any other infinity or NaN is not.
bool is_unlimited_default(const ParamSpec& spec, double v) {
  if (!std::isinf(v) || !spec.default_value) return false;
  const auto* d = std::get_if<double>(&*spec.default_value);
  return d != nullptr && *d == v;
}

/// Whether the spec admits this infinity as a value (admits_infinity(), admits_minus_infinity()).
bool admits(const ParamSpec& spec, double v) {
  return (v > 0 && spec.admits_inf) || (v < 0 && spec.admits_minus_inf);
}

std::string check_number(const ParamSpec& spec, double v) {
  if (is_unlimited_default(spec, v)) return {};
  if (std::isinf(v) && admits(spec, v)) {
    // The range still applies (−inf is below a positive() rate's range).
    const bool low = spec.min_exclusive ? v <= spec.min : v < spec.min;
    const bool high = spec.max_exclusive ? v >= spec.max : v > spec.max;
    if (low || high) return "must be " + spec.range_text() + ", got " + number_text(v);
    return {};
  }
  if (!std::isfinite(v)) {
    if (spec.admits_inf || spec.admits_minus_inf) {
      const std::string which = spec.admits_inf && spec.admits_minus_inf
                                    ? "inf or -inf"
                                    : (spec.admits_inf ? "inf" : "-inf");
      return "must be a finite number or " + which + " (no limit), got " + number_text(v);
    }
    if (spec.default_value && std::holds_alternative<double>(*spec.default_value) &&
        std::isinf(std::get<double>(*spec.default_value))) {
      return "must be a finite number or " + number_text(std::get<double>(*spec.default_value)) +
             " (no limit, the default), got " + number_text(v);
    }
    return "must be a finite number, got " + number_text(v);
  }
  const bool low = spec.min_exclusive ? v <= spec.min : v < spec.min;
  const bool high = spec.max_exclusive ? v >= spec.max : v > spec.max;
  if (low || high) return "must be " + spec.range_text() + ", got " + number_text(v);
  return {};
}
std::string check_choice(const ParamSpec& spec, const std::string& v) {
  if (spec.choices.empty()) return {};
  for (const auto& c : spec.choices) {
    if (c == v) return {};
  }
  return "must be " + spec.range_text() + ", got \"" + v + "\"";
}
}  // namespace

std::string range_violation(const ParamSpec& spec, const ParamValue& value) {
  if (const auto* d = std::get_if<double>(&value)) return check_number(spec, *d);
  if (const auto* i = std::get_if<std::int64_t>(&value)) {
    return check_number(spec, static_cast<double>(*i));
  }
  if (const auto* r = std::get_if<Rational>(&value)) {
    if (spec.kind == ParamKind::kPeriod && r->is_zero() && spec.min_exclusive) {
      return "must be a positive time, got 0";
    }
    return check_number(spec, r->to_double());
  }
  if (const auto* s = std::get_if<std::string>(&value)) return check_choice(spec, *s);
  if (const auto* list = std::get_if<std::vector<double>>(&value)) {
    if (spec.length >= 0 && static_cast<int>(list->size()) != spec.length) {
      return "must have " + std::to_string(spec.length) + " values, got " +
             std::to_string(list->size());
    }
    if (!spec.allow_empty && list->empty()) return "must not be empty";
    for (std::size_t k = 0; k < list->size(); ++k) {
      const std::string e = check_number(spec, (*list)[k]);
      if (!e.empty()) return "element " + std::to_string(k) + " " + e;
    }
    return {};
  }
  if (const auto* m = std::get_if<Eigen::MatrixXd>(&value)) {
    if (!spec.allow_empty && m->size() == 0) return "must not be empty";
    for (Eigen::Index r = 0; r < m->rows(); ++r) {
      for (Eigen::Index c = 0; c < m->cols(); ++c) {
        const std::string e = check_number(spec, (*m)(r, c));
        if (!e.empty()) {
          return "entry (" + std::to_string(r) + ", " + std::to_string(c) + ") " + e;
        }
      }
    }
    return {};
  }
  if (const auto* list = std::get_if<std::vector<std::string>>(&value)) {
    if (!spec.allow_empty && list->empty()) return "must not be empty";
    for (const auto& s : *list) {
      std::string e = check_choice(spec, s);
      if (!e.empty()) return e;
    }
  }
  return {};
}

}  // namespace piezosim
