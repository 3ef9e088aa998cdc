#include "output/logged_pair_file.hpp"

#include <cmath>
#include <optional>

#include "framework/error.hpp"
#include "output/hdf5_reader.hpp"

namespace piezosim::identify {

namespace {

[[noreturn]] void fail(const std::string& file, std::string what, std::string hint = {}) {
  throw UserError(SourceLocation{file, 0, 0}, std::move(what), std::move(hint));
}

/// The signals of the run file, for messages.
std::string available_signals(const Hdf5Reader& reader) {
  const std::vector<std::string> names = reader.datasets("/signals");
  if (names.empty()) return "the file has no /signals datasets";
  std::string s = "the signals in " + reader.path() + " are:";
  for (const std::string& n : names) s += "\n    " + n;
  return s;
}

std::vector<double> read_signal(const Hdf5Reader& reader, const std::string& path,
                                const std::string& option) {
  const std::string& file = reader.path();
  if (path.empty() || path.front() != '/') {
    fail(file, option + ": '" + path + "' is not an absolute dataset path",
         "write it as /signals/<block>/<port>; " + available_signals(reader));
  }
  if (!reader.has_dataset(path)) {
    fail(file, option + ": no dataset '" + path + "' in " + file, available_signals(reader));
  }
  Hdf5Matrix m;
  try {
    m = reader.read(path);
  } catch (const Error& e) {
    fail(file, option + ": " + e.what());
  }
  if (m.cols != 1) {
    fail(file,
         option + ": '" + path + "' has width " + std::to_string(m.cols) +
             "; identify needs a scalar signal",
         "split the vector with a math.demux block and log one element");
  }
  std::vector<double> v = m.column(0);
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) {
      fail(file, option + ": '" + path + "' holds a non-finite value at row " + std::to_string(k));
    }
  }
  return v;
}

std::vector<double> read_times(const Hdf5Reader& reader, const std::string& input,
                               std::size_t rows) {
  const std::string& file = reader.path();
  const std::string scale = reader.dimension_scale(input, 0);
  if (scale.empty()) {
    fail(file, "--input: '" + input + "' has no time axis (no dimension scale on its rows)",
         "pass a signal of a run file (/signals/<block>/<port>, which refers to its /time axis)");
  }
  const Hdf5Matrix m = reader.read(scale);
  if (m.cols != 1 || m.rows != rows) {
    fail(file, "--input: the time axis " + scale + " has " + std::to_string(m.rows) +
                   " rows for the " + std::to_string(rows) + " samples of " + input);
  }
  std::vector<double> t = m.column(0);
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]) || (k > 0 && !(t[k] > t[k - 1]))) {
      fail(file,
           "the time axis " + scale + " is not strictly increasing at row " + std::to_string(k),
           "identify needs one sample per time; log with a [log] period");
    }
  }
  return t;
}

}  // namespace

LoggedPair read_logged_pair(const std::string& file, const std::string& input,
                            const std::string& output, bool need_times) {
  std::optional<Hdf5Reader> reader;
  try {
    reader.emplace(file);
  } catch (const Error& e) {
    fail(file, std::string("cannot open the run file: ") + e.what(),
         "pass the .h5 file written by `piezosim run`");
  }
  LoggedPair pair{file, input, output, {}, {}, {}};
  // Past the open, what HDF5 says of the file (a lookup that fails, a time axis that cannot be
  // read, HDF5 crashing in the reading process on a corrupt file) is still the user's file's
  // fault: a user error (status 2), not a failed identification.
  try {
    pair.u = read_signal(*reader, input, "--input");
    pair.y = read_signal(*reader, output, "--output");
    if (pair.u.size() != pair.y.size()) {
      fail(file,
           "--input " + input + " has " + std::to_string(pair.u.size()) + " rows but --output " +
               output + " has " + std::to_string(pair.y.size()),
           "log both signals on one rate: give [log] a period");
    }
    if (pair.u.empty()) fail(file, "the signals are empty; nothing to identify");
    if (need_times) pair.t = read_times(*reader, input, pair.u.size());
  } catch (const UserError&) {
    throw;
  } catch (const Error& e) {
    fail(file, std::string("cannot read the run file: ") + e.what(),
         "check the file with h5dump, or write it again with `piezosim run`");
  }
  return pair;
}

}  // namespace piezosim::identify
