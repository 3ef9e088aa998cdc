// The run file's netCDF-4 view (issue 16, docs/postprocessing.md "The HDF5 layout"): every
// dimension of a signal has a dimension scale visible from its group, the time axis is the same
// dataset at /time/<axis> and /signals/<block>/<axis>, the width is /signals/width_<n>, CF's
// attributes; `ncdump -h` reads the file (skipped with a message where netcdf-bin is missing).
#include <doctest/doctest.h>
#include <hdf5.h>
#include <hdf5_hl.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "framework/error.hpp"
#include "output/hdf5_handle.hpp"
#include "output/hdf5_log.hpp"
#include "output/hdf5_reader.hpp"
#include "support/cli.hpp"
#include "support/h5_read.hpp"
#include "support/skip.hpp"

using piezosim::H5Id;
using piezosim::Hdf5Log;
using piezosim::LoggedSignal;

namespace {

/// Writes a two-axis log: b/x (width 1) and b/v (width 3) on `fast`, c/z (width 1) on `slow`.
void write_two_axis_log(const std::string& path) {
  Hdf5Log log(path, "x = 1\n");
  const int fast = log.add_time_axis("fast");
  const int slow = log.add_time_axis("slow");
  const int x = log.add_signal(LoggedSignal{"b", "x", "math.gain", "m", 1, 0.0, fast});
  const int v = log.add_signal(LoggedSignal{"b", "v", "math.mux", "V", 3, 0.0, fast});
  const int z = log.add_signal(LoggedSignal{"c", "z", "daq.sample_hold", "um", 1, 1e-3, slow});
  log.begin();
  for (int k = 0; k < 10; ++k) {
    const double t = 1e-4 * k;
    const double xs[1] = {2.0 * t};
    const double vs[3] = {t, -t, 3.0 * t};
    log.append_time(fast, t);
    log.append_row(x, xs);
    log.append_row(v, vs);
    if (k % 2 == 0) {
      const double zs[1] = {t};
      log.append_time(slow, t);
      log.append_row(z, zs);
    }
    log.flush_if_full();
  }
  log.close({}, {});
}

/// The object's address in the file (HDF5 1.10's object identity).
haddr_t address_of(hid_t file, const std::string& path) {
  H5O_info_t info{};
  REQUIRE(H5Oget_info_by_name2(file, path.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) >= 0);
  return info.addr;
}

bool same_object(hid_t file, const std::string& a, const std::string& b) {
  return address_of(file, a) == address_of(file, b);
}

/// Whether `scale` is attached to dimension `dim` of `dataset`.
bool attached(hid_t file, const std::string& dataset, const std::string& scale, unsigned dim) {
  const H5Id ds(H5Dopen2(file, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  const H5Id sc(H5Dopen2(file, scale.c_str(), H5P_DEFAULT), H5Dclose);
  REQUIRE(ds.valid());
  REQUIRE(sc.valid());
  return H5DSis_attached(ds.get(), sc.get(), dim) > 0;
}

}  // namespace

TEST_CASE("Hdf5Log netCDF view: each dimension has a scale its group sees") {
  piezosim::testing::TempDir dir;
  const std::string path = dir.file("two_axes.h5");
  write_two_axis_log(path);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const H5Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  REQUIRE(file.valid());
  const hid_t f = file.get();

  // The time axis in a block group is /time/<axis> itself (a hard link), not a copy.
  CHECK(same_object(f, "/signals/b/fast", "/time/fast"));
  CHECK(same_object(f, "/signals/c/slow", "/time/slow"));
  CHECK(H5Lexists(f, "/signals/b/slow", H5P_DEFAULT) == 0);  // only the axes a block uses
  CHECK(H5Lexists(f, "/signals/c/fast", H5P_DEFAULT) == 0);

  CHECK(attached(f, "/signals/b/x", "/time/fast", 0));
  CHECK(attached(f, "/signals/b/v", "/time/fast", 0));
  CHECK(attached(f, "/signals/c/z", "/time/slow", 0));
  CHECK(attached(f, "/signals/b/x", "/signals/width_1", 1));
  CHECK(attached(f, "/signals/c/z", "/signals/width_1", 1));
  CHECK(attached(f, "/signals/b/v", "/signals/width_3", 1));

  // A width dimension has the width's length and no values of its own.
  const auto width3 = piezosim::testing::read_dataset(path, "/signals/width_3");
  CHECK(width3.rows == 3);
  CHECK(piezosim::testing::read_string_attribute(path, "/signals/width_3", "NAME")
            .rfind("This is a netCDF dimension but not a netCDF variable.", 0) == 0);

  // CF.
  CHECK(piezosim::testing::read_string_attribute(path, "/", "Conventions") == "CF-1.10");
  CHECK(piezosim::testing::read_string_attribute(path, "/time/fast", "units") == "s");
  CHECK(piezosim::testing::read_string_attribute(path, "/time/fast", "axis") == "T");
  CHECK(piezosim::testing::read_string_attribute(path, "/time/fast", "standard_name") == "time");
  CHECK(piezosim::testing::read_string_attribute(path, "/signals/c/z", "units") == "um");
  CHECK(piezosim::testing::read_string_attribute(path, "/signals/c/z", "long_name") ==
        "c.z (daq.sample_hold)");
  CHECK(H5Aexists_by_name(f, "/signals/c/z", "unit", H5P_DEFAULT) == 0);  // one name only

  // Readers that list the signals see the signals, not the netCDF view's scales.
  const piezosim::Hdf5Reader reader(path);
  CHECK(reader.datasets("/signals") ==
        std::vector<std::string>{"/signals/b/v", "/signals/b/x", "/signals/c/z"});
  CHECK(reader.datasets("/time") == std::vector<std::string>{"/time/fast", "/time/slow"});
}

TEST_CASE("Hdf5Log netCDF view: ncdump -h reads a two-axis run file") {
  if (std::system("command -v ncdump >/dev/null 2>&1") != 0) {
    piezosim::testing::skip("no ncdump (Debian's netcdf-bin) on PATH");
    return;
  }
  piezosim::testing::TempDir dir;
  const std::string path = dir.file("two_axes.h5");
  write_two_axis_log(path);
  CHECK(std::system(("ncdump -h '" + path + "' >/dev/null").c_str()) == 0);
}

TEST_CASE("Hdf5Log netCDF view: a port named like its time axis or a block named width_<n>") {
  piezosim::testing::TempDir dir;
  {
    Hdf5Log log(dir.file("port.h5"), "");
    const int axis = log.add_time_axis("log");
    log.add_signal(LoggedSignal{"b", "log", "T", "", 1, 0.0, axis});
    CHECK_THROWS_WITH_AS(log.begin(), doctest::Contains("rename the port or the axis"),
                         piezosim::Error);
  }
  {
    Hdf5Log log(dir.file("block.h5"), "");
    const int axis = log.add_time_axis("log");
    log.add_signal(LoggedSignal{"width_2", "y", "T", "", 1, 0.0, axis});
    CHECK_THROWS_WITH_AS(log.begin(), doctest::Contains("rename the block"), piezosim::Error);
  }
}
