// The input/output pair an identification fits: two scalar signals of a run file (or of any
// HDF5 file laid out like one), read with their time axis.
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

/// Reads `input` and `output` of `file`: both scalar, finite and of one length. The times come
/// from the dimension scale attached to the input's first dimension (a run file's /time/<axis>);
/// with `need_times` a missing, non-increasing or differently sized axis is an error.
/// @throws UserError naming the file, the option (--input/--output) and what to fix.
LoggedPair read_logged_pair(const std::string& file, const std::string& input,
                            const std::string& output, bool need_times);

/// The samples of `pair` with from ≤ t ≤ to (all of them when `t` is empty).
std::size_t samples_in_window(const LoggedPair& pair, double from, double to);

}  // namespace piezosim::identify
