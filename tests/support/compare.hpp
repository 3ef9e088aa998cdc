// Small helpers of scenario tests: editing a scenario's text in place, comparing results bit
// for bit.
#pragma once

#include <doctest/doctest.h>

#include <cstring>
#include <string>
#include <vector>

namespace piezosim::testing {

/// `text` with the first `from` replaced by `to`; fails the test when `from` is absent.
inline std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE_MESSAGE(pos != std::string::npos, "test bug: '" << from << "' not in the text");
  return text.replace(pos, from.size(), to);
}

/// The same double, bit for bit (NaN equals NaN).
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// The same doubles, bit for bit (NaN equals NaN).
inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

}  // namespace piezosim::testing
