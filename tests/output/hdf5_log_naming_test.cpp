// Hdf5Log::Naming::kAtFirstRow (piezosim run, issue #15): the file is written as
// <path>.partial and takes its name at the first row or at close(), so that a run that fails
// before its first row leaves an existing file of that name untouched.
#include <doctest/doctest.h>

#include <filesystem>

#include "output/hdf5_log.hpp"
#include "support/cli.hpp"
#include "support/h5_read.hpp"

using piezosim::Hdf5Log;
using piezosim::MetaValue;
using piezosim::testing::read_dataset;
using piezosim::testing::read_text;
using piezosim::testing::TempDir;
namespace fs = std::filesystem;

namespace {

const std::string kOld = "the results of an earlier run\n";

/// A log of one scalar signal on axis "t", begun.
struct BegunLog {
  explicit BegunLog(const std::string& path) : log(path, "scenario", Hdf5Log::Naming::kAtFirstRow) {
    axis = log.add_time_axis("t");
    signal = log.add_signal({"a", "x", "A", "m", 1, 0.0, axis});
    log.begin();
  }
  void row(double t, double x) {
    log.append_time(axis, t);
    log.append_row(signal, &x);
    log.flush_if_full();
  }
  Hdf5Log log;
  int axis = 0;
  int signal = 0;
};

}  // namespace

TEST_CASE("Hdf5Log naming: the file takes its name at the first row, replacing the old one") {
  TempDir dir;
  const std::string path = dir.write("run.h5", kOld);
  {
    BegunLog l(path);
    l.log.flush_if_full();  // an instant without rows: still the temporary
    CHECK(read_text(path) == kOld);
    CHECK(fs::exists(path + ".partial"));
    CHECK(l.log.file_path() == path + ".partial");
    l.row(0.0, 1.5);
    CHECK_FALSE(fs::exists(path + ".partial"));
    CHECK(l.log.file_path() == path);
    CHECK(read_text(path) != kOld);
    l.row(0.1, 2.5);
    l.log.close({}, {});
  }
  const auto x = read_dataset(path, "/signals/a/x");
  REQUIRE(x.ok);
  REQUIRE(x.rows == 2);
  CHECK(x.data[0] == 1.5);
  CHECK(x.data[1] == 2.5);
}

TEST_CASE("Hdf5Log naming: discard() or the destructor before the first row leave the old file") {
  for (const bool use_destructor : {false, true}) {
    CAPTURE(use_destructor);
    TempDir dir;
    const std::string path = dir.write("run.h5", kOld);
    {
      BegunLog l(path);
      if (!use_destructor) l.log.discard();
    }
    CHECK(read_text(path) == kOld);
    CHECK_FALSE(fs::exists(path + ".partial"));
  }
}

TEST_CASE("Hdf5Log naming: close() without a row still names the file (a metrics-only run)") {
  TempDir dir;
  const std::string path = dir.write("run.h5", kOld);
  {
    BegunLog l(path);
    l.log.close({{"status", MetaValue::of(std::string("completed"))}}, {});
  }
  CHECK_FALSE(fs::exists(path + ".partial"));
  const auto x = read_dataset(path, "/signals/a/x");
  REQUIRE(x.ok);
  CHECK(x.rows == 0);
}

TEST_CASE("Hdf5Log naming: a row appended before an exception is kept by the destructor") {
  TempDir dir;
  const std::string path = dir.write("run.h5", kOld);
  {
    Hdf5Log log(path, "scenario", Hdf5Log::Naming::kAtFirstRow);
    const int axis = log.add_time_axis("t");
    const int signal = log.add_signal({"a", "x", "A", "m", 1, 0.0, axis});
    log.begin();
    const double x = 4.0;
    log.append_time(axis, 0.0);
    log.append_row(signal, &x);
    // no flush_if_full(): the instant "threw" after its row
  }
  CHECK_FALSE(fs::exists(path + ".partial"));
  const auto x = read_dataset(path, "/signals/a/x");
  REQUIRE(x.ok);
  REQUIRE(x.rows == 1);
  CHECK(x.data[0] == 4.0);
}
