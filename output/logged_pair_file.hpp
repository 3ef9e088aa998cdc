// Reads the input/output pair of an identification (framework/identify/logged_pair.hpp) from a
// run file: HDF5 stays in output/.
#pragma once

#include <string>

#include "framework/identify/logged_pair.hpp"

namespace piezosim::identify {

/// Reads `input` and `output` of `file`: both scalar, finite and of one length. The times come
/// from the dimension scale attached to the input's first dimension (a run file's /time/<axis>);
/// with `need_times` a missing, non-increasing or differently sized axis is an error.
/// @throws UserError naming the file, the option (--input/--output) and what to fix.
LoggedPair read_logged_pair(const std::string& file, const std::string& input,
                            const std::string& output, bool need_times);

}  // namespace piezosim::identify
