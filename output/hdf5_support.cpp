// The shared HDF5 helpers; see hdf5_support.hpp.
#include "output/hdf5_support.hpp"

#include <hdf5_hl.h>
#include <cerrno>

#include <type_traits>

#include "framework/error.hpp"

namespace piezosim::hdf5 {

// H5Id (hdf5_handle.hpp) stores ids as int64_t and closers as int(int64_t) without <hdf5.h>.
static_assert(std::is_same_v<hid_t, std::int64_t>, "H5Id assumes hid_t is int64_t (HDF5 >= 1.10)");
static_assert(std::is_same_v<herr_t, int>, "H5Id assumes herr_t is int");

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

std::string error_detail() {
  struct Walk {
    std::string innermost;
    std::string api_function;
  } walk;
  // Upward walk: entry 0 is the innermost frame, the last one the public API function.
  auto visit = [](unsigned n, const H5E_error2_t* e, void* data) -> herr_t {
    auto* w = static_cast<Walk*>(data);
    if (n == 0 && e->desc != nullptr) w->innermost = e->desc;
    if (e->func_name != nullptr) w->api_function = e->func_name;
    return 0;
  };
  if (H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, visit, &walk) < 0) return "no HDF5 error description";
  H5Eclear2(H5E_DEFAULT);
  if (walk.innermost.empty()) return "no HDF5 error description";
  if (walk.api_function.empty()) return walk.innermost;
  return walk.api_function + ": " + walk.innermost;
}

void Failure::fail(const std::string& what) const {
  if (!detail_) {
    H5Eclear2(H5E_DEFAULT);
    throw Error(prefix_ + ": " + what);
  }
  const int saved_errno = errno;
  const std::string detail = error_detail();
  // A full disk is the one write failure a user can fix at once; say so first (ENOSPC, which
  // HDF5's file driver quotes as "errno = 28, error message = 'No space left on device'").
  if (saved_errno == ENOSPC || detail.find("No space left on device") != std::string::npos) {
    throw Error(prefix_ + ": the disk is full (no space left on device): " + what + " (" + detail +
                ")");
  }
  throw Error(prefix_ + ": " + what + " (" + detail + ")");
}

H5Id Failure::plist(hid_t cls) const {
  return own(H5Pcreate(cls), H5Pclose, "cannot create a property list");
}

H5Id Failure::untimed_plist(hid_t cls) const {
  H5Id p = plist(cls);
  check(H5Pset_obj_track_times(p.get(), false), "cannot disable object time tracking");
  return p;
}

H5Id Failure::utf8_type(std::size_t size) const {
  H5Id t = own(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create a string type");
  check(H5Tset_size(t.get(), size == 0 ? H5T_VARIABLE : size), "cannot size a string type");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), "cannot make a UTF-8 string type");
  return t;
}

H5Id Failure::scalar_space() const {
  return own(H5Screate(H5S_SCALAR), H5Sclose, "cannot create a scalar dataspace");
}

namespace {

/// Writes one attribute of `file_type` and `space` from `data` (in `memory_type`).
void write_attribute(const Failure& f, hid_t object, const std::string& where,
                     const std::string& name, hid_t file_type, hid_t memory_type, hid_t space,
                     const void* data) {
  const std::string what = "attribute '" + name + "'" + (where.empty() ? "" : " of " + where);
  const htri_t exists = H5Aexists(object, name.c_str());
  if (exists < 0) f.fail("cannot look up " + what);
  if (exists > 0) f.check(H5Adelete(object, name.c_str()), "cannot replace " + what);
  H5Id attr = f.own(H5Acreate2(object, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT),
                    H5Aclose, "cannot create " + what);
  if (data != nullptr) f.check(H5Awrite(attr.get(), memory_type, data), "cannot write " + what);
  f.check(attr.reset(), "cannot close " + what);
}

}  // namespace

void Failure::attribute(hid_t object, const std::string& where, const std::string& name,
                        const std::string& value) const {
  H5Id type = utf8_type();
  H5Id space = scalar_space();
  const char* text = value.c_str();
  write_attribute(*this, object, where, name, type.get(), type.get(), space.get(), &text);
}

void Failure::attribute(hid_t object, const std::string& where, const std::string& name,
                        double value) const {
  H5Id space = scalar_space();
  write_attribute(*this, object, where, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, space.get(),
                  &value);
}

void Failure::attribute(hid_t object, const std::string& where, const std::string& name,
                        std::int64_t value) const {
  H5Id space = scalar_space();
  write_attribute(*this, object, where, name, H5T_STD_I64LE, H5T_NATIVE_INT64, space.get(), &value);
}

void Failure::attribute(hid_t object, const std::string& where, const std::string& name,
                        const std::vector<std::string>& values) const {
  H5Id type = utf8_type();
  const hsize_t n[1] = {values.size()};
  H5Id space = own(H5Screate_simple(1, n, nullptr), H5Sclose, "cannot create a dataspace");
  std::vector<const char*> p;
  p.reserve(values.size());
  for (const auto& v : values) p.push_back(v.c_str());
  write_attribute(*this, object, where, name, type.get(), type.get(), space.get(),
                  p.empty() ? nullptr : p.data());
}

void write_conventions(const Failure& f, hid_t file) {
  f.attribute(file, "/", "Conventions", std::string(kConventions));
}

void write_cf_attributes(const Failure& f, hid_t dataset, const std::string& where,
                         const std::string& units, const std::string& long_name) {
  f.attribute(dataset, where, kUnitsAttribute, units);
  if (!long_name.empty()) f.attribute(dataset, where, kLongNameAttribute, long_name);
}

void make_coordinate(const Failure& f, hid_t dataset, const std::string& where,
                     const std::string& name) {
  f.check(H5DSset_scale(dataset, name.c_str()), "cannot make " + where + " a dimension scale");
}

void make_time_coordinate(const Failure& f, hid_t dataset, const std::string& where,
                          const std::string& name, const std::string& long_name) {
  make_coordinate(f, dataset, where, name);
  write_cf_attributes(f, dataset, where, "s", long_name);
  f.attribute(dataset, where, "standard_name", std::string("time"));
  f.attribute(dataset, where, "axis", std::string("T"));
}

H5Id create_plain_dimension(const Failure& f, hid_t group, const std::string& where,
                            const std::string& name, hsize_t length) {
  const hsize_t dims[1] = {length};
  H5Id space = f.own(H5Screate_simple(1, dims, nullptr), H5Sclose,
                     "cannot create the dataspace of " + where);
  H5Id dcpl = f.untimed_plist(H5P_DATASET_CREATE);
  H5Id ds = f.own(H5Dcreate2(group, name.c_str(), H5T_IEEE_F32LE, space.get(), H5P_DEFAULT,
                             dcpl.get(), H5P_DEFAULT),
                  H5Dclose, "cannot create " + where);
  // netCDF-C's DIM_WITHOUT_VARIABLE text and "%10d" length, which it and h5netcdf recognise by
  // the prefix.
  const std::string digits = std::to_string(length);
  const std::string scale_name = "This is a netCDF dimension but not a netCDF variable. " +
                                 std::string(digits.size() < 10 ? 10 - digits.size() : 0, ' ') +
                                 digits;
  f.check(H5DSset_scale(ds.get(), scale_name.c_str()),
          "cannot make " + where + " a dimension scale");
  return ds;
}

void attach_dimension(const Failure& f, hid_t dataset, const std::string& where, hid_t scale,
                      unsigned index, const std::string& label) {
  const std::string dim = "dimension " + std::to_string(index) + " of " + where;
  f.check(H5DSattach_scale(dataset, scale, index), "cannot attach a dimension scale to " + dim);
  f.check(H5DSset_label(dataset, index, label.c_str()), "cannot label " + dim);
}

}  // namespace piezosim::hdf5
