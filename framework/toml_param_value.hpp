// A TOML value as a ParamValue before any parameter's kind applies to it: what a value of a
// sweep, or of a --set given to a sweep or a tune, travels to its runs as (ParameterSetting).
#pragma once

#include <toml++/toml.h>

#include <optional>
#include <string>

#include "framework/parameter.hpp"
#include "framework/scenario.hpp"

namespace piezosim {

/// A float → double, an integer → int64, a boolean, a string; an array of numbers →
/// std::vector<double> (an integer converted, as the loader reads it into a list), of strings →
/// std::vector<std::string>, of rows of numbers of one length → Eigen::MatrixXd (an empty array
/// is an empty number list). nullopt for anything else (a table, a list mixing kinds), which no
/// ParamValue holds. Put back into a table (parse_scenario's settings), the value reads, for
/// every parameter kind, as `node` does.
std::optional<ParamValue> param_value_of(const toml::node& node);

/// The --set text "target=value" as a ParameterSetting, its value parsed once as parse_scenario
/// parses an override's (TOML; a bare word is a string). A text without "=" or with a value no
/// ParamValue holds keeps only its text (value absent): parse_scenario applies it as the --set.
ParameterSetting parse_setting(const std::string& override_text);

}  // namespace piezosim
