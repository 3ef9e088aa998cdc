// Reading an HDF5 file with HDF5 in this process (hdf5_file_access.hpp): every call checked, and
// the checks that keep a corrupt file from making HDF5 1.10 overrun a buffer (docs/reliability.md).
#include "output/hdf5_file_access.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include <hdf5_hl.h>

#include "framework/error.hpp"
#include "output/hdf5_support.hpp"

namespace piezosim::hdf5 {

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& object, const std::string& what,
                       bool with_detail = true) {
  std::string msg = "HDF5 file '" + file + "'";
  if (!object.empty()) msg += ", '" + object + "'";
  Failure(msg, with_detail).fail(what);
}

H5Id own(hid_t id, H5Id::CloseFn close, const std::string& file, const std::string& object,
         const std::string& what) {
  if (id < 0) fail(file, object, what);
  return H5Id(id, close);
}

/// The components of an absolute path ("/a/b/c" → "/a", "/a/b", "/a/b/c").
std::vector<std::string> prefixes(const std::string& path) {
  std::vector<std::string> out;
  std::size_t pos = 1;
  while (pos <= path.size()) {
    const std::size_t slash = path.find('/', pos);
    const std::size_t end = slash == std::string::npos ? path.size() : slash;
    if (end > pos) out.push_back(path.substr(0, end));
    if (slash == std::string::npos) break;
    pos = slash + 1;
  }
  return out;
}

/// Whether every component of `path` exists as a link in `file` (H5Lexists fails, rather than
/// returning false, when an intermediate group is missing).
bool path_exists(hid_t file, const std::string& file_name, const std::string& path) {
  if (path.empty() || path.front() != '/') return false;
  if (path == "/") return true;
  for (const std::string& p : prefixes(path)) {
    const htri_t e = H5Lexists(file, p.c_str(), H5P_DEFAULT);
    if (e < 0) fail(file_name, p, "cannot look up the link");
    if (e == 0) return false;
  }
  return true;
}

/// The type of the object at `path` (which must exist).
H5I_type_t object_type(hid_t file, const std::string& file_name, const std::string& path) {
  H5Id obj = own(H5Oopen(file, path.c_str(), H5P_DEFAULT), H5Oclose, file_name, path,
                 "cannot open the object");
  const H5I_type_t t = H5Iget_type(obj.get());
  if (t == H5I_BADID) fail(file_name, path, "cannot get the object's type");
  if (obj.reset() < 0) fail(file_name, path, "cannot close the object");
  return t;
}

class DirectAccess final : public FileAccess {
 public:
  explicit DirectAccess(const std::string& path);
  bool has_dataset(const std::string& dataset) override;
  std::vector<std::string> datasets(const std::string& group) override;
  Hdf5Matrix read(const std::string& dataset, std::size_t max_values) override;
  std::string dimension_scale(const std::string& dataset, unsigned dim) override;
  std::string string_attribute(const std::string& object, const std::string& name) override;
  void close() override {
    if (file_.reset() < 0) fail(path_, "", "cannot close the file");
  }

 private:
  std::string path_;
  H5Id file_;
};

DirectAccess::DirectAccess(const std::string& path) : path_(path) {
  silence_errors();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(path, "", "no such file", false);
  if (std::filesystem::is_directory(path, ec)) fail(path, "", "is a directory", false);
  const htri_t is_h5 = H5Fis_hdf5(path.c_str());
  if (is_h5 < 0) fail(path, "", "cannot be read");
  if (is_h5 == 0) fail(path, "", "is not an HDF5 file", false);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    // A run that was killed leaves the file marked as open for SWMR writing; such a file opens
    // in SWMR-read mode (and is consistent up to its last flush).
    H5Eclear2(H5E_DEFAULT);
    f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  }
  file_ = own(f, H5Fclose, path, "", "cannot open the file");
}

bool DirectAccess::has_dataset(const std::string& dataset) {
  silence_errors();
  if (!path_exists(file_.get(), path_, dataset)) return false;
  return object_type(file_.get(), path_, dataset) == H5I_DATASET;
}

std::vector<std::string> DirectAccess::datasets(const std::string& group) {
  silence_errors();
  std::vector<std::string> out;
  if (!path_exists(file_.get(), path_, group) ||
      object_type(file_.get(), path_, group) != H5I_GROUP) {
    return out;
  }
  H5Id g = own(H5Gopen2(file_.get(), group.c_str(), H5P_DEFAULT), H5Gclose, path_, group,
               "cannot open the group");
  struct Visit {
    std::string prefix;
    std::vector<std::string>* out;
    bool failed = false;
  } visit{group == "/" ? std::string("/") : group + "/", &out};
  auto op = [](hid_t gid, const char* name, const H5L_info_t* info, void* data) -> herr_t {
    auto* v = static_cast<Visit*>(data);
    if (info->type != H5L_TYPE_HARD) return 0;
    const hid_t obj = H5Oopen(gid, name, H5P_DEFAULT);
    if (obj < 0) {
      v->failed = true;
      return -1;
    }
    const H5I_type_t t = H5Iget_type(obj);
    const std::string path = v->prefix + name;
    // The dimension scales under /signals are the run file's netCDF view (links to /time's axes
    // in each block group, the width_<n> dimensions), not signals: listed at /time only.
    const htri_t scale = t == H5I_DATASET ? H5DSis_scale(obj) : 0;
    if (H5Oclose(obj) < 0 || scale < 0) {
      v->failed = true;
      return -1;
    }
    const bool netcdf_view = scale > 0 && path.rfind("/signals/", 0) == 0;
    if (t == H5I_DATASET && !netcdf_view) v->out->push_back(path);
    return 0;
  };
  if (H5Lvisit(g.get(), H5_INDEX_NAME, H5_ITER_INC, op, &visit) < 0 || visit.failed) {
    fail(path_, group, "cannot list the group's datasets");
  }
  if (g.reset() < 0) fail(path_, group, "cannot close the group");
  std::sort(out.begin(), out.end());
  return out;
}

Hdf5Matrix DirectAccess::read(const std::string& dataset, std::size_t max_values) {
  silence_errors();
  if (!path_exists(file_.get(), path_, dataset)) fail(path_, dataset, "no such dataset", false);
  if (object_type(file_.get(), path_, dataset) != H5I_DATASET) {
    fail(path_, dataset, "is not a dataset (a group?)", false);
  }
  H5Id ds = own(H5Dopen2(file_.get(), dataset.c_str(), H5P_DEFAULT), H5Dclose, path_, dataset,
                "cannot open the dataset");
  H5Id type = own(H5Dget_type(ds.get()), H5Tclose, path_, dataset, "cannot get the datatype");
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls == H5T_NO_CLASS) fail(path_, dataset, "cannot get the datatype class");
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) {
    fail(path_, dataset, "is not numeric", false);
  }
  // A number is at most 16 bytes (a long double, a 128-bit integer). A corrupt header can
  // declare an element of petabytes, for which H5Dread would allocate and clear a conversion
  // buffer of that size: refused here, before any read (a fuzz finding).
  const std::size_t element = H5Tget_size(type.get());
  if (element == 0 || element > 16) {
    fail(path_, dataset,
         "has numeric elements of " + std::to_string(element) +
             " bytes; a number is 1 to 16 bytes (is the file corrupt?)",
         false);
  }
  // HDF5's conversions trust a number's bit fields: a corrupt header whose precision, offset or
  // float fields reach past the element made its bit copy (H5T__bit_get_d) overrun a stack
  // buffer (a fuzz finding). Refused here, before any conversion.
  const std::size_t bits = 8 * element;
  const std::size_t precision = H5Tget_precision(type.get());
  const int offset = H5Tget_offset(type.get());
  bool fields_ok =
      precision > 0 && offset >= 0 && precision + static_cast<std::size_t>(offset) <= bits;
  if (fields_ok && cls == H5T_FLOAT) {
    std::size_t sign = 0, exp_pos = 0, exp_size = 0, man_pos = 0, man_size = 0;
    fields_ok = H5Tget_fields(type.get(), &sign, &exp_pos, &exp_size, &man_pos, &man_size) >= 0 &&
                sign < precision && exp_size > 0 && exp_pos + exp_size <= precision &&
                man_size > 0 && man_pos + man_size <= precision;
  }
  if (!fields_ok) {
    fail(path_, dataset,
         "has a numeric type whose bit fields do not fit its " + std::to_string(element) +
             " bytes (is the file corrupt?)",
         false);
  }
  if (type.reset() < 0) fail(path_, dataset, "cannot close the datatype");
  H5Id space = own(H5Dget_space(ds.get()), H5Sclose, path_, dataset, "cannot get the dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail(path_, dataset, "cannot get the rank");
  if (rank > 2) {
    fail(path_, dataset, "has rank " + std::to_string(rank) + "; expected 1 or 2", false);
  }
  hsize_t dims[2] = {1, 1};
  if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0) {
    fail(path_, dataset, "cannot get the dimensions");
  }
  // The size from the dimensions, before allocating: a product past max_values (or past
  // size_t: a corrupt header) is refused with both numbers.
  const hsize_t rows = rank == 0 ? 1 : dims[0];
  const hsize_t cols = rank == 2 ? dims[1] : 1;
  hsize_t count = 0;
  if (__builtin_mul_overflow(rows, cols, &count) || count > max_values) {
    fail(path_, dataset,
         "has " + std::to_string(rows) + " × " + std::to_string(cols) + " values, more than the " +
             std::to_string(max_values) + " this reader takes",
         false);
  }
  // HDF5 1.10 copies a compact dataset's values out of its layout message without checking
  // that the message holds them: a corrupt file declaring more values than the message stores
  // is a heap over-read inside H5Dread (a fuzz finding). Checked here first.
  {
    H5Id create = own(H5Dget_create_plist(ds.get()), H5Pclose, path_, dataset,
                      "cannot get the creation properties");
    const hsize_t needed = count * static_cast<hsize_t>(element);
    if (H5Pget_layout(create.get()) == H5D_COMPACT && H5Dget_storage_size(ds.get()) < needed) {
      fail(path_, dataset,
           "is a compact dataset that stores " + std::to_string(H5Dget_storage_size(ds.get())) +
               " bytes for its " + std::to_string(count) + " values of " + std::to_string(element) +
               " bytes (is the file corrupt?)",
           false);
    }
  }
  Hdf5Matrix m;
  m.rows = static_cast<std::size_t>(rows);
  m.cols = static_cast<std::size_t>(cols);
  m.data.resize(static_cast<std::size_t>(count));
  if (!m.data.empty() &&
      H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.data.data()) < 0) {
    fail(path_, dataset, "cannot read the data");
  }
  if (space.reset() < 0) fail(path_, dataset, "cannot close the dataspace");
  if (ds.reset() < 0) fail(path_, dataset, "cannot close the dataset");
  return m;
}

std::string DirectAccess::dimension_scale(const std::string& dataset, unsigned dim) {
  silence_errors();
  if (!path_exists(file_.get(), path_, dataset)) fail(path_, dataset, "no such dataset", false);
  H5Id ds = own(H5Dopen2(file_.get(), dataset.c_str(), H5P_DEFAULT), H5Dclose, path_, dataset,
                "cannot open the dataset");
  const int count = H5DSget_num_scales(ds.get(), dim);
  if (count <= 0) return {};  // none attached (or the dataset has no such dimension)
  std::string name;
  const auto first_scale = [](hid_t, unsigned, hid_t scale, void* out) -> herr_t {
    const ssize_t n = H5Iget_name(scale, nullptr, 0);
    if (n <= 0) return -1;
    std::string& text = *static_cast<std::string*>(out);
    text.assign(static_cast<std::size_t>(n) + 1, '\0');
    if (H5Iget_name(scale, text.data(), text.size()) < 0) return -1;
    text.resize(static_cast<std::size_t>(n));
    return 1;  // the first one is enough: stop iterating
  };
  if (H5DSiterate_scales(ds.get(), dim, nullptr, first_scale, &name) < 0) {
    fail(path_, dataset, "cannot read its dimension scales");
  }
  return name;
}

std::string DirectAccess::string_attribute(const std::string& object, const std::string& name) {
  silence_errors();
  if (!path_exists(file_.get(), path_, object)) fail(path_, object, "no such object", false);
  const htri_t exists = H5Aexists_by_name(file_.get(), object.c_str(), name.c_str(), H5P_DEFAULT);
  if (exists < 0) fail(path_, object, "cannot look up attribute '" + name + "'");
  if (exists == 0) return {};
  H5Id attr =
      own(H5Aopen_by_name(file_.get(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
          H5Aclose, path_, object, "cannot open attribute '" + name + "'");
  H5Id type = own(H5Aget_type(attr.get()), H5Tclose, path_, object,
                  "cannot get the type of attribute '" + name + "'");
  if (H5Tget_class(type.get()) != H5T_STRING) {
    fail(path_, object, "attribute '" + name + "' is not a string", false);
  }
  const htri_t variable = H5Tis_variable_str(type.get());
  if (variable < 0) fail(path_, object, "cannot inspect attribute '" + name + "'");
  std::string out;
  if (variable > 0) {
    H5Id mem = own(H5Tcopy(H5T_C_S1), H5Tclose, path_, object, "cannot copy a string type");
    if (H5Tset_size(mem.get(), H5T_VARIABLE) < 0 ||
        H5Tset_cset(mem.get(), H5Tget_cset(type.get())) < 0) {
      fail(path_, object, "cannot set up a string type");
    }
    char* s = nullptr;
    if (H5Aread(attr.get(), mem.get(), &s) < 0) {
      fail(path_, object, "cannot read attribute '" + name + "'");
    }
    if (s != nullptr) {
      out = s;
      if (H5free_memory(s) < 0) fail(path_, object, "cannot free a string");
    }
  } else {
    const std::size_t n = H5Tget_size(type.get());
    if (n == 0) fail(path_, object, "cannot get the size of attribute '" + name + "'");
    std::string buf(n, '\0');
    if (H5Aread(attr.get(), type.get(), buf.data()) < 0) {
      fail(path_, object, "cannot read attribute '" + name + "'");
    }
    out = buf.substr(0, buf.find('\0'));  // a fixed-length string ends at its first NUL
  }
  return out;
}

}  // namespace

std::unique_ptr<FileAccess> open_direct(const std::string& path) {
  return std::make_unique<DirectAccess>(path);
}

}  // namespace piezosim::hdf5
