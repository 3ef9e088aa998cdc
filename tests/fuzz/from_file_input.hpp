// Fuzz target (b), one input: trajectory.from_file's tables, CSV and HDF5. The first byte picks
// the format and the block's settings, the rest is the file, written to the work folder and
// read by a one-block scenario that is built and run for 50 ms (the table's instants are the
// block's time events). Shared by from_file_fuzzer.cpp and the regression tests.
//
// HDF5 (Debian's libhdf5, not instrumented) parses the bytes of a corrupt file itself: what it
// does there is reported in docs/reliability.md, "Fuzzing".
#pragma once

#include <string>
#include <string_view>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/scenario.hpp"
#include "fuzz/fuzz_support.hpp"

namespace piezosim::fuzz {

/// The block's settings for each value of the first byte (mod 4).
struct FromFileMode {
  const char* file;
  const char* settings;
};
inline constexpr FromFileMode kFromFileModes[] = {
    {"table.csv", "interpolation = \"linear\""},
    {"table.csv", "interpolation = \"hold\""},
    // A run file's signal: times from the dimension scale attached to dimension 0.
    {"table.h5", "dataset = \"/signals/src/y\""},
    {"table.h5", "dataset = \"/d\"\ntime_dataset = \"/t\""},
};

/// Runs `input` (mode byte, then the file) to the end. @throws UserError when it is refused.
inline void from_file_input(std::string_view input) {
  if (input.empty()) return;
  const FromFileMode& mode = kFromFileModes[static_cast<unsigned char>(input[0]) % 4];
  write_file(mode.file, input.substr(1));
  const std::string text =
      std::string("[simulation]\nt_end = 0.05\n\n[[block]]\nname = \"src\"\n") +
      "type = \"trajectory.from_file\"\nfile = \"" + mode.file + "\"\n" + mode.settings + "\n";
  const Scenario sc = parse_scenario(text, work_dir().file("from_file.toml"));
  auto diagram = Diagram::build(sc);
  Simulator sim(*diagram, sc);
  sim.run(nullptr);
}

}  // namespace piezosim::fuzz
