#include "framework/error.hpp"

#include <sstream>

namespace piezosim {

std::string SourceLocation::str() const {
  std::string s = file.empty() ? std::string("<scenario>") : file;
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict, PR 105329) on ":" + to_string().
  if (line > 0) {
    s += ':';
    s += std::to_string(line);
    if (column > 0) {
      s += ':';
      s += std::to_string(column);
    }
  }
  return s;
}

std::string format_diagnostic(const SourceLocation& where, const std::string& what,
                              const std::string& hint) {
  std::string s = where.str() + ": error: " + what;
  if (!hint.empty()) s += "\n  hint: " + hint;
  return s;
}

UserError::UserError(SourceLocation where, std::string what, std::string hint)
    : Error(format_diagnostic(where, what, hint)),
      where_(std::move(where)),
      message_(std::move(what)),
      hint_(std::move(hint)) {}

ParameterError::ParameterError(std::string parameter, std::string what, std::string hint)
    : Error(parameter + ": " + what),
      parameter_(std::move(parameter)),
      message_(std::move(what)),
      hint_(std::move(hint)) {}

// The public signature takes the message by value; Error stores a copy of it.
RunError::RunError(double time, std::string what)  // NOLINT(performance-unnecessary-value-param)
    : Error(what), time_(time) {}

}  // namespace piezosim
