// The file `piezosim frequency-response -o OUT.h5` writes:
//   /scenario                                the scenario as run (text)
//   /frequency_response/<block>/frequency    Hz, N values (a dimension scale)
//   /frequency_response/<block>/magnitude    |G(j2πf)|, N × outputs × inputs
//   /frequency_response/<block>/phase        deg, unwrapped along frequency, N × outputs × inputs
// with string attributes `outputs` and `inputs` on the block's group naming each channel
// ("y", "x[3]").
#pragma once

#include <string>
#include <vector>

namespace piezosim {

struct FrequencyResponseTable {
  std::string block;
  std::vector<double> frequency;  ///< Hz
  std::vector<std::string> outputs;
  std::vector<std::string> inputs;
  std::vector<double> magnitude;  ///< row-major N × outputs × inputs
  std::vector<double> phase;      ///< deg, same layout
};

/// Creates (or truncates) `path` with the layout above. @throws Error naming the file.
void write_frequency_response(const std::string& path, const std::string& scenario_text,
                              const FrequencyResponseTable& table);

}  // namespace piezosim
