// Small helpers shared by the strict TOML readers (framework/scenario.cpp,
// framework/sweep/spec_parsing.cpp). Internal: include only from .cpp files that already include
// <toml++/toml.h>.
#pragma once

#include <toml++/toml.h>

#include <optional>
#include <string>
#include <vector>

#include "framework/error.hpp"

namespace piezosim::internal {

/// `text` parsed as TOML; a syntax error is a ScenarioError at its line and column in `path`
/// (behind `via`, the includes that led to the file: TomlReader::via).
inline toml::table parse_toml(const std::string& text, const std::string& path,
                              const std::string& via = {}) {
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw ScenarioError(SourceLocation{via + path, src.begin.line, src.begin.column},
                        "TOML syntax: " + std::string(e.description()),
                        "see https://toml.io for the syntax; strings need double quotes");
  }
}

/// A strict reader of one file: where its nodes and keys are, and its failures, located, with
/// `default_hint` (the page that documents the format) when no better hint is given.
struct TomlReader {
  std::string path;
  const char* default_hint = "";
  /// The includes that led to this file (a subsystem's): "scenario.toml:12 → ". Its locations
  /// name the file behind them, "scenario.toml:12 → axis.toml:7:9".
  std::string via{};

  SourceLocation at(const toml::node& n) const {
    return SourceLocation{via + path, n.source().begin.line, n.source().begin.column};
  }
  SourceLocation at(const toml::key& k) const {
    return SourceLocation{via + path, k.source().begin.line, k.source().begin.column};
  }
  SourceLocation file_only() const { return SourceLocation{via + path, 0, 0}; }
  [[noreturn]] void fail(const SourceLocation& where, const std::string& what,
                         const std::string& hint = {}) const {
    throw ScenarioError(where, what, hint.empty() ? std::string(default_hint) : hint);
  }
};

/// "a table", "an integer", … for "expected X, got Y" messages.
inline const char* toml_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

inline std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

/// An integer or float node as a double; nullopt for anything else.
inline std::optional<double> as_number(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) return f->get();
  return std::nullopt;
}

}  // namespace piezosim::internal
