// Reading HDF5 files (serial HDF5 C API): numeric datasets, the list of what a file holds, time
// axes and string attributes. Used by trajectory.from_file, afm.topography and `piezosim
// identify`; independent of the writers (hdf5_log.hpp).
//
// Every HDF5 call is checked; a failure throws piezosim::Error naming the file and the dataset,
// with the innermost message of HDF5's error stack. A file left by a killed run (still marked
// as open for SWMR writing) is opened read-only in SWMR-read mode.
//
// The files read here come from users (a rig's data, a colleague's run), and HDF5 1.10 itself
// crashes on some corrupt ones (docs/reliability.md, bug 8). So by default HDF5 reads the file
// in a child process, piezosim-hdf5-reader, which sends back what was asked: a crash there is an
// Error naming the file and the signal, and this process carries on (or exits with status 2).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace piezosim {

namespace hdf5 {
class FileAccess;
}

/// A float64 dataset read as a row-major matrix (a 1-D dataset is one column, a scalar 1×1).
struct Hdf5Matrix {
  std::vector<double> data;
  std::size_t rows = 0;
  std::size_t cols = 0;
  double at(std::size_t r, std::size_t c) const { return data[r * cols + c]; }
  /// Column `c` as a vector. @throws Error when c ≥ cols.
  std::vector<double> column(std::size_t c) const;
};

/// Where a Hdf5Reader runs HDF5 on its file.
enum class Hdf5Isolation {
  /// In piezosim-hdf5-reader, a child process started for each reader (one process start,
  /// ~15 ms on the 2-core VM of docs/reliability.md): HDF5 crashing on a corrupt file is an
  /// Error, not the end of this process. The default.
  helper,
  /// In this process: no child, but a file that crashes HDF5 crashes the caller. For callers
  /// that read only files they trust, and the fuzzers (which measure coverage in-process).
  in_process,
};

/// The isolation of every Hdf5Reader constructed without one (initially `helper`).
Hdf5Isolation default_hdf5_isolation();
void set_default_hdf5_isolation(Hdf5Isolation isolation);

class Hdf5Reader {
 public:
  /// Opens `path` read-only. @throws Error when the file does not exist or is not HDF5, or when
  /// the helper cannot be started (the message names the program and PIEZOSIM_HDF5_READER).
  explicit Hdf5Reader(const std::string& path, Hdf5Isolation isolation = default_hdf5_isolation());
  ~Hdf5Reader();
  Hdf5Reader(Hdf5Reader&&) noexcept;
  Hdf5Reader& operator=(Hdf5Reader&&) noexcept;

  const std::string& path() const { return path_; }

  /// Whether `dataset` (an absolute path such as "/signals/u/y") names a dataset.
  bool has_dataset(const std::string& dataset) const;

  /// The absolute paths of every dataset under `group` (recursively, in name order), except the
  /// dimension scales under /signals (the netCDF view of the time axes and widths; the axes are
  /// listed as /time/<axis>); empty when the group does not exist.
  std::vector<std::string> datasets(const std::string& group = "/") const;

  /// The most values read() takes by default: 2^27 doubles, 1 GiB in memory. A corrupt or
  /// mistaken dataset (10^12 rows) is refused from its dimensions, before anything is allocated.
  static constexpr std::size_t kMaxValues = std::size_t{1} << 27;

  /// Reads a numeric dataset of rank 0, 1 or 2, converted to double.
  /// @throws Error (naming file and dataset) when it is absent, of higher rank, not numeric,
  /// holds more than `max_values` values (the message gives both), or cannot be read.
  Hdf5Matrix read(const std::string& dataset, std::size_t max_values = kMaxValues) const;

  /// The absolute path of the dimension scale attached to dimension `dim` of `dataset` (a run
  /// file's signal has its /time/<axis> on dimension 0); "" when none is attached.
  /// @throws Error when the dataset is absent or its scales cannot be read.
  std::string dimension_scale(const std::string& dataset, unsigned dim) const;

  /// A string attribute of an object ("" when the attribute is absent).
  std::string string_attribute(const std::string& object, const std::string& name) const;

  /// Closes the file (and ends the reading process) now, which the destructor does silently.
  /// @throws Error when that did not end cleanly: HDF5 could not close the file, or the reading
  /// process ended with a signal or a nonzero status (a sanitizer's report in the asan build).
  /// Any later call throws Error.
  void close();

 private:
  hdf5::FileAccess& access() const;

  std::string path_;
  std::unique_ptr<hdf5::FileAccess> access_;  // one reader is used by one thread at a time
};

}  // namespace piezosim
