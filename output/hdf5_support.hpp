// Internal to output/: the HDF5 helpers every file writer and reader here shares (the run log
// hdf5_log.cpp, the reader hdf5_reader.cpp, the sweep file sweep_file.cpp): the error stack as
// an exception, ownership of ids (H5Id, hdf5_handle.hpp), property lists, UTF-8 string types
// and attributes, and the pieces of the netCDF-4 / CF layout every writer here shares
// (docs/postprocessing.md, "The HDF5 layout"). Include only from output/*.cpp: it includes
// <hdf5.h>.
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

// ---- The netCDF-4 data model and CF conventions ------------------------------------------------
// netCDF-4 reads an HDF5 file as it is when every dimension of every dataset has a dimension scale
// that is visible from the dataset's group (the group itself or one above it); xarray makes a
// coordinate of a scale only when it is in the dataset's own group. CF names the attributes.

/// CF's attribute names, the only ones the files use ("unit" is gone: one name only).
inline constexpr const char* kUnitsAttribute = "units";
inline constexpr const char* kLongNameAttribute = "long_name";
/// The value of the root attribute `Conventions`.
inline constexpr const char* kConventions = "CF-1.10";

/// Root attribute Conventions = "CF-1.10" on the file (or root group) `file`.
void write_conventions(const Failure& f, hid_t file);
/// CF's `units` and, unless empty, `long_name` of a dataset (`where` names it in messages).
void write_cf_attributes(const Failure& f, hid_t dataset, const std::string& where,
                         const std::string& units, const std::string& long_name);
/// Makes the 1-D `dataset` a coordinate variable: a dimension scale named `name`, which is the
/// netCDF dimension's name (netCDF-4 and h5netcdf name a dimension after the scale's link name, so
/// `name` should be the dataset's own link name).
void make_coordinate(const Failure& f, hid_t dataset, const std::string& where,
                     const std::string& name);
/// A time coordinate: make_coordinate(), `units` = "s", `long_name`, `standard_name` = "time"
/// and `axis` = "T" (CF 4.4).
void make_time_coordinate(const Failure& f, hid_t dataset, const std::string& where,
                          const std::string& name, const std::string& long_name);
/// Creates `group`/`name`, a netCDF dimension of `length` that is no variable (netCDF-4's own
/// convention: a scale whose NAME starts "This is a netCDF dimension but not a netCDF
/// variable."): ncdump lists it under `dimensions:` only and xarray makes no coordinate of it.
/// It holds no data (nothing is allocated).
H5Id create_plain_dimension(const Failure& f, hid_t group, const std::string& where,
                            const std::string& name, hsize_t length);
/// Attaches `scale` to dimension `index` of `dataset` and labels that dimension `label` (the
/// label h5py shows as ds.dims[index].label; netCDF ignores it).
void attach_dimension(const Failure& f, hid_t dataset, const std::string& where, hid_t scale,
                      unsigned index, const std::string& label);

}  // namespace piezosim::hdf5
