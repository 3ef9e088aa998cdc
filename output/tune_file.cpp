// The tune file; see tune_file.hpp.
#include "output/tune_file.hpp"

#include <hdf5.h>
#include <hdf5_hl.h>

#include <algorithm>

#include "framework/error.hpp"
#include "output/hdf5_support.hpp"

namespace piezosim {

namespace {

/// A 1-D dataset of `n` values of `file_type` in `group`, the evaluation scale attached to it
/// (unless it is the scale), with a `units` attribute.
H5Id column(const hdf5::Failure& f, hid_t group, const std::string& name, hid_t file_type,
            hid_t mem_type, hsize_t n, const void* data, const std::string& units, hid_t scale) {
  H5Id space =
      f.own(H5Screate_simple(1, &n, nullptr), H5Sclose, "cannot create the dataspace of " + name);
  const H5Id dcpl = f.untimed_plist(H5P_DATASET_CREATE);
  H5Id d = f.own(
      H5Dcreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
      H5Dclose, "cannot create /tune/history/" + name);
  if (n > 0) {
    f.check(H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
            "cannot write /tune/history/" + name);
  }
  hdf5::write_cf_attributes(f, d.get(), "/tune/history/" + name, units, "");
  if (scale >= 0) {
    hdf5::attach_dimension(f, d.get(), "/tune/history/" + name, scale, 0, "evaluation");
  }
  return d;
}

void scalar(const hdf5::Failure& f, hid_t group, const std::string& name, double value,
            const std::string& units) {
  const H5Id space = f.scalar_space();
  const H5Id dcpl = f.untimed_plist(H5P_DATASET_CREATE);
  const H5Id d = f.own(H5Dcreate2(group, name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                  dcpl.get(), H5P_DEFAULT),
                       H5Dclose, "cannot create /tune/best/" + name);
  f.check(H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value),
          "cannot write /tune/best/" + name);
  hdf5::write_cf_attributes(f, d.get(), "/tune/best/" + name, units, "");
}

}  // namespace

void write_tune_file(const std::string& path, const TuneFileData& t) {
  hdf5::silence_errors();
  const hdf5::Failure f(path, true);
  const H5Id fcpl = f.untimed_plist(H5P_FILE_CREATE);
  const H5Id file = f.own(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose,
                          "cannot create the file");
  hdf5::write_conventions(f, file.get());
  const H5Id dcpl = f.untimed_plist(H5P_DATASET_CREATE);
  {
    const H5Id type = f.utf8_type(t.scenario_text.size() + 1);
    const H5Id space = f.scalar_space();
    const H5Id d = f.own(H5Dcreate2(file.get(), "scenario", type.get(), space.get(), H5P_DEFAULT,
                                    dcpl.get(), H5P_DEFAULT),
                         H5Dclose, "cannot create /scenario");
    f.check(H5Dwrite(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, t.scenario_text.c_str()),
            "cannot write /scenario");
  }
  const H5Id gcpl = f.untimed_plist(H5P_GROUP_CREATE);
  f.check(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
          "cannot track link order");
  const H5Id tune = f.own(H5Gcreate2(file.get(), "tune", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
                          H5Gclose, "cannot create /tune");
  f.attribute(tune.get(), "/tune", "objective", t.objective);
  f.attribute(tune.get(), "/tune", "sense", std::string(t.maximize ? "maximize" : "minimize"));
  f.attribute(tune.get(), "/tune", "method", t.method);
  f.attribute(tune.get(), "/tune", "return_code", t.return_code);
  f.attribute(tune.get(), "/tune", "evaluations", static_cast<std::int64_t>(t.status.size()));
  f.attribute(tune.get(), "/tune", "interrupted", static_cast<std::int64_t>(t.interrupted));
  f.attribute(tune.get(), "/tune", "feasible", static_cast<std::int64_t>(t.feasible));
  f.attribute(tune.get(), "/tune", "ranks", static_cast<std::int64_t>(t.ranks));
  f.attribute(tune.get(), "/tune", "threads", static_cast<std::int64_t>(t.threads));
  std::vector<std::string> names;
  for (const auto& p : t.parameters) names.push_back(p.name);
  f.attribute(tune.get(), "/tune", "parameters", names);
  f.attribute(tune.get(), "/tune", "constraints", t.constraints);

  const hsize_t n = t.status.size();
  {
    const H5Id h = f.own(H5Gcreate2(tune.get(), "history", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
                         H5Gclose, "cannot create /tune/history");
    std::vector<std::int64_t> index(n);
    for (hsize_t i = 0; i < n; ++i) index[i] = static_cast<std::int64_t>(i);
    const H5Id scale =
        column(f, h.get(), "evaluation", H5T_STD_I64LE, H5T_NATIVE_INT64, n, index.data(), "1", -1);
    hdf5::make_coordinate(f, scale.get(), "/tune/history/evaluation", "evaluation");
    const hid_t s = scale.get();
    column(f, h.get(), "start", H5T_STD_I64LE, H5T_NATIVE_INT64, n, t.start.data(), "1", s);
    column(f, h.get(), "rank", H5T_STD_I64LE, H5T_NATIVE_INT64, n, t.rank.data(), "1", s);
    for (const auto& p : t.parameters) {
      column(f, h.get(), p.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, p.values.data(), p.units, s);
    }
    column(f, h.get(), "objective", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, t.objective_values.data(),
           t.objective_units, s);
    for (std::size_t c = 0; c < t.constraint_values.size(); ++c) {
      const H5Id d = column(f, h.get(), "constraint_" + std::to_string(c), H5T_IEEE_F64LE,
                            H5T_NATIVE_DOUBLE, n, t.constraint_values[c].data(),
                            c < t.constraint_units.size() ? t.constraint_units[c] : "", s);
      f.attribute(d.get(), "constraint", "expression", t.constraints[c]);
    }
    column(f, h.get(), "feasible", H5T_STD_I8LE, H5T_NATIVE_INT8, n, t.feasible_flags.data(), "1",
           s);
    // Variable-length UTF-8 strings, netCDF's string type (netCDF-C 4.9 misreads a 1-D array of
    // fixed-length strings), as the sweep's summary.
    std::vector<const char*> cells;
    cells.reserve(t.status.size());
    for (const auto& text : t.status) cells.push_back(text.c_str());
    const H5Id text = f.utf8_type();
    column(f, h.get(), "status", text.get(), text.get(), n, cells.data(), "", s);
    column(f, h.get(), "wall_time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, t.wall_time.data(), "s",
           s);
    column(f, h.get(), "elapsed", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, t.elapsed.data(), "s", s);
  }
  {
    const H5Id b = f.own(H5Gcreate2(tune.get(), "best", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
                         H5Gclose, "cannot create /tune/best");
    for (std::size_t i = 0; i < t.parameters.size() && i < t.best_x.size(); ++i) {
      scalar(f, b.get(), t.parameters[i].name, t.best_x[i], t.parameters[i].units);
    }
    scalar(f, b.get(), "objective", t.best_objective, t.objective_units);
    f.attribute(b.get(), "/tune/best", "toml", t.best_toml);
  }
}

}  // namespace piezosim
