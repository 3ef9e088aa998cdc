// Internal to framework/sweep/: a string as a TOML basic string, for override text.
#pragma once

#include <string>

namespace piezosim::internal {

/// `s` in double quotes with TOML's escapes.
std::string toml_quote(const std::string& s);

}  // namespace piezosim::internal
