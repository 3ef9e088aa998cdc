// libFuzzer target (c): the --set and [sweep] value parsers (overrides_input.hpp). Accepted or
// a UserError is the clean outcome; anything else is a finding.
#include "fuzz/overrides_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return -1;
  try {
    piezosim::fuzz::overrides_input(piezosim::fuzz::as_text(data, size));
  } catch (const piezosim::UserError&) {
    // The clean refusal.
  }
  return 0;
}
