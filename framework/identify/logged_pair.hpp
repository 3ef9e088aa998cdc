// The input/output pair an identification fits: two scalar signals of a run file (or of any
// HDF5 file laid out like one), with their time axis. output/logged_pair_file.hpp reads it.
#pragma once

#include <string>
#include <vector>

namespace piezosim::identify {

struct LoggedPair {
  std::string file;       ///< the HDF5 file, as given
  std::string input;      ///< dataset path of u ("/signals/u/y")
  std::string output;     ///< dataset path of y
  std::vector<double> t;  ///< sample times, s (empty when the input has no time axis)
  std::vector<double> u;
  std::vector<double> y;
};

/// The samples of `pair` with from ≤ t ≤ to (all of them when `t` is empty).
std::size_t samples_in_window(const LoggedPair& pair, double from, double to);

}  // namespace piezosim::identify
