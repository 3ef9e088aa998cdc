// Internal to output/: the two ways a Hdf5Reader (hdf5_reader.hpp) reads a file.
//
// DirectAccess calls HDF5 in this process. HelperAccess asks piezosim-hdf5-reader, a child
// process that runs DirectAccess on the file (output/helper/), over a socket: HDF5 1.10 itself
// crashes on some corrupt files (a local heap whose size it fails to allocate is copied into
// NULL inside H5Lexists; docs/reliability.md, bug 8), and in the child such a crash is an Error
// naming the file, not the end of the run.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "output/hdf5_reader.hpp"

namespace piezosim::hdf5 {

/// What a Hdf5Reader asks of one open file; every failure throws Error naming the file.
class FileAccess {
 public:
  virtual ~FileAccess() = default;
  virtual bool has_dataset(const std::string& dataset) = 0;
  virtual std::vector<std::string> datasets(const std::string& group) = 0;
  virtual Hdf5Matrix read(const std::string& dataset, std::size_t max_values) = 0;
  virtual std::string dimension_scale(const std::string& dataset, unsigned dim) = 0;
  virtual std::string string_attribute(const std::string& object, const std::string& name) = 0;
  /// Ends the access; throws Error when it did not end cleanly (Hdf5Reader::close()).
  virtual void close() = 0;
};

/// Opens `path` with HDF5 in this process.
std::unique_ptr<FileAccess> open_direct(const std::string& path);

/// Opens `path` in a new piezosim-hdf5-reader process (found by helper_program()).
std::unique_ptr<FileAccess> open_in_helper(const std::string& path);

/// The helper program: $PIEZOSIM_HDF5_READER when set, else piezosim-hdf5-reader beside
/// libpiezosim.so (the build tree) or in its piezosim/ folder (an installation).
std::string helper_program();

/// The helper's side: opens `path` directly and answers the requests arriving on the socket `fd`
/// until the other end closes it. Returns the helper's exit status.
int serve(int fd, const std::string& path);

}  // namespace piezosim::hdf5
