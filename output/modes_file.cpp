#include "output/modes_file.hpp"

#include <hdf5.h>
#include <hdf5_hl.h>

#include "framework/error.hpp"
#include "output/hdf5_support.hpp"

namespace piezosim {

namespace {
H5Id dataset(const hdf5::Failure& f, hid_t group, const char* name, int rank, const hsize_t* dims,
             const double* data, const std::string& unit) {
  H5Id space = f.own(H5Screate_simple(rank, dims, nullptr), H5Sclose,
                     std::string("cannot create the dataspace of ") + name);
  const H5Id dcpl = f.untimed_plist(H5P_DATASET_CREATE);
  H5Id d = f.own(
      H5Dcreate2(group, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
      H5Dclose, std::string("cannot create ") + name);
  f.check(H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          std::string("cannot write ") + name);
  hdf5::write_cf_attributes(f, d.get(), name, unit, "");
  return d;
}
}  // namespace

void write_modes_file(const std::string& path, const std::vector<ModesRecord>& records) {
  hdf5::silence_errors();
  const hdf5::Failure f(path, true);
  const H5Id fcpl = f.untimed_plist(H5P_FILE_CREATE);
  const H5Id file = f.own(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose,
                          "cannot create the file");
  const H5Id gcpl = f.untimed_plist(H5P_GROUP_CREATE);
  hdf5::write_conventions(f, file.get());
  const H5Id modes = f.own(H5Gcreate2(file.get(), "modes", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
                           H5Gclose, "cannot create /modes");
  for (const ModesRecord& r : records) {
    const H5Id group =
        f.own(H5Gcreate2(modes.get(), r.block.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
              H5Gclose, "cannot create /modes/" + r.block);
    const hsize_t k = r.frequencies.size();
    const hsize_t points = r.x.size();
    const std::string where = "/modes/" + r.block;
    // The netCDF dimensions: `mode` (no values of its own: frequencies is the variable along it)
    // and the coordinate x.
    const H5Id mode = hdf5::create_plain_dimension(f, group.get(), where + "/mode", "mode", k);
    const H5Id frequencies =
        dataset(f, group.get(), "frequencies", 1, &k, r.frequencies.data(), "Hz");
    hdf5::attach_dimension(f, frequencies.get(), where + "/frequencies", mode.get(), 0, "mode");
    const H5Id x = dataset(f, group.get(), "x", 1, &points, r.x.data(), "m");
    hdf5::make_coordinate(f, x.get(), where + "/x", "x");
    const hsize_t dims[2] = {k, points};
    const H5Id shapes = dataset(f, group.get(), "shapes", 2, dims, r.shapes.data(), "");
    hdf5::attach_dimension(f, shapes.get(), where + "/shapes", mode.get(), 0, "mode");
    hdf5::attach_dimension(f, shapes.get(), where + "/shapes", x.get(), 1, "x");
  }
}

}  // namespace piezosim
