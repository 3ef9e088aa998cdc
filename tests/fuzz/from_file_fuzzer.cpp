// libFuzzer target (b): trajectory.from_file's CSV and HDF5 tables (from_file_input.hpp). A
// finished run or a UserError is the clean outcome; anything else is a finding.
#include "fuzz/from_file_input.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  piezosim::fuzz::read_hdf5_in_process();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return -1;
  try {
    piezosim::fuzz::from_file_input(piezosim::fuzz::as_text(data, size));
  } catch (const piezosim::UserError&) {
    // The clean refusal.
  }
  return 0;
}
