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
  hdf5::write_conventions(fl, file.get());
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
  hdf5::write_cf_attributes(fl, freq.get(), where + "/frequency", "Hz", "frequency");
  hdf5::make_coordinate(fl, freq.get(), where + "/frequency", "frequency");
  // The output and input axes are netCDF dimensions without values (the group's `outputs` and
  // `inputs` attributes name their entries).
  const H5Id output_dim = hdf5::create_plain_dimension(fl, group.get(), where + "/output", "output",
                                                       table.outputs.size());
  const H5Id input_dim =
      hdf5::create_plain_dimension(fl, group.get(), where + "/input", "input", table.inputs.size());

  const hsize_t dims[3] = {table.frequency.size(), table.outputs.size(), table.inputs.size()};
  H5Id space = fl.own(H5Screate_simple(3, dims, nullptr), H5Sclose, "cannot create a dataspace");
  const auto write = [&](const char* name, const std::vector<double>& values, const char* unit) {
    H5Id ds = fl.own(H5Dcreate2(group.get(), name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                dcpl.get(), H5P_DEFAULT),
                     H5Dclose, "cannot create " + where + "/" + name);
    fl.check(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
             "cannot write " + where + "/" + name);
    const std::string at = where + "/" + name;
    hdf5::write_cf_attributes(fl, ds.get(), at, unit, std::string(name));
    hdf5::attach_dimension(fl, ds.get(), at, freq.get(), 0, "frequency");
    hdf5::attach_dimension(fl, ds.get(), at, output_dim.get(), 1, "output");
    hdf5::attach_dimension(fl, ds.get(), at, input_dim.get(), 2, "input");
  };
  write("magnitude", table.magnitude, "");
  write("phase", table.phase, "deg");
}

}  // namespace piezosim
