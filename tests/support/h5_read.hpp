// Reading run files back in tests (HDF5 C API).
#pragma once

#include <hdf5.h>
#include <hdf5_hl.h>

#include <cstring>
#include <limits>

#include <string>
#include <vector>

namespace piezosim::testing {

struct Dataset2 {
  std::vector<double> data;
  hsize_t rows = 0;
  hsize_t cols = 0;
  bool ok = false;
};

/// A float64 dataset (1-D or 2-D) as a row-major vector; ok false when absent.
inline Dataset2 read_dataset(const std::string& file, const std::string& path) {
  Dataset2 d;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return d;
  hid_t ds = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  if (ds >= 0) {
    hid_t sp = H5Dget_space(ds);
    hsize_t dims[2] = {0, 1};
    const int rank = H5Sget_simple_extent_dims(sp, dims, nullptr);
    d.rows = rank == 0 ? 1 : dims[0];  // a scalar reads as one value
    d.cols = rank == 2 ? dims[1] : 1;
    d.data.resize(d.rows * d.cols);
    d.ok = d.data.empty() ||
           H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.data.data()) >= 0;
    H5Sclose(sp);
    H5Dclose(ds);
  }
  H5Fclose(f);
  return d;
}

/// A string attribute of an object ("" when absent); an array of strings is joined with ",".
inline std::string read_string_attribute(const std::string& file, const std::string& object,
                                         const std::string& name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::string out;
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  hid_t a = H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    hid_t t = H5Aget_type(a);
    // H5Aread writes every element: one pointer (or fixed-size string) per point of the space.
    const hid_t space = H5Aget_space(a);
    const hssize_t points = H5Sget_simple_extent_npoints(space);
    H5Sclose(space);
    const auto n = static_cast<std::size_t>(points > 0 ? points : 1);
    if (H5Tis_variable_str(t) > 0) {
      std::vector<char*> s(n, nullptr);
      hid_t mem = H5Tcopy(H5T_C_S1);
      H5Tset_size(mem, H5T_VARIABLE);
      H5Tset_cset(mem, H5T_CSET_UTF8);
      if (H5Aread(a, mem, s.data()) >= 0) {
        for (std::size_t i = 0; i < n; ++i) {
          if (s[i] == nullptr) continue;
          out += (i ? "," : "") + std::string(s[i]);
          H5free_memory(s[i]);
        }
      }
      H5Tclose(mem);
    } else {
      const size_t size = H5Tget_size(t);
      std::string buf(size * n, '\0');
      hid_t mem = H5Tcopy(t);
      if (H5Aread(a, mem, buf.data()) >= 0) {
        for (std::size_t i = 0; i < n; ++i) {
          const char* text = buf.data() + i * size;
          out += (i ? "," : "") + std::string(text, strnlen(text, size));
        }
      }
      H5Tclose(mem);
    }
    H5Tclose(t);
    H5Aclose(a);
  }
  H5Fclose(f);
  return out;
}

/// A numeric attribute (NaN when absent).
inline double read_number_attribute(const std::string& file, const std::string& object,
                                    const std::string& name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  double v = std::numeric_limits<double>::quiet_NaN();
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return v;
  hid_t a = H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(a);
  }
  H5Fclose(f);
  return v;
}

/// The scalar string dataset /scenario.
inline std::string read_string_dataset(const std::string& file, const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::string out;
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  hid_t ds = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  if (ds >= 0) {
    hid_t t = H5Dget_type(ds);
    if (H5Tis_variable_str(t) > 0) {
      char* s = nullptr;
      hid_t mem = H5Tcopy(H5T_C_S1);
      H5Tset_size(mem, H5T_VARIABLE);
      H5Tset_cset(mem, H5T_CSET_UTF8);
      if (H5Dread(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, &s) >= 0 && s != nullptr) {
        out = s;
        H5free_memory(s);
      }
      H5Tclose(mem);
    } else {
      std::string buf(H5Tget_size(t), '\0');
      if (H5Dread(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) >= 0) out = buf.c_str();
    }
    H5Tclose(t);
    H5Dclose(ds);
  }
  H5Fclose(f);
  return out;
}

/// Whether the dataset at `path` has a dimension scale attached to dim 0.
inline bool has_time_scale(const std::string& file, const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return false;
  bool attached = false;
  hid_t ds = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  if (ds >= 0) {
    attached = H5DSget_num_scales(ds, 0) > 0;
    H5Dclose(ds);
  }
  H5Fclose(f);
  return attached;
}

}  // namespace piezosim::testing
