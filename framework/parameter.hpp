// Block parameters: declared once (name, kind, unit, default, range, one-line doc) in a block's
// description, validated by the scenario loader, read by the block's constructor.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "framework/error.hpp"
#include "framework/rational.hpp"

namespace piezosim {

/// What a parameter holds, and which TOML values the loader accepts for it.
enum class ParamKind {
  kNumber,      ///< a float or integer TOML value → double
  kInteger,     ///< an integer TOML value → int64
  kBool,        ///< true / false
  kString,      ///< a string (optionally one of `choices`)
  kNumberList,  ///< an array of numbers → std::vector<double>
  kMatrix,      ///< a number, an array (a row) or an array of rows → Eigen::MatrixXd
  kStringList,  ///< an array of strings
  kPeriod,      ///< a positive time: a number (50e-6) or an exact fraction string ("1/3000")
};

/// Human-readable name of a kind, for messages and docs ("number", "list of numbers", …).
const char* kind_name(ParamKind kind);

using ParamValue = std::variant<double, std::int64_t, bool, std::string, std::vector<double>,
                                Eigen::MatrixXd, std::vector<std::string>, Rational>;

/// Declaration of one parameter. Built fluently:
/// `Param::number("wn", "rad/s", "natural frequency").positive().required()`.
struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::kNumber;
  std::string unit;  ///< SI unit ("s", "m", "V", "rad/s"); "1" for dimensionless; "" for none
  std::string doc;   ///< one line
  bool is_required = false;
  std::optional<ParamValue> default_value;  ///< absent and not required = optional, no value
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
  /// Whether TOML's `inf` / `-inf` is a value ("no limit"); the range still applies (a
  /// positive() rate admits inf but not -inf). An infinite default admits its own infinity
  /// too. NaN is never a value.
  bool admits_inf = false;
  bool admits_minus_inf = false;
  std::vector<std::string> choices;  ///< allowed strings (kString, kStringList)
  int length = -1;                   ///< exact list length, -1 = any (kNumberList)
  bool allow_empty = true;           ///< whether a list may be empty
  bool is_file_path = false;         ///< kString: a relative path is the scenario folder's

  // Fluent setters.
  ParamSpec& required() {
    is_required = true;
    return *this;
  }
  ParamSpec& positive() {
    min = 0;
    min_exclusive = true;
    return *this;
  }
  ParamSpec& non_negative() {
    min = 0;
    min_exclusive = false;
    return *this;
  }
  ParamSpec& at_least(double v) {
    min = v;
    min_exclusive = false;
    return *this;
  }
  ParamSpec& at_most(double v) {
    max = v;
    max_exclusive = false;
    return *this;
  }
  ParamSpec& below(double v) {
    max = v;
    max_exclusive = true;
    return *this;
  }
  /// `inf` is a value: no upper limit (saturation's upper, a rate limit, a window's end).
  ParamSpec& admits_infinity() {
    admits_inf = true;
    return *this;
  }
  /// `-inf` is a value: no lower limit.
  ParamSpec& admits_minus_infinity() {
    admits_minus_inf = true;
    return *this;
  }
  ParamSpec& one_of(std::vector<std::string> c) {
    choices = std::move(c);
    return *this;
  }
  ParamSpec& of_length(int n) {
    length = n;
    return *this;
  }
  ParamSpec& non_empty() {
    allow_empty = false;
    return *this;
  }
  /// A file name: written relative in a scenario file, it is read from that file's folder
  /// (as `plugins` are); given with --set, from the current directory.
  ParamSpec& file_path() {
    is_file_path = true;
    return *this;
  }
  ParamSpec& defaults_to(ParamValue v) {
    default_value = std::move(v);
    return *this;
  }

  /// "> 0", "in [0, 1]", "one of: a, b", "> 0 or inf" — empty when unconstrained.
  std::string range_text() const;
  /// The default as TOML-like text, "required" or "(none)".
  std::string default_text() const;
};

/// Factories for ParamSpec, one per kind: name, SI unit, one-line doc.
struct Param {
  static ParamSpec number(std::string name, std::string unit, std::string doc);
  static ParamSpec integer(std::string name, std::string unit, std::string doc);
  static ParamSpec boolean(std::string name, std::string doc);
  static ParamSpec string(std::string name, std::string doc);
  static ParamSpec numbers(std::string name, std::string unit, std::string doc);
  static ParamSpec matrix(std::string name, std::string unit, std::string doc);
  static ParamSpec strings(std::string name, std::string doc);
  static ParamSpec period(std::string name, std::string doc);
};

/// The validated parameter values of one block instance, with where each was written.
/// Values are filled with defaults by the loader, so every declared parameter that has a
/// default or is required is present. Reading is for constructors only (name lookup).
class Parameters {
 public:
  void set(const std::string& name, ParamValue value, SourceLocation where = {});
  bool has(const std::string& name) const { return values_.count(name) != 0; }

  double number(const std::string& name) const;
  std::int64_t integer(const std::string& name) const;
  bool boolean(const std::string& name) const;
  const std::string& string(const std::string& name) const;
  const std::vector<double>& numbers(const std::string& name) const;
  const Eigen::MatrixXd& matrix(const std::string& name) const;
  const std::vector<std::string>& strings(const std::string& name) const;
  Rational period(const std::string& name) const;

  /// Where the value was written (empty location for defaults).
  SourceLocation location(const std::string& name) const;
  const std::map<std::string, std::pair<ParamValue, SourceLocation>>& all() const {
    return values_;
  }

 private:
  const ParamValue& get(const std::string& name) const;
  std::map<std::string, std::pair<ParamValue, SourceLocation>> values_;
};

/// Formats a value as TOML text (used by docs and by the stored "scenario as run").
std::string to_toml_text(const ParamValue& value);

}  // namespace piezosim

namespace piezosim {

/// Why `value` breaks the spec's range, choices or length ("must be > 0, got -1"), or "" if it
/// does not. Non-finite numbers always break it.
std::string range_violation(const ParamSpec& spec, const ParamValue& value);

}  // namespace piezosim
