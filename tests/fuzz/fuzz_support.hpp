// Shared by the libFuzzer targets of tests/fuzz/. Every target checks one rule: an input is
// either accepted or refused with a UserError (exit status 2 in the CLI). Any other exception
// escapes LLVMFuzzerTestOneInput, where libFuzzer reports it as a crash: a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>

#include "output/hdf5_reader.hpp"
#include "support/cli.hpp"

namespace piezosim::fuzz {

/// The process's private folder (tests/support/cli.hpp's TempDir), made at the first call.
inline const testing::TempDir& work_dir() {
  static const testing::TempDir dir;
  return dir;
}

/// Writes `bytes` to `name` in work_dir(), byte for byte; returns its path.
inline std::string write_file(const std::string& name, std::string_view bytes) {
  const std::string path = work_dir().file(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

/// The fuzzers read HDF5 files in their own process, not in piezosim-hdf5-reader: libFuzzer
/// measures coverage, and the sanitizers watch, only there. So an input that crashes HDF5 itself
/// crashes the fuzzer (tests/fuzz/README.md, "HDF5's own crashes"); the library reads a user's
/// file in the reading process, where that is an Error.
/// PZ_FUZZ_HDF5_ISOLATION=helper keeps the library's default instead: a run that feeds the
/// product's own path (the reading process) with corrupt files, blind to HDF5's coverage; a
/// sanitizer report of the helper shows only in the log ("ERROR: AddressSanitizer").
inline void read_hdf5_in_process() {
  const char* choice = std::getenv("PZ_FUZZ_HDF5_ISOLATION");
  if (choice != nullptr && std::string_view(choice) == "helper") return;
  set_default_hdf5_isolation(Hdf5Isolation::in_process);
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace piezosim::fuzz
