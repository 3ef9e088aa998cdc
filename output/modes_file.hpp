// The file `piezosim modal -o OUT.h5` writes: per structural block
//   /modes/<block>/frequencies  (k)          undamped natural frequencies, Hz
//   /modes/<block>/x            (points)     positions from the fixed end, m (a dimension scale)
//   /modes/<block>/shapes       (k × points) mass-normalised mode shapes, x attached to dim 1
#pragma once

#include <string>
#include <vector>

namespace piezosim {

struct ModesRecord {
  std::string block;
  std::vector<double> frequencies;
  std::vector<double> x;
  std::vector<double> shapes;  ///< row-major, frequencies.size() × x.size()
};

/// Writes (truncates) `path`; throws piezosim::Error naming the file when HDF5 fails.
void write_modes_file(const std::string& path, const std::vector<ModesRecord>& records);

}  // namespace piezosim
