// The HDF5 files of a sweep; see sweep_file.hpp.
#include "output/sweep_file.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <utility>

#include "output/hdf5_log.hpp"
#include "output/hdf5_support.hpp"
#include "output/run_meta.hpp"

namespace piezosim {

std::mutex& hdf5_mutex() {
  static std::mutex m;
  return m;
}

bool hdf5_is_threadsafe() {
  static const bool safe = [] {
    // For tests of the serialised path: behave as with a libhdf5 that is not thread-safe.
    if (const char* v = std::getenv("PIEZOSIM_HDF5_ASSUME_UNSAFE"); v != nullptr && *v == '1') {
      return false;
    }
    hbool_t ts = 0;
    return H5is_library_threadsafe(&ts) >= 0 && ts != 0;
  }();
  return safe;
}

namespace {

/// The sweep's messages name the file, without HDF5's error stack.
hdf5::Failure failure_of(const std::string& file) {
  return hdf5::Failure("HDF5 file '" + file + "'", false);
}

void attr_meta(const hdf5::Failure& f, hid_t obj, const std::string& name, const MetaValue& v) {
  switch (v.kind) {
    case MetaValue::Kind::kNumber:
      f.attribute(obj, "", name, v.number);
      break;
    case MetaValue::Kind::kInteger:
      f.attribute(obj, "", name, v.integer);
      break;
    case MetaValue::Kind::kString:
      f.attribute(obj, "", name, v.text);
      break;
  }
}

void attr_value(const hdf5::Failure& f, hid_t obj, const std::string& name, const SweepValue& v) {
  switch (v.kind) {
    case SweepValue::Kind::kNumber:
      f.attribute(obj, "", name, v.number);
      break;
    case SweepValue::Kind::kInteger:
    case SweepValue::Kind::kBool:
      f.attribute(obj, "", name, v.integer);
      break;
    default:
      f.attribute(obj, "", name, v.display());
      break;
  }
}

/// Root attributes of a run file: its index and its parameter values.
void write_run_attributes(const std::string& file, std::size_t index, const SweepSpec& spec) {
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  hdf5::silence_errors();
  const hdf5::Failure f = failure_of(file);
  H5Id h = f.own(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose,
                 "cannot reopen the run file");
  f.attribute(h.get(), "", "sweep_index", static_cast<std::int64_t>(index));
  for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
    attr_value(f, h.get(), spec.parameters[j].name, spec.values[index][j]);
  }
  f.check(h.reset(), "cannot close the run file");
}

}  // namespace

void SweepFile::create(const std::string& output) {
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  hdf5::silence_errors();
  const hdf5::Failure f = failure_of(output);
  // A placeholder until the summary replaces it: /sweep status = "running".
  H5Id file = f.own(H5Fcreate(output.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                    "cannot create the file");
  H5Id g = f.own(H5Gcreate2(file.get(), "sweep", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                 "cannot create /sweep");
  f.attribute(g.get(), "", "status", std::string("running"));
  g.reset();
  f.check(file.reset(), "cannot close the file");
}

void SweepFile::before_threads() { (void)hdf5_is_threadsafe(); }

void SweepFile::log_run(SweepRunFile& file, const Scenario& sc, Simulator& sim,
                        const std::atomic<bool>* interrupt,
                        const std::function<void(const RunResult&)>& ran) {
  // A thread-safe libhdf5 serialises its own calls, so runs log concurrently; otherwise the
  // whole logged run holds the one HDF5 mutex.
  const std::vector<IncludedFile> included = included_files(sc);  // the files as the run starts
  std::unique_lock<std::mutex> serial(hdf5_mutex(), std::defer_lock);
  if (!hdf5_is_threadsafe()) serial.lock();
  {
    Hdf5Log log(file.path, sc.text_as_run);
    log.configure(sc.log);
    file.created = true;
    const RunResult r = sim.run(&log, interrupt);
    ran(r);
    log.close(run_meta(sc, sim, r), r.metrics);
  }
  if (serial.owns_lock()) serial.unlock();
  write_run_attributes(file.path, file.index, *file.spec);
  if (!included.empty()) {
    const std::lock_guard<std::mutex> lock(hdf5_mutex());
    write_included_files(file.path, included);
  }
}

void SweepFile::write_summary(const SweepSummary& s) {
  const std::string& out = s.output;
  const SummaryTable& table = s.table;
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  hdf5::silence_errors();
  const hdf5::Failure fl = failure_of(out);
  H5Id fcpl = fl.untimed_plist(H5P_FILE_CREATE);
  H5Id file = fl.own(H5Fcreate(out.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose,
                     "cannot create the sweep file");
  const hid_t f = file.get();
  hdf5::write_conventions(fl, f);
  H5Id dcpl = fl.untimed_plist(H5P_DATASET_CREATE);
  {
    // Fixed-length, as in a run file: a variable-length string would set up the global heap.
    const std::string& text = s.plan.base.text_as_run;
    H5Id text_type = fl.utf8_type(text.size() + 1);
    H5Id space = fl.scalar_space();
    H5Id ds = fl.own(H5Dcreate2(f, "scenario", text_type.get(), space.get(), H5P_DEFAULT,
                                dcpl.get(), H5P_DEFAULT),
                     H5Dclose, "cannot create /scenario");
    fl.check(H5Dwrite(ds.get(), text_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str()),
             "cannot write /scenario");
  }
  H5Id gcpl = fl.untimed_plist(H5P_GROUP_CREATE);
  fl.check(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
           "cannot track link order");
  {
    H5Id g = fl.own(H5Gcreate2(f, "sweep", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose,
                    "cannot create /sweep");
    for (const auto& [name, value] : s.attributes) attr_meta(fl, g.get(), name, value);
    std::vector<std::string> names, hows, units;
    for (const auto& p : s.plan.spec.parameters) {
      names.push_back(p.name);
      hows.push_back(p.how);
      units.push_back(p.unit);
    }
    fl.attribute(g.get(), "", "parameters", names);
    fl.attribute(g.get(), "", "parameter_ranges", hows);
    fl.attribute(g.get(), "", "parameter_units", units);
  }
  {
    H5Id g = fl.own(H5Gcreate2(f, "summary", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose,
                    "cannot create /summary");
    std::vector<std::string> names;
    for (const auto& c : table.columns) names.push_back(c.name);
    fl.attribute(g.get(), "", "columns", names);
    const hsize_t n[1] = {table.rows};
    H5Id space = fl.own(H5Screate_simple(1, n, nullptr), H5Sclose, "cannot create a dataspace");
    std::vector<std::pair<H5Id, std::string>> column_datasets;
    for (const auto& c : table.columns) {
      const std::string where = "/summary/" + c.name;
      // Text columns (status, message, non-numeric parameters) are variable-length UTF-8
      // strings, netCDF's string type: netCDF-C 4.9 misreads a 1-D array of fixed-length strings
      // (every element after the first as NIL). They cost HDF5's global heap (the 201 strings of
      // a 100-run summary took 6.7 M instructions to write), once per sweep.
      H5Id text_type = c.numeric ? H5Id() : fl.utf8_type();
      const hid_t file_type = !c.numeric  ? text_type.get()
                              : c.integer ? H5T_STD_I64LE
                                          : H5T_IEEE_F64LE;
      H5Id ds = fl.own(H5Dcreate2(g.get(), c.name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                  dcpl.get(), H5P_DEFAULT),
                       H5Dclose, "cannot create " + where);
      if (table.rows > 0) {
        herr_t st = 0;
        if (!c.numeric) {
          std::vector<const char*> cells;
          cells.reserve(table.rows);
          for (std::size_t i = 0; i < table.rows; ++i) cells.push_back(c.texts[i].c_str());
          st = H5Dwrite(ds.get(), text_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, cells.data());
        } else if (c.integer) {
          st = H5Dwrite(ds.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                        c.integers.data());
        } else {
          st = H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                        c.numbers.data());
        }
        fl.check(st, "cannot write " + where);
      }
      fl.attribute(ds.get(), "", "kind", c.kind);
      hdf5::write_cf_attributes(fl, ds.get(), "", c.unit, c.name);
      column_datasets.emplace_back(std::move(ds), c.name);
    }
    // The netCDF dimension of the rows: the index column is its coordinate (xarray's
    // ds.sel(index=i)); without one, a dimension `run` without values.
    const auto index = std::find_if(column_datasets.begin(), column_datasets.end(),
                                    [](const auto& c) { return c.second == "index"; });
    H5Id run_dim;
    hid_t rows_scale = -1;
    if (index != column_datasets.end()) {
      hdf5::make_coordinate(fl, index->first.get(), "/summary/index", "index");
      rows_scale = index->first.get();
    } else {
      run_dim = hdf5::create_plain_dimension(fl, g.get(), "/summary/run", "run", table.rows);
      rows_scale = run_dim.get();
    }
    for (const auto& [ds, name] : column_datasets) {
      if (ds.get() == rows_scale) continue;
      hdf5::attach_dimension(fl, ds.get(), "/summary/" + name, rows_scale, 0, "run");
    }
  }
  {
    H5Id g = fl.own(H5Gcreate2(f, "runs", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose,
                    "cannot create /runs");
    // Relative to the sweep file's folder, so the folder can move as a whole.
    const std::string dir = std::filesystem::path(s.runs_dir).filename().string();
    for (const auto& r : s.runs) {
      if (!r.has_file || s.runs_dir.empty()) continue;
      const std::string target = dir + "/" + std::to_string(r.index) + ".h5";
      fl.check(H5Lcreate_external(target.c_str(), "/", g.get(), std::to_string(r.index).c_str(),
                                  H5P_DEFAULT, H5P_DEFAULT),
               "cannot link /runs/" + std::to_string(r.index));
    }
  }
  fl.check(file.reset(), "cannot close the sweep file");
}

}  // namespace piezosim
