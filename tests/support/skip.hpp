// A test case whose tool is missing (mpirun, h5clear, h5py) skips itself instead of passing.
//
// ctest runs each doctest case in a process of its own with PZ_SKIP_RETURN_CODE set (tests/
// CMakeLists.txt); a process whose cases all passed but one skipped exits with that code, which
// ctest's SKIP_RETURN_CODE reports as "Skipped". A failure still fails. Run by hand, without the
// variable, the binary's exit status is doctest's.
#pragma once

#include <doctest/doctest.h>

#include <string>

namespace piezosim::testing {

/// Whether a test case of this process called skip().
inline bool& skip_requested() {
  static bool requested = false;
  return requested;
}

/// Marks the running test case skipped (the caller returns right after): `reason` says what
/// is missing.
inline void skip(const std::string& reason) {
  skip_requested() = true;
  MESSAGE("SKIPPED: " << reason);
}

}  // namespace piezosim::testing
