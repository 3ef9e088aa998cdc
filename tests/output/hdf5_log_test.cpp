// Tests of the HDF5 run file writer: the file is written through Hdf5Log and read back with the
// plain HDF5 C API (and h5py when available), so the layout contract is checked independently of
// the writer's own code paths.
#include "output/hdf5_log.hpp"

#include <doctest/doctest.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "framework/error.hpp"
#include "framework/registry.hpp"
#include "output/hdf5_handle.hpp"
#include "support/skip.hpp"

namespace fs = std::filesystem;
using piezosim::H5Id;
using piezosim::Hdf5Log;
using piezosim::LoggedSignal;
using piezosim::MetaValue;
using piezosim::MetricValue;

namespace {

/// A fresh directory under the system temp dir, removed with its contents afterwards.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() / ("piezosim_hdf5_log_test_" + std::to_string(::getpid()) +
                                         "_" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// Reading helpers: REQUIRE on every HDF5 return value, so that a broken file fails loudly.

H5Id open_file(const std::string& path, unsigned flags = H5F_ACC_RDONLY) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t id = H5Fopen(path.c_str(), flags, H5P_DEFAULT);
  REQUIRE_MESSAGE(id >= 0, "cannot open " << path);
  return H5Id(id, H5Fclose);
}

H5Id open_dataset(hid_t file, const std::string& name) {
  const hid_t id = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  REQUIRE_MESSAGE(id >= 0, "cannot open dataset " << name);
  return H5Id(id, H5Dclose);
}

std::vector<hsize_t> dims_of(hid_t dataset, std::vector<hsize_t>* max_dims = nullptr) {
  H5Id space(H5Dget_space(dataset), H5Sclose);
  REQUIRE(space.valid());
  const int rank = H5Sget_simple_extent_ndims(space.get());
  REQUIRE(rank >= 0);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), max(static_cast<std::size_t>(rank));
  REQUIRE(H5Sget_simple_extent_dims(space.get(), dims.data(), max.data()) == rank);
  if (max_dims != nullptr) *max_dims = max;
  return dims;
}

std::vector<double> read_doubles(hid_t dataset) {
  std::size_t n = 1;
  for (hsize_t d : dims_of(dataset)) n *= d;
  std::vector<double> values(n);
  if (n > 0) {
    REQUIRE(H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
  }
  return values;
}

/// Reads a string (variable- or fixed-length) from an attribute or dataset of string type.
std::string read_string(hid_t object, bool is_attribute) {
  H5Id type(is_attribute ? H5Aget_type(object) : H5Dget_type(object), H5Tclose);
  REQUIRE(type.valid());
  REQUIRE(H5Tget_class(type.get()) == H5T_STRING);
  CHECK(H5Tget_cset(type.get()) == H5T_CSET_UTF8);
  const htri_t variable = H5Tis_variable_str(type.get());
  REQUIRE(variable >= 0);
  if (variable > 0) {
    H5Id mem(H5Tcopy(H5T_C_S1), H5Tclose);
    REQUIRE(H5Tset_size(mem.get(), H5T_VARIABLE) >= 0);
    REQUIRE(H5Tset_cset(mem.get(), H5T_CSET_UTF8) >= 0);
    char* text = nullptr;
    const herr_t status = is_attribute
                              ? H5Aread(object, mem.get(), &text)
                              : H5Dread(object, mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text);
    REQUIRE(status >= 0);
    std::string result = text != nullptr ? text : "";
    H5free_memory(text);
    return result;
  }
  const std::size_t size = H5Tget_size(type.get());
  std::string buffer(size, '\0');
  const herr_t status =
      is_attribute ? H5Aread(object, type.get(), buffer.data())
                   : H5Dread(object, type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data());
  REQUIRE(status >= 0);
  return buffer.substr(0, buffer.find('\0'));
}

H5Id open_attribute(hid_t object, const std::string& name) {
  const hid_t id = H5Aopen(object, name.c_str(), H5P_DEFAULT);
  REQUIRE_MESSAGE(id >= 0, "no attribute " << name);
  return H5Id(id, H5Aclose);
}

std::string string_attribute(hid_t object, const std::string& name) {
  H5Id attr = open_attribute(object, name);
  return read_string(attr.get(), true);
}

double double_attribute(hid_t object, const std::string& name) {
  H5Id attr = open_attribute(object, name);
  H5Id type(H5Aget_type(attr.get()), H5Tclose);
  CHECK(H5Tget_class(type.get()) == H5T_FLOAT);
  double value = 0;
  REQUIRE(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value) >= 0);
  return value;
}

std::int64_t int64_attribute(hid_t object, const std::string& name) {
  H5Id attr = open_attribute(object, name);
  H5Id type(H5Aget_type(attr.get()), H5Tclose);
  CHECK(H5Tget_class(type.get()) == H5T_INTEGER);
  CHECK(H5Tget_size(type.get()) == 8);
  std::int64_t value = 0;
  REQUIRE(H5Aread(attr.get(), H5T_NATIVE_INT64, &value) >= 0);
  return value;
}

std::string dimension_label(hid_t dataset, unsigned dim) {
  char label[64] = {};
  REQUIRE(H5DSget_label(dataset, dim, label, sizeof label) >= 0);
  return label;
}

// Deterministic test data: every value identifies its signal, row and component.
double time_value(int axis, std::size_t row) {
  return (axis + 1) * 1e-3 * static_cast<double>(row);
}
double signal_value(int signal, std::size_t row, int component) {
  return signal * 1e6 + static_cast<double>(row) + 0.25 * component;
}

/// Appends `rows` instants to an axis and its signals the way the engine does: time first, one
/// row per signal, then flush_if_full().
void append_instants(Hdf5Log& log, int axis, const std::vector<std::pair<int, int>>& signals,
                     std::size_t first_row, std::size_t rows) {
  std::vector<double> row;
  for (std::size_t r = first_row; r < first_row + rows; ++r) {
    log.append_time(axis, time_value(axis, r));
    for (auto [index, width] : signals) {
      row.resize(static_cast<std::size_t>(width));
      for (int c = 0; c < width; ++c) row[static_cast<std::size_t>(c)] = signal_value(index, r, c);
      log.append_row(index, row.data());
    }
    log.flush_if_full();
  }
}

void check_signal_values(hid_t file, const std::string& name, int index, int width,
                         std::size_t rows) {
  H5Id ds = open_dataset(file, name);
  const auto dims = dims_of(ds.get());
  REQUIRE(dims.size() == 2);
  REQUIRE(dims[0] == rows);
  REQUIRE(dims[1] == static_cast<hsize_t>(width));
  const auto values = read_doubles(ds.get());
  std::size_t mismatches = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    for (int c = 0; c < width; ++c) {
      if (values[r * static_cast<std::size_t>(width) + static_cast<std::size_t>(c)] !=
          signal_value(index, r, c)) {
        ++mismatches;
      }
    }
  }
  CHECK_MESSAGE(mismatches == 0, name << ": " << mismatches << " wrong values");
}

void check_time_values(hid_t file, const std::string& name, int axis, std::size_t rows) {
  H5Id ds = open_dataset(file, name);
  const auto dims = dims_of(ds.get());
  REQUIRE(dims.size() == 1);
  REQUIRE(dims[0] == rows);
  const auto values = read_doubles(ds.get());
  std::size_t mismatches = 0;
  for (std::size_t r = 0; r < rows; ++r) mismatches += values[r] != time_value(axis, r);
  CHECK_MESSAGE(mismatches == 0, name << ": " << mismatches << " wrong values");
}

const std::string kScenario =
    "# piezo harvester, µ-scale — Ω\n[solver]\nmethod = \"arkode\"\nrtol = 1e-8\n";

// Two axes, three signals (one of width 2); fast axis gets 2 full chunks plus a tail.
constexpr std::size_t kFastRows = 2 * Hdf5Log::kChunkRows + 123;
constexpr std::size_t kSlowRows = 1500;

/// Writes the standard file: signals 0 (width 1) and 1 (width 2) on axis 0 "fast", signal 2 on
/// axis 1 "slow". The slow axis is interleaved with the fast one, so flushes triggered by the fast
/// axis write unaligned slices of the slow one.
void write_standard_file(const std::string& path, bool do_close = true) {
  Hdf5Log log(path, kScenario);
  const int fast = log.add_time_axis("fast");
  const int slow = log.add_time_axis("slow");
  REQUIRE(fast == 0);
  REQUIRE(slow == 1);
  REQUIRE(log.add_signal({"beam", "tip_displacement", "CantileverBeam", "m", 1, 0.0, fast}) == 0);
  REQUIRE(log.add_signal({"beam", "modal_state", "CantileverBeam", "", 2, -1.0, fast}) == 1);
  REQUIRE(log.add_signal({"rect", "v_out", "Rectifier", "V", 1, 1e-3, slow}) == 2);
  log.begin();
  std::size_t slow_done = 0;
  for (std::size_t r = 0; r < kFastRows; r += 100) {
    const std::size_t n = std::min<std::size_t>(100, kFastRows - r);
    append_instants(log, fast, {{0, 1}, {1, 2}}, r, n);
    const std::size_t slow_n = std::min<std::size_t>(17, kSlowRows - slow_done);
    append_instants(log, slow, {{2, 1}}, slow_done, slow_n);
    slow_done += slow_n;
  }
  append_instants(log, slow, {{2, 1}}, slow_done, kSlowRows - slow_done);
  if (!do_close) return;  // the destructor closes
  log.close({{"version", MetaValue::of(std::string("0.1.0"))},
             {"status", MetaValue::of(std::string("ok"))},
             {"solver.rtol", MetaValue::of(1e-8)},
             {"stats.steps", MetaValue::of(std::int64_t{123456789012})}},
            {{"rect", "energy", 1.5e-3, "J"},
             {"rect", "peak_power", 0.25, "W"},
             {"beam", "max_stress", 2.5e6, "Pa"}});
}

std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("Hdf5Log: signals, time axes, attributes, scales, scenario, meta and metrics") {
  TempDir dir;
  const std::string path = dir.file("run.h5");
  write_standard_file(path);

  H5Id file = open_file(path);
  const hid_t f = file.get();

  check_time_values(f, "/time/fast", 0, kFastRows);
  check_time_values(f, "/time/slow", 1, kSlowRows);
  check_signal_values(f, "/signals/beam/tip_displacement", 0, 1, kFastRows);
  check_signal_values(f, "/signals/beam/modal_state", 1, 2, kFastRows);
  check_signal_values(f, "/signals/rect/v_out", 2, 1, kSlowRows);

  SUBCASE("signal attributes, chunking and extendibility") {
    struct Expect {
      const char* name;
      const char* unit;
      const char* block_type;
      double period;
      hsize_t width;
    };
    for (const Expect& e : {Expect{"/signals/beam/tip_displacement", "m", "CantileverBeam", 0.0, 1},
                            Expect{"/signals/beam/modal_state", "", "CantileverBeam", -1.0, 2},
                            Expect{"/signals/rect/v_out", "V", "Rectifier", 1e-3, 1}}) {
      CAPTURE(e.name);
      H5Id ds = open_dataset(f, e.name);
      CHECK(string_attribute(ds.get(), "units") == e.unit);
      CHECK(string_attribute(ds.get(), "block_type") == e.block_type);
      CHECK(double_attribute(ds.get(), "sample_period") == e.period);
      std::vector<hsize_t> max_dims;
      dims_of(ds.get(), &max_dims);
      CHECK(max_dims[0] == H5S_UNLIMITED);
      CHECK(max_dims[1] == e.width);
      H5Id type(H5Dget_type(ds.get()), H5Tclose);
      CHECK(H5Tequal(type.get(), H5T_IEEE_F64LE) > 0);
      H5Id dcpl(H5Dget_create_plist(ds.get()), H5Pclose);
      REQUIRE(H5Pget_layout(dcpl.get()) == H5D_CHUNKED);
      hsize_t chunk[2] = {};
      REQUIRE(H5Pget_chunk(dcpl.get(), 2, chunk) == 2);
      CHECK(chunk[0] == Hdf5Log::kChunkRows);
      CHECK(chunk[1] == e.width);
    }
  }

  SUBCASE("time axes are dimension scales attached to dim 0 of their signals") {
    H5Id fast = open_dataset(f, "/time/fast");
    H5Id slow = open_dataset(f, "/time/slow");
    CHECK(H5DSis_scale(fast.get()) > 0);
    CHECK(H5DSis_scale(slow.get()) > 0);
    CHECK(string_attribute(fast.get(), "units") == "s");
    CHECK(string_attribute(slow.get(), "units") == "s");
    std::vector<hsize_t> max_dims;
    dims_of(fast.get(), &max_dims);
    CHECK(max_dims[0] == H5S_UNLIMITED);

    H5Id tip = open_dataset(f, "/signals/beam/tip_displacement");
    H5Id modal = open_dataset(f, "/signals/beam/modal_state");
    H5Id v_out = open_dataset(f, "/signals/rect/v_out");
    CHECK(H5DSis_attached(tip.get(), fast.get(), 0) > 0);
    CHECK(H5DSis_attached(modal.get(), fast.get(), 0) > 0);
    CHECK(H5DSis_attached(v_out.get(), slow.get(), 0) > 0);
    CHECK(H5DSis_attached(v_out.get(), fast.get(), 0) == 0);
    CHECK(H5DSget_num_scales(modal.get(), 0) == 1);
    // Issue 16: the width is a named netCDF dimension too, /signals/width_<n> (it was unscaled).
    CHECK(H5DSget_num_scales(modal.get(), 1) == 1);
    H5Id width = open_dataset(f, "/signals/width_" + std::to_string(dims_of(modal.get())[1]));
    CHECK(H5DSis_attached(modal.get(), width.get(), 1) > 0);
    CHECK(dimension_label(modal.get(), 0) == "time");
    CHECK(dimension_label(modal.get(), 1) == "component");
  }

  SUBCASE("/scenario round-trips (UTF-8)") {
    H5Id ds = open_dataset(f, "/scenario");
    H5Id space(H5Dget_space(ds.get()), H5Sclose);
    CHECK(H5Sget_simple_extent_type(space.get()) == H5S_SCALAR);
    CHECK(read_string(ds.get(), false) == kScenario);
  }

  SUBCASE("/meta attributes keep their kinds; the engine's status wins") {
    H5Id meta(H5Gopen2(f, "/meta", H5P_DEFAULT), H5Gclose);
    REQUIRE(meta.valid());
    CHECK(string_attribute(meta.get(), "version") == "0.1.0");
    CHECK(string_attribute(meta.get(), "status") == "ok");
    CHECK(double_attribute(meta.get(), "solver.rtol") == 1e-8);
    CHECK(int64_attribute(meta.get(), "stats.steps") == 123456789012);
    H5O_info_t info;
    REQUIRE(H5Oget_info2(meta.get(), &info, H5O_INFO_NUM_ATTRS) >= 0);
    CHECK(info.num_attrs == 4);
  }

  SUBCASE("/metrics are float64 scalars with a unit") {
    struct Expect {
      const char* name;
      double value;
      const char* unit;
    };
    for (const Expect& e : {Expect{"/metrics/rect/energy", 1.5e-3, "J"},
                            Expect{"/metrics/rect/peak_power", 0.25, "W"},
                            Expect{"/metrics/beam/max_stress", 2.5e6, "Pa"}}) {
      CAPTURE(e.name);
      H5Id ds = open_dataset(f, e.name);
      H5Id space(H5Dget_space(ds.get()), H5Sclose);
      CHECK(H5Sget_simple_extent_type(space.get()) == H5S_SCALAR);
      double value = 0;
      REQUIRE(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value) >= 0);
      CHECK(value == e.value);
      CHECK(string_attribute(ds.get(), "units") == e.unit);
    }
  }
}

TEST_CASE("Hdf5Log: a closed file opens without SWMR and without h5clear") {
  TempDir dir;
  const std::string path = dir.file("run.h5");
  write_standard_file(path);
  // Read-write (not only read-only): close() must have cleared the SWMR-writer marks.
  H5Id file = open_file(path, H5F_ACC_RDWR);
  CHECK(file.valid());
}

TEST_CASE("Hdf5Log: an empty axis still gives (0, width) datasets") {
  TempDir dir;
  const std::string path = dir.file("empty.h5");
  {
    Hdf5Log log(path, "");
    const int axis = log.add_time_axis("events");
    log.add_signal({"probe", "x", "Probe", "m", 3, 0.5, axis});
    log.add_signal({"probe", "y", "Probe", "m", 1, 0.5, axis});
    log.begin();
    log.flush();  // flushing nothing is fine
    log.close({}, {});
  }
  H5Id file = open_file(path);
  H5Id x = open_dataset(file.get(), "/signals/probe/x");
  std::vector<hsize_t> max_dims;
  CHECK(dims_of(x.get(), &max_dims) == std::vector<hsize_t>{0, 3});
  CHECK(max_dims == std::vector<hsize_t>{H5S_UNLIMITED, 3});
  H5Id y = open_dataset(file.get(), "/signals/probe/y");
  CHECK(dims_of(y.get()) == std::vector<hsize_t>{0, 1});
  H5Id t = open_dataset(file.get(), "/time/events");
  CHECK(dims_of(t.get()) == std::vector<hsize_t>{0});
  CHECK(H5DSis_attached(x.get(), t.get(), 0) > 0);
  CHECK(read_doubles(x.get()).empty());
  H5Id scenario = open_dataset(file.get(), "/scenario");
  CHECK(read_string(scenario.get(), false).empty());
  H5Id meta(H5Gopen2(file.get(), "/meta", H5P_DEFAULT), H5Gclose);
  CHECK(string_attribute(meta.get(), "status") == "complete");
  H5Id metrics(H5Gopen2(file.get(), "/metrics", H5P_DEFAULT), H5Gclose);
  CHECK(metrics.valid());
}

TEST_CASE("Hdf5Log: close() before begin() still creates the declared datasets") {
  TempDir dir;
  const std::string path = dir.file("unbegun.h5");
  {
    Hdf5Log log(path, "x");
    log.add_signal({"b", "p", "T", "", 2, 0, log.add_time_axis("t")});
    log.close({{"status", MetaValue::of(std::string("failed"))}}, {});
    log.close({}, {});  // a second close is a no-op
  }
  H5Id file = open_file(path);
  H5Id ds = open_dataset(file.get(), "/signals/b/p");
  CHECK(dims_of(ds.get()) == std::vector<hsize_t>{0, 2});
  H5Id meta(H5Gopen2(file.get(), "/meta", H5P_DEFAULT), H5Gclose);
  CHECK(string_attribute(meta.get(), "status") == "failed");
}

TEST_CASE("Hdf5Log: the destructor closes an unclosed log with status incomplete") {
  TempDir dir;
  const std::string path = dir.file("abandoned.h5");
  write_standard_file(path, /*do_close=*/false);
  H5Id file = open_file(path);
  // Even the rows still buffered at destruction are written.
  check_signal_values(file.get(), "/signals/beam/modal_state", 1, 2, kFastRows);
  check_time_values(file.get(), "/time/slow", 1, kSlowRows);
  H5Id meta(H5Gopen2(file.get(), "/meta", H5P_DEFAULT), H5Gclose);
  CHECK(string_attribute(meta.get(), "status") == "incomplete");
}

TEST_CASE("Hdf5Log: an instant interrupted by an exception is dropped on close") {
  constexpr std::size_t kRows = Hdf5Log::kChunkRows + 10;
  for (const bool use_destructor : {false, true}) {
    CAPTURE(use_destructor);
    TempDir dir;
    const std::string path = dir.file("interrupted.h5");
    {
      Hdf5Log log(path, "x");
      const int axis = log.add_time_axis("t");
      log.add_signal({"a", "x", "A", "", 1, 0, axis});
      log.add_signal({"a", "q", "A", "", 2, 0, axis});
      log.begin();
      append_instants(log, axis, {{0, 1}, {1, 2}}, 0, kRows);
      // The next instant: time and the first signal, then the second block "throws".
      log.append_time(axis, time_value(axis, kRows));
      const double x = signal_value(0, kRows, 0);
      log.append_row(0, &x);
      CHECK_THROWS_AS(log.flush(), piezosim::Error);  // flush() itself stays strict
      if (!use_destructor) log.close({{"status", MetaValue::of(std::string("failed"))}}, {});
    }
    H5Id file = open_file(path);
    check_time_values(file.get(), "/time/t", 0, kRows);
    check_signal_values(file.get(), "/signals/a/x", 0, 1, kRows);
    check_signal_values(file.get(), "/signals/a/q", 1, 2, kRows);
    H5Id meta(H5Gopen2(file.get(), "/meta", H5P_DEFAULT), H5Gclose);
    CHECK(string_attribute(meta.get(), "status") == (use_destructor ? "incomplete" : "failed"));
  }
}

TEST_CASE("Hdf5Log: a log destroyed before begin() leaves a readable file") {
  TempDir dir;
  const std::string path = dir.file("early.h5");
  {
    Hdf5Log log(path, "scenario");
    log.add_time_axis("t");
  }
  H5Id file = open_file(path);
  H5Id scenario = open_dataset(file.get(), "/scenario");
  CHECK(read_string(scenario.get(), false) == "scenario");
  H5Id meta(H5Gopen2(file.get(), "/meta", H5P_DEFAULT), H5Gclose);
  CHECK(string_attribute(meta.get(), "status") == "incomplete");
}

TEST_CASE("Hdf5Log: a process killed after flush() leaves exactly the flushed rows") {
  TempDir dir;
  const std::string path = dir.file("killed.h5");
  constexpr std::size_t kFlushedRows = Hdf5Log::kChunkRows + 1000;  // one automatic, one manual
  constexpr std::size_t kLostRows = 700;

  std::fflush(nullptr);  // do not duplicate buffered output in the child
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // Never return into doctest from the child: exit codes tell the parent what went wrong.
    try {
      Hdf5Log log(path, kScenario);
      const int axis = log.add_time_axis("t");
      log.add_signal({"a", "x", "A", "m", 1, 0.0, axis});
      log.add_signal({"a", "q", "A", "", 2, 0.0, axis});
      log.begin();
      append_instants(log, axis, {{0, 1}, {1, 2}}, 0, kFlushedRows);
      log.flush();
      append_instants(log, axis, {{0, 1}, {1, 2}}, kFlushedRows, kLostRows);
      ::raise(SIGKILL);
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(4);
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE_MESSAGE(WIFSIGNALED(status), "child exited with " << WEXITSTATUS(status));
  REQUIRE(WTERMSIG(status) == SIGKILL);

  // The crashed writer left the SWMR-writer marks in the superblock; a SWMR reader accepts them
  // (a plain H5Fopen would ask for `h5clear -s`).
  H5Id file = open_file(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ);
  check_time_values(file.get(), "/time/t", 0, kFlushedRows);
  check_signal_values(file.get(), "/signals/a/x", 0, 1, kFlushedRows);
  check_signal_values(file.get(), "/signals/a/q", 1, 2, kFlushedRows);
  H5Id scenario = open_dataset(file.get(), "/scenario");
  CHECK(read_string(scenario.get(), false) == kScenario);
  H5Id meta(H5Gopen2(file.get(), "/meta", H5P_DEFAULT), H5Gclose);
  CHECK(string_attribute(meta.get(), "status") == "running");
  H5Id t = open_dataset(file.get(), "/time/t");
  H5Id x = open_dataset(file.get(), "/signals/a/x");
  CHECK(H5DSis_attached(x.get(), t.get(), 0) > 0);

  // Plain (non-SWMR) readers such as h5dump need the writer marks cleared first: `h5clear -s`.
  if (std::system("h5clear --version >/dev/null 2>&1") == 0) {
    const std::string copy = dir.file("killed_cleared.h5");
    fs::copy_file(path, copy);
    REQUIRE(std::system(("h5clear -s '" + copy + "' >/dev/null 2>&1").c_str()) == 0);
    H5Id cleared = open_file(copy);
    check_signal_values(cleared.get(), "/signals/a/q", 1, 2, kFlushedRows);
  } else {
    piezosim::testing::skip("h5clear not available: plain-open check not run");
  }
}

TEST_CASE("Hdf5Log: rows around unaligned flushes read back exactly") {
  // Whole chunks go to the file directly (H5Dwrite_chunk), the rest through the chunk cache.
  // Flushes at rows that are not chunk boundaries mix the two paths within one dataset and one
  // chunk; a width-40 signal has chunks of half kChunkRows, so one write holds two of them.
  TempDir dir;
  const std::string path = dir.file("unaligned.h5");
  constexpr std::size_t kRows = 4 * Hdf5Log::kChunkRows + 777;
  {
    Hdf5Log log(path, kScenario);
    const int axis = log.add_time_axis("t");
    log.add_signal({"a", "x", "A", "m", 1, 0.0, axis});
    log.add_signal({"a", "wide", "A", "", 40, 0.0, axis});
    log.begin();
    std::size_t done = 0;
    // The first write is aligned (two wide chunks in one call); the flushes then misalign it.
    for (const std::size_t until : {Hdf5Log::kChunkRows + 1000, Hdf5Log::kChunkRows + 1001,
                                    3 * Hdf5Log::kChunkRows + 5, kRows}) {
      append_instants(log, axis, {{0, 1}, {1, 40}}, done, until - done);
      done = until;
      log.flush();
    }
    log.close({}, {});
  }
  H5Id file = open_file(path);
  check_time_values(file.get(), "/time/t", 0, kRows);
  check_signal_values(file.get(), "/signals/a/x", 0, 1, kRows);
  check_signal_values(file.get(), "/signals/a/wide", 1, 40, kRows);
  H5Id wide = open_dataset(file.get(), "/signals/a/wide");
  H5Id dcpl(H5Dget_create_plist(wide.get()), H5Pclose);
  hsize_t chunk[2] = {};
  REQUIRE(H5Pget_chunk(dcpl.get(), 2, chunk) == 2);
  CHECK(chunk[0] == Hdf5Log::kChunkRows / 2);
}

TEST_CASE("Hdf5Log: append_axis_row writes what append_time and append_row write") {
  // Two axes whose signals are declared interleaved (axis order ≠ declaration order), widths 1
  // and 3, across chunk boundaries: the rows land in the right datasets, and axis_signals()
  // gives each axis' signals in the order the rows are read.
  TempDir dir;
  const std::string path = dir.file("axis_rows.h5");
  constexpr std::size_t kRows = 2 * Hdf5Log::kChunkRows + 321;
  {
    Hdf5Log log(path, kScenario);
    const int fast = log.add_time_axis("fast");
    const int slow = log.add_time_axis("slow");
    log.add_signal({"a", "x", "A", "m", 1, 0.0, fast});    // 0
    log.add_signal({"b", "y", "B", "", 1, 1e-3, slow});    // 1
    log.add_signal({"a", "v", "A", "m/s", 3, 0.0, fast});  // 2
    CHECK(log.axis_signals(fast) == std::vector<int>{0, 2});
    CHECK(log.axis_signals(slow) == std::vector<int>{1});
    log.begin();
    double x = 0, v[3] = {}, y = 0;
    const double* fast_rows[] = {&x, v};
    const double* slow_rows[] = {&y};
    for (std::size_t r = 0; r < kRows; ++r) {
      x = signal_value(0, r, 0);
      for (int c = 0; c < 3; ++c) v[c] = signal_value(2, r, c);
      log.append_axis_row(fast, time_value(fast, r), fast_rows);
      if (r % 2 == 0) {
        y = signal_value(1, r / 2, 0);
        log.append_axis_row(slow, time_value(slow, r / 2), slow_rows);
      }
      log.flush_if_full();
    }
    log.close({}, {});
  }
  H5Id file = open_file(path);
  check_time_values(file.get(), "/time/fast", 0, kRows);
  check_time_values(file.get(), "/time/slow", 1, (kRows + 1) / 2);
  check_signal_values(file.get(), "/signals/a/x", 0, 1, kRows);
  check_signal_values(file.get(), "/signals/a/v", 2, 3, kRows);
  check_signal_values(file.get(), "/signals/b/y", 1, 1, (kRows + 1) / 2);
}

TEST_CASE("Hdf5Log: an unwritable path throws Error naming the path") {
  TempDir dir;
  const std::string path = dir.file("no_such_dir/run.h5");
  try {
    Hdf5Log log(path, "x");
    FAIL("no exception");
  } catch (const piezosim::Error& e) {
    const std::string what = e.what();
    CHECK_MESSAGE(what.find(path) != std::string::npos, what);
    CHECK_MESSAGE(what.find("cannot create file") != std::string::npos, what);
    // The innermost HDF5 message carries the OS reason.
    CHECK_MESSAGE(what.find("No such file or directory") != std::string::npos, what);
  }
}

TEST_CASE("Hdf5Log: misuse is reported as Error") {
  TempDir dir;
  Hdf5Log log(dir.file("misuse.h5"), "x");
  const int axis = log.add_time_axis("t");
  CHECK_THROWS_AS(log.add_time_axis("t"), piezosim::Error);
  CHECK_THROWS_AS(log.add_time_axis("a/b"), piezosim::Error);
  CHECK_THROWS_AS(log.add_signal({"b", "p", "T", "", 1, 0, 7}), piezosim::Error);
  CHECK_THROWS_AS(log.add_signal({"b", "p", "T", "", 0, 0, axis}), piezosim::Error);
  CHECK_THROWS_AS(log.add_signal({"", "p", "T", "", 1, 0, axis}), piezosim::Error);
  const int s = log.add_signal({"b", "p", "T", "", 2, 0, axis});
  CHECK_THROWS_AS(log.add_signal({"b", "p", "T", "", 1, 0, axis}), piezosim::Error);
  CHECK_THROWS_AS(log.flush(), piezosim::Error);  // before begin()
  log.begin();
  CHECK_THROWS_AS(log.begin(), piezosim::Error);
  CHECK_THROWS_AS(log.add_time_axis("u"), piezosim::Error);
  // A time value without its signal row: flushing would misalign data and time.
  log.append_time(axis, 0.0);
  CHECK_THROWS_WITH_AS(log.flush(), doctest::Contains("/signals/b/p"), piezosim::Error);
  const double row[2] = {1, 2};
  log.append_row(s, row);
  CHECK_NOTHROW(log.flush());
  CHECK_THROWS_AS(log.close({}, {{"m", "e", 1, "J"}, {"m", "e", 2, "J"}}),  // duplicate metric
                  piezosim::Error);
}

TEST_CASE("Hdf5Log: a block that asks for a figure gets attribute plot on its group") {
  TempDir dir;
  const std::string path = dir.file("plot.h5");
  {
    Hdf5Log log(path, kScenario);
    const int axis = log.add_time_axis("log");
    log.add_signal({"loop", "y", "testing.plotted", "m", 1, 0.0, axis});
    log.add_signal({"loop", "u", "testing.plotted", "V", 1, 0.0, axis});
    log.add_signal({"beam", "tip", "CantileverBeam", "m", 1, 0.0, axis});  // no plot kind
    log.add_plotted_block("loop", "hysteresis");
    log.add_plotted_block("err", "tracking");  // nothing of it logged: a group for the figure
    log.begin();
    log.close({}, {});
  }
  H5Id file = open_file(path);
  H5Id loop(H5Gopen2(file.get(), "/signals/loop", H5P_DEFAULT), H5Gclose);
  REQUIRE(loop.valid());
  CHECK(string_attribute(loop.get(), "plot") == "hysteresis");
  H5Id beam(H5Gopen2(file.get(), "/signals/beam", H5P_DEFAULT), H5Gclose);
  REQUIRE(beam.valid());
  CHECK(H5Aexists(beam.get(), "plot") == 0);  // no kind: no attribute
  H5Id err(H5Gopen2(file.get(), "/signals/err", H5P_DEFAULT), H5Gclose);
  REQUIRE(err.valid());
  CHECK(string_attribute(err.get(), "plot") == "tracking");
}

TEST_CASE("Hdf5Log: the same data gives the same file bytes") {
  TempDir dir;
  const std::string first = dir.file("a.h5");
  const std::string second = dir.file("b.h5");
  write_standard_file(first);
  // Object times have a resolution of one second: make sure a second passes in between.
  ::sleep(1);
  write_standard_file(second);
  const auto a = file_bytes(first);
  const auto b = file_bytes(second);
  REQUIRE(!a.empty());
  CHECK(a.size() == b.size());
  CHECK(a == b);
}

TEST_CASE("Hdf5Log: h5py sees the time axis as dims[0][0] (skipped without h5py)") {
  // The python3 first on PATH may be a virtualenv / pyenv one without h5py, while Debian's
  // python3-h5py lives with /usr/bin/python3: take the first that imports h5py.
  std::string python;
  for (const char* candidate : {"python3", "/usr/bin/python3"}) {
    const std::string probe = std::string(candidate) + " -c 'import h5py' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) {
      python = candidate;
      break;
    }
  }
  if (python.empty()) {
    piezosim::testing::skip("python3 with h5py not available");
    return;
  }
  TempDir dir;
  const std::string path = dir.file("py.h5");
  write_standard_file(path);
  const std::string script =
      "import h5py, numpy\n"
      "f = h5py.File('" +
      path +
      "', 'r')\n"
      "ds = f['signals/beam/modal_state']\n"
      "t = ds.dims[0][0]\n"
      "assert t.name == '/time/fast', t.name\n"
      "assert ds.dims[0].label == 'time' and ds.dims[1].label == 'component'\n"
      "assert ds.shape == (t.shape[0], 2)\n"
      "assert t.attrs['units'] == 's'\n"
      "assert ds.attrs['block_type'] == 'CantileverBeam'\n"
      "assert f['meta'].attrs['status'] == 'ok'\n"
      "assert f['scenario'][()].decode('utf-8').startswith('# piezo')\n"
      "print(t.shape[0], float(t[-1]))\n";
  const std::string command = python + " -c \"$PZ_PY\" 2>&1";
  ::setenv("PZ_PY", script.c_str(), 1);
  FILE* pipe = ::popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::string output;
  std::array<char, 256> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = ::pclose(pipe);
  ::unsetenv("PZ_PY");
  CHECK_MESSAGE(status == 0, output);
  CHECK(output.rfind(std::to_string(kFastRows) + " ", 0) == 0);
}

TEST_CASE("Hdf5Log: gzip compression stores the same values in fewer bytes, filters recorded") {
  TempDir dir;
  // A smooth signal, as a logged position is, over 2.5 chunks, with an explicit flush that
  // leaves the chunks unaligned (both write paths of append_rows).
  const std::size_t rows = 2 * Hdf5Log::kChunkRows + Hdf5Log::kChunkRows / 2;
  std::vector<double> y(rows);
  for (std::size_t k = 0; k < rows; ++k) y[k] = 1e-5 * std::sin(2e-3 * static_cast<double>(k));
  const auto write = [&](const std::string& path, int level) {
    Hdf5Log log(path, "");
    log.set_compression(level);
    const int axis = log.add_time_axis("t");
    log.add_signal({"stage", "y", "plant.second_order", "m", 1, 0.0, axis});
    log.begin();
    CHECK_THROWS_AS(log.set_compression(1), piezosim::Error);  // only before begin()
    for (std::size_t k = 0; k < rows; ++k) {
      log.append_time(axis, 1e-4 * static_cast<double>(k));
      log.append_row(0, &y[k]);
      if (k == 1000) log.flush();
      log.flush_if_full();
    }
    log.close({}, {});
  };
  write(dir.file("plain.h5"), 0);
  write(dir.file("gzip.h5"), 6);
  H5Id plain = open_file(dir.file("plain.h5"));
  H5Id gzip = open_file(dir.file("gzip.h5"));
  H5Id yp = open_dataset(plain.get(), "/signals/stage/y");
  H5Id yg = open_dataset(gzip.get(), "/signals/stage/y");
  const std::vector<double> back = read_doubles(yg.get());
  REQUIRE(back.size() == rows);
  CHECK(back == y);
  CHECK(read_doubles(yp.get()) == y);
  H5Id tg = open_dataset(gzip.get(), "/time/t");
  CHECK(read_doubles(tg.get()).size() == rows);
  // The filters are in the dataset's creation properties: shuffle, then deflate at level 6.
  H5Id dcpl(H5Dget_create_plist(yg.get()), H5Pclose);
  REQUIRE(H5Pget_nfilters(dcpl.get()) == 2);
  unsigned flags = 0;
  std::size_t nvalues = 1;
  unsigned level = 0;
  unsigned config = 0;
  CHECK(H5Pget_filter2(dcpl.get(), 0, &flags, &nvalues, &level, 0, nullptr, &config) ==
        H5Z_FILTER_SHUFFLE);
  nvalues = 1;
  CHECK(H5Pget_filter2(dcpl.get(), 1, &flags, &nvalues, &level, 0, nullptr, &config) ==
        H5Z_FILTER_DEFLATE);
  CHECK(level == 6);
  H5Id plain_dcpl(H5Dget_create_plist(yp.get()), H5Pclose);
  CHECK(H5Pget_nfilters(plain_dcpl.get()) == 0);
  // And it is smaller on disk.
  CHECK(H5Dget_storage_size(yg.get()) < H5Dget_storage_size(yp.get()) * 0.9);
}

TEST_CASE("Hdf5Log: a gzip level outside 0..9 is refused") {
  TempDir dir;
  Hdf5Log log(dir.file("bad.h5"), "");
  CHECK_THROWS_AS(log.set_compression(10), piezosim::Error);
  CHECK_THROWS_AS(log.set_compression(-1), piezosim::Error);
}
