// libFuzzer target (a): the scenario loader and the diagram build, subsystems included
// (scenario_input.hpp). A built diagram or a UserError is the clean outcome; any other
// exception, a crash, a hang, a leak or a sanitizer report is a finding (tests/fuzz/README.md).
#include "fuzz/scenario_input.hpp"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  piezosim::fuzz::read_hdf5_in_process();
  piezosim::fuzz::prepare_scenario_files();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(piezosim::fuzz::as_text(data, size));
  if (piezosim::fuzz::loads_plugins(text)) return -1;  // not added to the corpus
  try {
    piezosim::fuzz::scenario_input(text);
  } catch (const piezosim::UserError&) {
    // The clean refusal.
  }
  return 0;
}
