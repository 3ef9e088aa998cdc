// Internal to output/: the HDF5 helpers every file writer and reader here shares (the run log
// hdf5_log.cpp, the reader hdf5_reader.cpp, the sweep file sweep_file.cpp): the error stack as
// an exception, ownership of ids (H5Id, hdf5_handle.hpp), property lists, UTF-8 string types
// and attributes. Include only from output/*.cpp: it includes <hdf5.h>.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "output/hdf5_handle.hpp"

namespace piezosim::hdf5 {

/// Turns off HDF5's printing of its error stack on stderr: errors become exceptions carrying the
/// same information instead. The setting is per thread in a thread-safe HDF5 build, so every
/// entry point calls this (it is cheap) rather than relying on the thread that opened the file.
void silence_errors();

/// The description of the innermost (first detected) entry of the HDF5 error stack, e.g.
/// "H5Fcreate: unable to open file: name = '/x/run.h5', errno = 2, …", which is the one that
/// says what actually went wrong. Clears the stack.
std::string error_detail();

/// How the failures of one file read: "<prefix>: <what> (<error_detail()>)", or without the
/// detail (the stack is cleared either way). Every helper below throws Error through it.
class Failure {
 public:
  Failure(std::string prefix, bool with_detail)
      : prefix_(std::move(prefix)), detail_(with_detail) {}

  [[noreturn]] void fail(const std::string& what) const;
  void check(herr_t status, const std::string& what) const {
    if (status < 0) fail(what);
  }
  /// `id` owned, closed by `close`; fails with `what` when the call that made it failed.
  H5Id own(hid_t id, H5Id::CloseFn close, const std::string& what) const {
    if (id < 0) fail(what);
    return H5Id(id, close);
  }

  H5Id plist(hid_t cls) const;
  /// A creation property list without object modification times, so that the same content
  /// gives the same file bytes (times are the only run-dependent bytes HDF5 would add).
  H5Id untimed_plist(hid_t cls) const;
  /// A UTF-8 string type: variable-length (size 0), or fixed-length of `size` bytes.
  H5Id utf8_type(std::size_t size = 0) const;
  H5Id scalar_space() const;

  /// Scalar attributes `name` of `object` (`where` names the object in messages: "/meta");
  /// an attribute of that name is replaced (deleted, then created).
  void attribute(hid_t object, const std::string& where, const std::string& name,
                 const std::string& value) const;
  void attribute(hid_t object, const std::string& where, const std::string& name,
                 double value) const;
  void attribute(hid_t object, const std::string& where, const std::string& name,
                 std::int64_t value) const;
  /// A 1-D attribute of variable-length UTF-8 strings.
  void attribute(hid_t object, const std::string& where, const std::string& name,
                 const std::vector<std::string>& values) const;

 private:
  std::string prefix_;
  bool detail_;
};

}  // namespace piezosim::hdf5
