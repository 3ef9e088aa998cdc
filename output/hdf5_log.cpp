// The HDF5 run file; see hdf5_log.hpp for the layout contract.
//
// Life cycle of the file:
//   constructor  H5Fcreate (latest format, so that SWMR is possible) and /scenario
//   begin()      every group, dataset, attribute and dimension scale, then H5Fstart_swmr_write.
//                HDF5 1.10 forbids creating objects or attributes in SWMR mode, which is why the
//                whole layout (including /meta with status = "running") exists before it.
//   flush()      H5Dset_extent, then H5Dwrite_chunk for whole chunks and a hyperslab H5Dwrite
//                for the rest, per dataset; then H5Fflush. SWMR orders the
//                metadata writes so that the file on disk is consistent after every flush.
//   flush_if_full()  the same for each full chunk, except that H5Fflush waits until the last
//                one is kFlushInterval old.
//   close()      flush, H5Fclose (clears the SWMR marks), reopen normally, /meta, /metrics and
//                /images (output/hdf5_images.cpp).
#include "output/hdf5_log.hpp"

#include <chrono>
#include <filesystem>

#include <hdf5.h>
#include <hdf5_hl.h>

#include <algorithm>
#include <bit>
#include <limits>
#include <set>
#include <type_traits>
#include <utility>

#include "framework/error.hpp"
#include "framework/scenario.hpp"
#include "output/hdf5_images.hpp"
#include "output/hdf5_support.hpp"

namespace piezosim {

namespace {

/// Largest chunk of a signal dataset. kChunkRows rows of a wide signal would make chunks (and the
/// chunk cache) needlessly large; halving keeps chunk_rows a divisor of kChunkRows, so the
/// flush_if_full() writes stay chunk-aligned.
constexpr std::size_t kMaxChunkBytes = std::size_t{1} << 20;

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The run log's failures: "HDF5 run file '<path>': <what> (<HDF5's own description>)".
hdf5::Failure failure(const std::string& path) {
  return hdf5::Failure("HDF5 run file '" + path + "'", true);
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  failure(path).fail(what);
}

/// Misuse of the class (not an HDF5 failure): no HDF5 detail to add.
[[noreturn]] void misuse(const std::string& path, const std::string& what) {
  throw Error("HDF5 run file '" + path + "': " + what);
}

void check(herr_t status, const std::string& path, const std::string& what) {
  if (status < 0) fail(path, what);
}

H5Id own(hid_t id, H5Id::CloseFn close, const std::string& path, const std::string& what) {
  if (id < 0) fail(path, what);
  return H5Id(id, close);
}

/// File access: the latest format is what SWMR requires (check-summed metadata, v2 object
/// headers, extensible-array chunk indices). File locking is best effort so that the log still
/// works on file systems without flock (some NFS / container mounts).
H5Id make_fapl(const std::string& path) {
  H5Id fapl = failure(path).plist(H5P_FILE_ACCESS);
  check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), path,
        "cannot select the latest file format");
  check(H5Pset_file_locking(fapl.get(), true, true), path, "cannot configure file locking");
  return fapl;
}

H5Id create_group(hid_t parent, const std::string& name, const std::string& where, hid_t gcpl,
                  const std::string& path) {
  return own(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT), H5Gclose, path,
             "cannot create group " + where);
}

/// Opens `name` in `parent` when it exists, else creates it.
H5Id open_or_create_group(hid_t parent, const std::string& name, const std::string& where,
                          hid_t gcpl, const std::string& path) {
  const htri_t exists = H5Lexists(parent, name.c_str(), H5P_DEFAULT);
  if (exists < 0) fail(path, "cannot look up " + where);
  if (exists > 0) {
    return own(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose, path,
               "cannot open group " + where);
  }
  return create_group(parent, name, where, gcpl, path);
}

/// Group and dataset names become HDF5 link names: '/' would silently create a deeper path and
/// "." names the parent itself, so both are refused with a message naming the culprit.
void check_name(const std::string& name, const std::string& role, const std::string& path) {
  if (name.empty() || name == "." || name.find('/') != std::string::npos) {
    misuse(path, "invalid " + role + " name '" + name + "' (must be non-empty, not '.', no '/')");
  }
}

std::string signal_where(const LoggedSignal& s) { return "/signals/" + s.block + "/" + s.port; }

/// The netCDF dimension of a signal's `width` columns, /signals/width_<width>.
std::string width_dimension_name(int width) { return "width_" + std::to_string(width); }

/// Rows per chunk for a signal of `width` columns: kChunkRows, halved while the chunk is over
/// kMaxChunkBytes (never below one row).
hsize_t chunk_rows_for(int width) {
  std::size_t rows = Hdf5Log::kChunkRows;
  const std::size_t row_bytes = static_cast<std::size_t>(width) * sizeof(double);
  while (rows > 1 && rows * row_bytes > kMaxChunkBytes) rows /= 2;
  return rows;
}

/// Dataset creation for an appendable float64 dataset: chunked, no times, NaN fill. The NaN fill
/// makes a row that was counted in the extent but whose data never reached the disk (a kill in
/// the middle of a flush) read as NaN instead of a plausible-looking 0.
///
/// `gzip_level` 1–9 ([log] compression = "gzip"): the shuffle filter, then deflate. Shuffling
/// the bytes of the doubles by significance first puts the slowly changing sign and exponent
/// bytes of neighbouring samples side by side, which is what makes float data compress.
H5Id make_append_dcpl(int rank, const hsize_t* chunk, int gzip_level, const std::string& path) {
  H5Id dcpl = failure(path).untimed_plist(H5P_DATASET_CREATE);
  check(H5Pset_chunk(dcpl.get(), rank, chunk), path, "cannot set the chunk size");
  if (gzip_level > 0) {
    check(H5Pset_shuffle(dcpl.get()), path, "cannot set the shuffle filter");
    check(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(gzip_level)), path,
          "cannot set the gzip (deflate) filter");
  }
  const double fill = std::numeric_limits<double>::quiet_NaN();
  check(H5Pset_fill_value(dcpl.get(), H5T_NATIVE_DOUBLE, &fill), path, "cannot set fill value");
  return dcpl;
}

/// Dataset access: a chunk cache of two chunks. One flush writes at most kChunkRows rows, which
/// touch at most two chunks when flushes are not chunk-aligned (an explicit flush()); the default
/// 1 MiB per dataset would keep up to 1 MiB of stale chunks alive for every logged signal.
H5Id make_append_dapl(std::size_t chunk_bytes, const std::string& path) {
  H5Id dapl = failure(path).plist(H5P_DATASET_ACCESS);
  check(H5Pset_chunk_cache(dapl.get(), 13, 2 * chunk_bytes, 1.0), path,
        "cannot set the chunk cache");
  return dapl;
}

/// Writes rows [first, first + count) of a 1-D (width 0) or 2-D dataset from `data` through a
/// hyperslab selection (HDF5's ordinary path: the chunk cache, the fill value, conversion).
void write_rows(hid_t dataset, int rank, hsize_t width, std::uint64_t first, std::size_t count,
                const double* data, const std::string& where, const std::string& path) {
  H5Id file_space =
      own(H5Dget_space(dataset), H5Sclose, path, "cannot get the dataspace of " + where);
  const hsize_t start[2] = {first, 0};
  const hsize_t counts[2] = {count, width};
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, counts, nullptr),
        path, "cannot select rows in " + where);
  H5Id memory_space = own(H5Screate_simple(rank, counts, nullptr), H5Sclose, path,
                          "cannot create a memory dataspace for " + where);
  check(
      H5Dwrite(dataset, H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT, data),
      path, "cannot write rows to " + where);
}

/// Appends `rows` rows of `width` doubles from `data` at row `first` of a 1-D (width 0) or 2-D
/// dataset whose chunks hold `chunk_rows` rows, extending it first.
///
/// Whole chunks go straight to the file (H5Dwrite_chunk). Through H5Dwrite, HDF5 would first
/// allocate each new chunk in its cache, fill it with the NaN fill value and copy the rows in: a
/// fifth of W1's writing time. The bytes are the same, since the datasets are IEEE little-endian
/// doubles, as doubles are in memory here. Rows before the first chunk boundary (after an
/// explicit flush()) and after the last (a chunk still filling) take the ordinary path, and so
/// does everything of a compressed dataset (`filtered`): a direct write would bypass its filters.
void write_new_rows(hid_t dataset, int rank, hsize_t width, std::uint64_t first, std::size_t rows,
                    hsize_t chunk_rows, bool filtered, const double* data, const std::string& where,
                    const std::string& path);

void append_rows(hid_t dataset, int rank, hsize_t width, std::uint64_t first, std::size_t rows,
                 hsize_t chunk_rows, bool filtered, const double* data, const std::string& where,
                 const std::string& path) {
  static_assert(std::endian::native == std::endian::little,
                "direct chunk writes assume that doubles are IEEE little-endian in memory");
  const hsize_t new_dims[2] = {first + rows, width};
  check(H5Dset_extent(dataset, new_dims), path, "cannot extend " + where);
  try {
    write_new_rows(dataset, rank, width, first, rows, chunk_rows, filtered, data, where, path);
  } catch (const Error&) {
    // A write that failed (a full disk) must not leave the extent counting rows whose data never
    // reached the file: they would read as the NaN fill. Shrinking rewrites the dataset's header
    // in place, which needs no new space; if even that fails, the NaN fill marks the rows.
    const hsize_t old_dims[2] = {first, width};
    H5Dset_extent(dataset, old_dims);
    throw;
  }
}

/// append_rows() after the extent is set: the rows through H5Dwrite_chunk where they fill whole
/// chunks (of an unfiltered dataset), through the chunk cache otherwise.
void write_new_rows(hid_t dataset, int rank, hsize_t width, std::uint64_t first, std::size_t rows,
                    hsize_t chunk_rows, bool filtered, const double* data, const std::string& where,
                    const std::string& path) {
  if (filtered) {
    write_rows(dataset, rank, width, first, rows, data, where, path);
    return;
  }
  const std::size_t row_values = rank == 1 ? 1 : static_cast<std::size_t>(width);
  const std::size_t head =
      std::min<std::size_t>(rows, (chunk_rows - first % chunk_rows) % chunk_rows);
  if (head > 0) write_rows(dataset, rank, width, first, head, data, where, path);
  std::size_t done = head;
  for (; rows - done >= chunk_rows; done += chunk_rows) {
    const hsize_t offset[2] = {first + done, 0};
    check(H5Dwrite_chunk(dataset, H5P_DEFAULT, 0, offset, chunk_rows * row_values * sizeof(double),
                         data + done * row_values),
          path, "cannot write rows to " + where);
  }
  if (done < rows) {
    write_rows(dataset, rank, width, first + done, rows - done, data + done * row_values, where,
               path);
  }
}

}  // namespace

Hdf5Log::Hdf5Log(const std::string& path, const std::string& scenario_text, Naming naming)
    : path_(path),
      file_path_(naming == Naming::kAtFirstRow ? path + ".partial" : path),
      named_(naming == Naming::kAtOnce),
      scenario_text_(scenario_text) {
  hdf5::silence_errors();
  // Truncating a file of a few MB costs ext4 5 ms, a fifth of a short run; unlinking it costs
  // 1 ms. Only a regular file is removed: through a symlink, TRUNC writes where it points.
  std::error_code ignored;
  if (std::filesystem::symlink_status(file_path_, ignored).type() ==
      std::filesystem::file_type::regular) {
    std::filesystem::remove(file_path_, ignored);  // on failure, H5Fcreate reports the problem
  }
  H5Id fapl = make_fapl(path_);
  // A file creation list is also a group creation list (for the root group): no times there too.
  H5Id fcpl = failure(path_).untimed_plist(H5P_FILE_CREATE);
  file_ = own(H5Fcreate(file_path_.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose, path_,
              "cannot create file");

  // A fixed-length string (NUL-terminated): writing one variable-length string makes HDF5 set
  // up a global heap collection, which cost 7 ms here, longer than a whole W1 simulation.
  // Readers (h5py, piezosim.open) read both kinds alike.
  H5Id type = own(H5Tcopy(H5T_C_S1), H5Tclose, path_, "cannot create a string type");
  check(H5Tset_size(type.get(), scenario_text_.size() + 1), path_,
        "cannot size the /scenario string type");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), path_, "cannot set the string padding");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), path_, "cannot make a UTF-8 string type");
  H5Id space = failure(path_).scalar_space();
  H5Id dcpl = failure(path_).untimed_plist(H5P_DATASET_CREATE);
  H5Id dataset = own(H5Dcreate2(file_.get(), "scenario", type.get(), space.get(), H5P_DEFAULT,
                                dcpl.get(), H5P_DEFAULT),
                     H5Dclose, path_, "cannot create /scenario");
  check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, scenario_text_.c_str()),
        path_, "cannot write /scenario");
  check(dataset.reset(), path_, "cannot close /scenario");
  hdf5::write_conventions(failure(path_), file_.get());
}

Hdf5Log::~Hdf5Log() {
  if (closed_) return;
  if (!named_) {
    try {
      name_at_first_row();  // a row buffered but not yet handed on is a row logged
    } catch (...) {
      // Not renamed: discarded below like a log without rows.
    }
    if (!named_) {
      discard();  // nothing was logged: `path` keeps what it held
      return;
    }
  }
  closed_ = true;
  try {
    // Datasets are only created when the engine got as far as begin(): a log abandoned before
    // that is closed as is, with its /meta saying why it holds no signals.
    finish({{"status", MetaValue::of(std::string("incomplete"))}}, {}, /*make_layout=*/false);
  } catch (...) {
    // A destructor must not throw; the members' H5Id destructors still release every id.
  }
}

int Hdf5Log::add_time_axis(const std::string& name) {
  if (begun_ || closed_) misuse(path_, "add_time_axis('" + name + "') after begin()");
  check_name(name, "time axis", path_);
  for (const auto& a : axes_) {
    if (a.name == name) misuse(path_, "time axis '" + name + "' declared twice");
  }
  Axis axis;
  axis.name = name;
  axes_.push_back(std::move(axis));
  return static_cast<int>(axes_.size() - 1);
}

void Hdf5Log::set_compression(int gzip_level) {
  if (begun_ || closed_) misuse(path_, "set_compression() after begin()");
  if (gzip_level < 0 || gzip_level > 9) {
    misuse(path_, "gzip level " + std::to_string(gzip_level) + " (must be 0 to 9)");
  }
  if (gzip_level > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0) {
    throw Error(path_ + ": this HDF5 library has no gzip (deflate) filter");
  }
  gzip_level_ = gzip_level;
}

void Hdf5Log::configure(const LogSpec& spec) {
  set_compression(spec.gzip_level);
  // A logged exposed output of a subsystem is /signals/<subsystem>/<port> (issue #12).
  for (const LogAlias& alias : spec.aliases) {
    add_signal_alias(alias.inner.block, alias.inner.port, alias.subsystem, alias.port,
                     alias.inner_listed);
  }
}

void Hdf5Log::add_signal_alias(const std::string& block, const std::string& port,
                               const std::string& alias_block, const std::string& alias_port,
                               bool keep_own_name) {
  if (begun_ || closed_) misuse(path_, "add_signal_alias(" + alias_block + ") after begin()");
  check_name(alias_block, "block", path_);
  check_name(alias_port, "port", path_);
  aliases_.push_back(Alias{block, port, alias_block, alias_port, keep_own_name});
}

void Hdf5Log::add_plotted_block(const std::string& block, const std::string& plot) {
  if (begun_ || closed_) misuse(path_, "add_plotted_block(" + block + ") after begin()");
  check_name(block, "block", path_);
  if (!plot.empty()) plotted_blocks_[block] = plot;
}

int Hdf5Log::add_signal(const LoggedSignal& signal) {
  const std::string where = signal_where(signal);
  if (begun_ || closed_) misuse(path_, "add_signal(" + where + ") after begin()");
  check_name(signal.block, "block", path_);
  check_name(signal.port, "port", path_);
  if (signal.width < 1) {
    misuse(path_, where + " has width " + std::to_string(signal.width) + " (must be >= 1)");
  }
  if (signal.time_axis < 0 || static_cast<std::size_t>(signal.time_axis) >= axes_.size()) {
    misuse(path_, where + " refers to time axis " + std::to_string(signal.time_axis) + ", but " +
                      std::to_string(axes_.size()) + " axes are declared");
  }
  for (const auto& s : signals_) {
    if (s.info.block == signal.block && s.info.port == signal.port) {
      misuse(path_, "signal " + where + " declared twice");
    }
  }
  Signal s;
  s.info = signal;
  signals_.push_back(std::move(s));
  const int index = static_cast<int>(signals_.size() - 1);
  axes_[static_cast<std::size_t>(signal.time_axis)].signal_ids.push_back(index);
  return index;
}

std::vector<std::pair<std::string, std::string>> Hdf5Log::names_of(const LoggedSignal& info) const {
  std::vector<std::pair<std::string, std::string>> names{{info.block, info.port}};
  bool own_name = true;
  for (const Alias& a : aliases_) {
    if (a.block != info.block || a.port != info.port) continue;
    names.emplace_back(a.alias_block, a.alias_port);
    own_name = own_name && a.keep_own_name;
  }
  if (!own_name) names.erase(names.begin());
  return names;
}

void Hdf5Log::begin() {
  if (begun_) misuse(path_, "begin() called twice");
  if (closed_) misuse(path_, "begin() after close()");
  create_layout();
}

void Hdf5Log::create_layout() {
  hdf5::silence_errors();
  const hid_t file = file_.get();
  H5Id gcpl = failure(path_).untimed_plist(H5P_GROUP_CREATE);

  H5Id time_group = create_group(file, "time", "/time", gcpl.get(), path_);
  for (auto& axis : axes_) {
    const std::string where = "/time/" + axis.name;
    const hsize_t dims[1] = {0};
    const hsize_t max_dims[1] = {H5S_UNLIMITED};
    const hsize_t chunk[1] = {kChunkRows};
    H5Id space = own(H5Screate_simple(1, dims, max_dims), H5Sclose, path_,
                     "cannot create the dataspace of " + where);
    H5Id dcpl = make_append_dcpl(1, chunk, gzip_level_, path_);
    H5Id dapl = make_append_dapl(kChunkRows * sizeof(double), path_);
    axis.dataset = own(H5Dcreate2(time_group.get(), axis.name.c_str(), H5T_IEEE_F64LE, space.get(),
                                  H5P_DEFAULT, dcpl.get(), dapl.get()),
                       H5Dclose, path_, "cannot create " + where);
    hdf5::make_time_coordinate(failure(path_), axis.dataset.get(), where, axis.name,
                               "time of the log axis " + axis.name);
  }

  H5Id signals_group = create_group(file, "signals", "/signals", gcpl.get(), path_);
  // A signal's width is the netCDF dimension /signals/width_<n>, shared by every signal of that
  // width (a dimension without a variable: no coordinate values to invent).
  std::map<int, H5Id> width_dimensions;
  for (const auto& signal : signals_) {
    const int width = signal.info.width;
    if (width_dimensions.count(width) != 0) continue;
    const std::string name = width_dimension_name(width);
    width_dimensions.emplace(
        width, hdf5::create_plain_dimension(failure(path_), signals_group.get(), "/signals/" + name,
                                            name, static_cast<hsize_t>(width)));
  }
  std::map<std::string, H5Id> block_groups;
  const auto group_of = [&](const std::string& block) {
    auto group = block_groups.find(block);
    if (group == block_groups.end()) {
      if (block.rfind("width_", 0) == 0) {
        misuse(path_, "block name '" + block +
                          "' is taken by the run file's width dimensions /signals/width_<n>: "
                          "rename the block");
      }
      group = block_groups
                  .emplace(block, create_group(signals_group.get(), block, "/signals/" + block,
                                               gcpl.get(), path_))
                  .first;
    }
    return group->second.get();
  };
  // netCDF-4 sees a dimension scale from its own group and below, xarray makes a coordinate of it
  // only in the variable's own group: each block group holds a hard link <axis> to every
  // /time/<axis> its signals use (the same dataset: no copy, nothing per row).
  std::set<std::pair<std::string, int>> time_links;
  const auto link_time_axis = [&](const std::string& block, int axis_index) {
    if (!time_links.emplace(block, axis_index).second) return;
    const Axis& axis = axes_[static_cast<std::size_t>(axis_index)];
    const std::string where = "/signals/" + block + "/" + axis.name;
    const htri_t taken = H5Lexists(group_of(block), axis.name.c_str(), H5P_DEFAULT);
    if (taken != 0) {
      misuse(path_, "cannot name the time axis " + where + ": block '" + block +
                        "' logs a port of that name; rename the port or the axis");
    }
    check(H5Lcreate_hard(axis.dataset.get(), ".", group_of(block), axis.name.c_str(), H5P_DEFAULT,
                         H5P_DEFAULT),
          path_, "cannot link /time/" + axis.name + " as " + where);
  };
  for (const Alias& a : aliases_) {
    const bool declared = std::any_of(signals_.begin(), signals_.end(), [&](const Signal& s) {
      return s.info.block == a.block && s.info.port == a.port;
    });
    if (!declared) {
      misuse(path_, "alias /signals/" + a.alias_block + "/" + a.alias_port + " of /signals/" +
                        a.block + "/" + a.port + ", which is not logged");
    }
  }
  for (auto& signal : signals_) {
    const LoggedSignal& info = signal.info;
    const auto names = names_of(info);
    const std::string where = "/signals/" + names.front().first + "/" + names.front().second;
    const hid_t group = group_of(names.front().first);
    const auto width = static_cast<hsize_t>(info.width);
    const hsize_t dims[2] = {0, width};
    const hsize_t max_dims[2] = {H5S_UNLIMITED, width};
    const hsize_t chunk[2] = {chunk_rows_for(info.width), width};
    H5Id space = own(H5Screate_simple(2, dims, max_dims), H5Sclose, path_,
                     "cannot create the dataspace of " + where);
    H5Id dcpl = make_append_dcpl(2, chunk, gzip_level_, path_);
    H5Id dapl = make_append_dapl(chunk[0] * chunk[1] * sizeof(double), path_);
    signal.dataset = own(H5Dcreate2(group, names.front().second.c_str(), H5T_IEEE_F64LE,
                                    space.get(), H5P_DEFAULT, dcpl.get(), dapl.get()),
                         H5Dclose, path_, "cannot create " + where);
    const hid_t ds = signal.dataset.get();
    for (std::size_t k = 1; k < names.size(); ++k) {
      check(H5Lcreate_hard(ds, ".", group_of(names[k].first), names[k].second.c_str(), H5P_DEFAULT,
                           H5P_DEFAULT),
            path_, "cannot name " + where + " /signals/" + names[k].first + "/" + names[k].second);
    }
    hdf5::write_cf_attributes(failure(path_), ds, where, info.unit,
                              info.block + "." + info.port + " (" + info.block_type + ")");
    failure(path_).attribute(ds, where, "block_type", info.block_type);
    failure(path_).attribute(ds, where, "sample_period", info.sample_period);
    const Axis& axis = axes_[static_cast<std::size_t>(info.time_axis)];
    hdf5::attach_dimension(failure(path_), ds, where, axis.dataset.get(), 0, "time");
    hdf5::attach_dimension(failure(path_), ds, where, width_dimensions.at(info.width).get(), 1,
                           "component");
  }
  // After every signal, so that a port that has the name of an axis is found and refused.
  for (const auto& signal : signals_) {
    for (const auto& name : names_of(signal.info)) {
      link_time_axis(name.first, signal.info.time_axis);
    }
  }
  width_dimensions.clear();

  // The figure a block asks for (docs/postprocessing.md): on its group, which a block none of
  // whose outputs is logged gets for this attribute alone.
  for (const auto& [block, plot] : plotted_blocks_) {
    auto group = block_groups.find(block);
    if (group == block_groups.end()) {
      group = block_groups
                  .emplace(block, create_group(signals_group.get(), block, "/signals/" + block,
                                               gcpl.get(), path_))
                  .first;
    }
    failure(path_).attribute(group->second.get(), "/signals/" + block, "plot", plot);
  }

  // /meta and /metrics exist from the start, since nothing can be created once in SWMR mode:
  // a killed run leaves status = "running"; close() replaces it.
  H5Id meta_group = create_group(file, "meta", "/meta", gcpl.get(), path_);
  failure(path_).attribute(meta_group.get(), "/meta", "status", "running");
  H5Id metrics_group = create_group(file, "metrics", "/metrics", gcpl.get(), path_);

  // Groups may stay open across H5Fstart_swmr_write, but closing them first keeps the only open
  // objects the datasets we append to.
  block_groups.clear();
  check(signals_group.reset(), path_, "cannot close /signals");
  check(time_group.reset(), path_, "cannot close /time");
  check(meta_group.reset(), path_, "cannot close /meta");
  check(metrics_group.reset(), path_, "cannot close /metrics");

  check(H5Fstart_swmr_write(file), path_, "cannot start SWMR write mode");

  // Reserving now makes append_time()/append_row() allocation-free as long as the engine calls
  // flush_if_full() after each instant (rows appended before begin() are kept).
  for (auto& axis : axes_) axis.buffer.reserve(std::max(axis.buffer.size(), kChunkRows));
  for (auto& signal : signals_) {
    const std::size_t chunk_values = kChunkRows * static_cast<std::size_t>(signal.info.width);
    signal.buffer.reserve(std::max(signal.buffer.size(), chunk_values));
  }
  for (auto& axis : axes_) {
    axis.members.clear();
    for (int id : axis.signal_ids) axis.members.push_back(&signals_[static_cast<std::size_t>(id)]);
  }
  begun_ = true;
  last_flush_ = steady_seconds();  // H5Fstart_swmr_write flushed the layout
}

void Hdf5Log::drop_partial_instant() {
  std::vector<std::uint64_t> complete(axes_.size());
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    complete[i] = axes_[i].rows_written + axes_[i].buffer.size();
  }
  for (const auto& signal : signals_) {
    auto& rows = complete[static_cast<std::size_t>(signal.info.time_axis)];
    const auto width = static_cast<std::size_t>(signal.info.width);
    rows = std::min<std::uint64_t>(rows, signal.rows_written + signal.buffer.size() / width);
  }
  // Only one row of excess is an interrupted instant; more is an engine bug, which is left for
  // write_buffers() to report rather than silently discarding data.
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    auto& buffer = axes_[i].buffer;
    const std::uint64_t excess = axes_[i].rows_written + buffer.size() - complete[i];
    if (excess == 1 && !buffer.empty()) buffer.pop_back();
  }
  for (auto& signal : signals_) {
    const auto width = static_cast<std::size_t>(signal.info.width);
    auto& buffer = signal.buffer;
    const std::uint64_t rows = signal.rows_written + buffer.size() / width;
    const std::uint64_t excess = rows - complete[static_cast<std::size_t>(signal.info.time_axis)];
    if (excess == 1 && buffer.size() >= width) buffer.resize(buffer.size() - width);
  }
}

void Hdf5Log::write_buffers() {
  // Every signal must have exactly one row per time value of its axis; a mismatch is an engine
  // bug that would silently misalign data and time, so it is refused before anything is written.
  for (const auto& signal : signals_) {
    const Axis& axis = axes_[static_cast<std::size_t>(signal.info.time_axis)];
    const auto width = static_cast<std::size_t>(signal.info.width);
    const std::uint64_t signal_rows = signal.rows_written + signal.buffer.size() / width;
    const std::uint64_t axis_rows = axis.rows_written + axis.buffer.size();
    if (signal.buffer.size() % width != 0 || signal_rows != axis_rows) {
      misuse(path_, "cannot flush " + signal_where(signal.info) + ": it has " +
                        std::to_string(signal.buffer.size() / width) + "+" +
                        std::to_string(signal.buffer.size() % width) + "/" + std::to_string(width) +
                        " rows buffered and " + std::to_string(signal.rows_written) +
                        " written, but its time axis /time/" + axis.name + " has " +
                        std::to_string(axis_rows) + " rows");
    }
  }
  // Signals before time axes: a reader that trusts the time axis length then only sees rows
  // whose signal data was handed to HDF5 first.
  for (auto& signal : signals_) {
    if (signal.buffer.empty()) continue;
    const auto width = static_cast<std::size_t>(signal.info.width);
    const std::size_t rows = signal.buffer.size() / width;
    append_rows(signal.dataset.get(), 2, width, signal.rows_written, rows,
                chunk_rows_for(signal.info.width), gzip_level_ > 0, signal.buffer.data(),
                signal_where(signal.info), path_);
    signal.rows_written += rows;
    signal.buffer.clear();  // keeps the capacity
  }
  for (auto& axis : axes_) {
    if (axis.buffer.empty()) continue;
    const std::size_t rows = axis.buffer.size();
    append_rows(axis.dataset.get(), 1, 0, axis.rows_written, rows, kChunkRows, gzip_level_ > 0,
                axis.buffer.data(), "/time/" + axis.name, path_);
    axis.rows_written += rows;
    axis.buffer.clear();
  }
}

void Hdf5Log::flush() {
  if (!begun_) misuse(path_, "flush() before begin()");
  if (closed_) misuse(path_, "flush() after close()");
  hdf5::silence_errors();
  write_buffers();
  check(H5Fflush(file_.get(), H5F_SCOPE_LOCAL), path_, "cannot flush file");
  last_flush_ = steady_seconds();
}

void Hdf5Log::write_full() {
  if (!begun_) misuse(path_, "flush_if_full() before begin()");
  if (closed_) misuse(path_, "flush_if_full() after close()");
  // H5Fflush writes the metadata of every dataset; at one per chunk it cost a fast run more
  // than its rows (a W1 run of 20 000 rows: 0.1 ms per flush).
  if (steady_seconds() - last_flush_ >= kFlushInterval) {
    flush();
    return;
  }
  hdf5::silence_errors();
  write_buffers();
}

void Hdf5Log::name_at_first_row() {
  for (const auto& a : axes_) {
    if (a.rows_written + a.buffer.size() > 0) {
      take_name();
      return;
    }
  }
}

void Hdf5Log::take_name() {
  // rename(2) replaces `path` atomically; the open file moves with its name (same folder, so
  // the same file system). HDF5 keeps writing through its descriptor.
  std::error_code ec;
  std::filesystem::rename(file_path_, path_, ec);
  if (ec) {
    misuse(path_, "cannot rename the temporary file '" + file_path_ + "' to it: " + ec.message());
  }
  file_path_ = path_;
  named_ = true;
}

void Hdf5Log::discard() {
  if (closed_) return;
  if (named_) {
    closed_ = true;
    try {
      finish({{"status", MetaValue::of(std::string("incomplete"))}}, {}, /*make_layout=*/false);
    } catch (...) {
      // As the destructor: the file is as complete as it could be made.
    }
    return;
  }
  closed_ = true;
  for (auto& axis : axes_) axis.dataset.reset();
  for (auto& signal : signals_) signal.dataset.reset();
  file_.reset();
  std::error_code ignored;
  std::filesystem::remove(file_path_, ignored);
}

void Hdf5Log::close(const std::map<std::string, MetaValue>& meta,
                    const std::vector<MetricValue>& metrics) {
  // A second call is a no-op rather than an error, so that an engine can call close() again on
  // its failure path after a first close() threw, without masking the original exception.
  if (closed_) return;
  closed_ = true;  // also on failure: the destructor must not retry a close that threw
  std::map<std::string, MetaValue> full_meta = meta;
  // "complete" only says the writer finished the file; the engine is expected to pass its own
  // status (e.g. the run outcome), which takes precedence.
  full_meta.emplace("status", MetaValue::of(std::string("complete")));
  finish(full_meta, metrics, /*make_layout=*/true);
}

void Hdf5Log::finish(const std::map<std::string, MetaValue>& meta,
                     const std::vector<MetricValue>& metrics, bool make_layout) {
  hdf5::silence_errors();
  // The layout contract holds even for a run that never got to begin() (0 rows everywhere).
  if (!begun_ && make_layout) create_layout();
  if (begun_) {
    drop_partial_instant();
    write_buffers();
  }
  // Close every dataset before the file; the default (weak) close degree would otherwise keep
  // the file open behind H5Fclose and the reopen below would fail on the SWMR lock.
  for (auto& axis : axes_) check(axis.dataset.reset(), path_, "cannot close /time/" + axis.name);
  for (auto& signal : signals_) {
    check(signal.dataset.reset(), path_, "cannot close " + signal_where(signal.info));
  }
  check(file_.reset(), path_, "cannot close file");
  // A file closed without a row (a run of metrics only, or one that failed at its first
  // instant) takes its name now: close() finishes a file its caller wants.
  if (!named_) take_name();

  // Reopen without SWMR: attributes and new datasets can only be created outside SWMR mode.
  H5Id fapl = make_fapl(path_);
  H5Id file = own(H5Fopen(path_.c_str(), H5F_ACC_RDWR, fapl.get()), H5Fclose, path_,
                  "cannot reopen file to write /meta and /metrics");
  H5Id gcpl = failure(path_).untimed_plist(H5P_GROUP_CREATE);

  H5Id meta_group = open_or_create_group(file.get(), "meta", "/meta", gcpl.get(), path_);
  for (const auto& [name, value] : meta) {
    // begin() wrote status = "running"; attribute() replaces it (and anything else re-set).
    switch (value.kind) {
      case MetaValue::Kind::kNumber:
        failure(path_).attribute(meta_group.get(), "/meta", name, value.number);
        break;
      case MetaValue::Kind::kInteger:
        failure(path_).attribute(meta_group.get(), "/meta", name, value.integer);
        break;
      case MetaValue::Kind::kString:
        failure(path_).attribute(meta_group.get(), "/meta", name, value.text);
        break;
    }
  }
  check(meta_group.reset(), path_, "cannot close /meta");

  H5Id metrics_group = open_or_create_group(file.get(), "metrics", "/metrics", gcpl.get(), path_);
  H5Id dcpl = failure(path_).untimed_plist(H5P_DATASET_CREATE);
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& metric : metrics) {
    check_name(metric.block, "metric block", path_);
    check_name(metric.name, "metric", path_);
    const std::string block_where = "/metrics/" + metric.block;
    const std::string where = block_where + "/" + metric.name;
    if (!seen.emplace(metric.block, metric.name).second) {
      misuse(path_, "metric " + where + " given twice");
    }
    H5Id block_group =
        open_or_create_group(metrics_group.get(), metric.block, block_where, gcpl.get(), path_);
    H5Id space = failure(path_).scalar_space();
    H5Id dataset = own(H5Dcreate2(block_group.get(), metric.name.c_str(), H5T_IEEE_F64LE,
                                  space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                       H5Dclose, path_, "cannot create " + where);
    check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &metric.value),
          path_, "cannot write " + where);
    hdf5::write_cf_attributes(failure(path_), dataset.get(), where, metric.unit,
                              metric.block + "." + metric.name);
    check(dataset.reset(), path_, "cannot close " + where);
  }
  check(metrics_group.reset(), path_, "cannot close /metrics");
  hdf5::write_images(file.get(), images_, failure(path_));
  check(file.reset(), path_, "cannot close file after writing /meta and /metrics");
}

}  // namespace piezosim
