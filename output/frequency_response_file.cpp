#include "output/frequency_response_file.hpp"

#include <hdf5_hl.h>

#include "output/hdf5_support.hpp"

namespace piezosim {

void write_frequency_response(const std::string& path, const std::string& scenario_text,
                              const FrequencyResponseTable& table) {
  hdf5::silence_errors();
  const hdf5::Failure fl("HDF5 file '" + path + "'", true);
  H5Id fcpl = fl.untimed_plist(H5P_FILE_CREATE);
  H5Id file = fl.own(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose,
                     "cannot create the file");
  H5Id dcpl = fl.untimed_plist(H5P_DATASET_CREATE);
  H5Id gcpl = fl.untimed_plist(H5P_GROUP_CREATE);
  {
    H5Id text_type = fl.utf8_type(scenario_text.size() + 1);
    H5Id space = fl.scalar_space();
    H5Id ds = fl.own(H5Dcreate2(file.get(), "scenario", text_type.get(), space.get(), H5P_DEFAULT,
                                dcpl.get(), H5P_DEFAULT),
                     H5Dclose, "cannot create /scenario");
    fl.check(
        H5Dwrite(ds.get(), text_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, scenario_text.c_str()),
        "cannot write /scenario");
  }
  H5Id top =
      fl.own(H5Gcreate2(file.get(), "frequency_response", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
             H5Gclose, "cannot create /frequency_response");
  const std::string where = "/frequency_response/" + table.block;
  H5Id group =
      fl.own(H5Gcreate2(top.get(), table.block.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
             H5Gclose, "cannot create " + where);
  fl.attribute(group.get(), where, "outputs", table.outputs);
  fl.attribute(group.get(), where, "inputs", table.inputs);

  const hsize_t n[1] = {table.frequency.size()};
  H5Id fspace = fl.own(H5Screate_simple(1, n, nullptr), H5Sclose, "cannot create a dataspace");
  H5Id freq = fl.own(H5Dcreate2(group.get(), "frequency", H5T_IEEE_F64LE, fspace.get(), H5P_DEFAULT,
                                dcpl.get(), H5P_DEFAULT),
                     H5Dclose, "cannot create " + where + "/frequency");
  fl.check(H5Dwrite(freq.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                    table.frequency.data()),
           "cannot write " + where + "/frequency");
  fl.attribute(freq.get(), where + "/frequency", "unit", std::string("Hz"));
  fl.check(H5DSset_scale(freq.get(), "frequency"), "cannot make the frequency a dimension scale");

  const hsize_t dims[3] = {table.frequency.size(), table.outputs.size(), table.inputs.size()};
  H5Id space = fl.own(H5Screate_simple(3, dims, nullptr), H5Sclose, "cannot create a dataspace");
  const auto write = [&](const char* name, const std::vector<double>& values, const char* unit) {
    H5Id ds = fl.own(H5Dcreate2(group.get(), name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                dcpl.get(), H5P_DEFAULT),
                     H5Dclose, "cannot create " + where + "/" + name);
    fl.check(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
             "cannot write " + where + "/" + name);
    fl.attribute(ds.get(), where + "/" + name, "unit", std::string(unit));
    fl.check(H5DSattach_scale(ds.get(), freq.get(), 0), "cannot attach the frequency scale");
    fl.check(H5DSset_label(ds.get(), 0, "frequency"), "cannot label dimension 0");
    fl.check(H5DSset_label(ds.get(), 1, "output"), "cannot label dimension 1");
    fl.check(H5DSset_label(ds.get(), 2, "input"), "cannot label dimension 2");
  };
  write("magnitude", table.magnitude, "");
  write("phase", table.phase, "deg");
}

}  // namespace piezosim
