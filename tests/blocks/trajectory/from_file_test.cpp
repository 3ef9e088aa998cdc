#include <doctest/doctest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "framework/sweep/sweep.hpp"
#include "output/hdf5_log.hpp"
#include "support/allocation_counter.hpp"
#include "support/block_harness.hpp"
#include "support/run_scenario.hpp"

namespace {
using piezosim::Rational;
using piezosim::testing::BlockHarness;
using piezosim::testing::parameter_error;
namespace fs = std::filesystem;

// Writes `text` to a fresh file in the temporary directory and returns its path.
std::string write_file(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "piezosim_from_file_test";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}
}  // namespace

TEST_CASE("trajectory.from_file: linear interpolation, slope, end values held") {
  const std::string path = write_file("linear.csv",
                                      "# a comment\n"
                                      "t, y\n"
                                      "0.0, 1.0\n"
                                      "0.5, 2.0\n"
                                      "\n"
                                      "1.5, 0.0\r\n");
  BlockHarness h("trajectory.from_file", {{"file", path}});
  // Non-uniform times: one event per sample time.
  REQUIRE(h.block().time_events().size() == 3);
  CHECK(h.block().time_events()[1].first == Rational{1, 2});
  CHECK(h.block().time_events()[2].first == Rational{3, 2});

  h.advance(0.0);
  CHECK(h.out("y") == 1.0);
  CHECK(h.out("dy") == 2.0);
  h.advance(0.25);
  CHECK(h.out("y") == doctest::Approx(1.5).epsilon(1e-15));
  h.eval(0.5);  // last stage before the kink: the first segment's slope
  CHECK(h.out("dy") == 2.0);
  h.advance(0.5);
  CHECK(h.out("y") == doctest::Approx(2.0).epsilon(1e-15));
  CHECK(h.out("dy") == -2.0);
  h.advance(1.0);
  CHECK(h.out("y") == doctest::Approx(1.0).epsilon(1e-15));
  h.advance(1.5);
  CHECK(h.out("y") == 0.0);
  CHECK(h.out("dy") == 0.0);
  h.advance(7.0);
  CHECK(h.out("y") == 0.0);
  CHECK(h.out("ddy") == 0.0);
}

TEST_CASE("trajectory.from_file: hold, several value columns, a uniform table's periodic event") {
  const std::string path = write_file("hold.csv",
                                      "time,x,z\n"
                                      "0.1,1,10\n"
                                      "0.2,2,20\n"
                                      "0.3,3,30\n"
                                      "0.4,4,40\n");
  BlockHarness h("trajectory.from_file", {{"file", path}, {"interpolation", std::string("hold")}});
  REQUIRE(h.block().time_events().size() == 1);
  CHECK(h.block().time_events()[0].first == Rational{1, 10});
  CHECK(h.block().time_events()[0].period == Rational{1, 10});
  CHECK(h.block().time_events()[0].count == 4);  // the table's rows: it ends with them
  CHECK(h.output("y").size() == 2);

  h.advance(0.0);  // before the table: its first row
  CHECK(h.output("y") == std::vector<double>{1.0, 10.0});
  h.advance(0.15);
  CHECK(h.output("y") == std::vector<double>{1.0, 10.0});
  h.eval(0.2);  // last stage before the jump
  CHECK(h.output("y") == std::vector<double>{1.0, 10.0});
  h.advance(0.2);
  CHECK(h.output("y") == std::vector<double>{2.0, 20.0});
  CHECK(h.output("dy") == std::vector<double>{0.0, 0.0});
  h.advance(0.39);
  CHECK(h.output("y") == std::vector<double>{3.0, 30.0});
  h.advance(2.0);  // after the table: its periodic event ended with the fourth row
  CHECK(h.output("y") == std::vector<double>{4.0, 40.0});
  CHECK(h.time_events_fired() == 4);
}

TEST_CASE("trajectory.from_file: malformed files are ParameterErrors naming the file and line") {
  const auto message = [](const std::string& name, const std::string& text) {
    const auto e = parameter_error("trajectory.from_file", {{"file", write_file(name, text)}});
    CHECK(e.parameter() == "file");
    return e.message();
  };
  std::string m = message("ragged.csv", "t,y\n0,1\n1,2,3\n");
  CHECK(m.find("ragged.csv:3") != std::string::npos);
  m = message("text.csv", "t,y\n0,1\n1,abc\n");
  CHECK(m.find("text.csv:3") != std::string::npos);
  CHECK(m.find("abc") != std::string::npos);
  m = message("order.csv", "t,y\n0,1\n1,2\n1,3\n");
  CHECK(m.find("order.csv:4") != std::string::npos);
  m = message("noheader.csv", "0,1\n1,2\n");
  CHECK(m.find("noheader.csv:1") != std::string::npos);
  m = message("empty.csv", "t,y\n");
  CHECK(m.find("no data") != std::string::npos);

  auto e = parameter_error("trajectory.from_file", {{"file", std::string("/nonexistent/ref.csv")}});
  CHECK(e.parameter() == "file");
  CHECK(e.message().find("/nonexistent/ref.csv") != std::string::npos);
  e = parameter_error("trajectory.from_file", {{"file", std::string("data.h5")}});
  CHECK(e.parameter() == "file");
  CHECK(e.message().find("no `dataset` is named") != std::string::npos);
  e = parameter_error("trajectory.from_file", {{"file", write_file("ok.csv", "t,y\n0,1\n")},
                                               {"time_dataset", std::string("/time/t")}});
  CHECK(e.parameter() == "time_dataset");
  e = parameter_error("trajectory.from_file", {{"file", write_file("ok.csv", "t,y\n0,1\n")},
                                               {"interpolation", std::string("cubic")}});
  CHECK(e.parameter() == "interpolation");
}

TEST_CASE("trajectory.from_file: a relative path is read from the scenario's folder") {
  // The scenario and its table side by side in a folder that is not the current directory;
  // --set gives a path from the current directory instead.
  const fs::path folder = fs::temp_directory_path() / "piezosim_from_file_test" / "scenario_dir";
  fs::create_directories(folder);
  std::ofstream(folder / "table.csv") << "t,u\n0,1\n1,3\n";
  const std::string text = R"(
[simulation]
t_end = 0.5
[[block]]
name = "src"
type = "trajectory.from_file"
file = "table.csv"
[log]
period = 0.5
)";
  const std::string scenario_path = (folder / "s.toml").string();
  const piezosim::Scenario sc = piezosim::parse_scenario(text, scenario_path);
  auto d = piezosim::Diagram::build(sc);
  piezosim::Simulator sim(*d, sc);
  REQUIRE(sim.run(nullptr).status == piezosim::RunResult::Status::kCompleted);
  CHECK(d->block(d->find("src")).outputs()[0].data[0] == doctest::Approx(2.0));  // at t = 0.5

  // With --set the path is the shell's: relative to the current directory, so this one is
  // not found, and the message says where relative paths are read from.
  try {
    const piezosim::Scenario bad =
        piezosim::parse_scenario(text, scenario_path, {"src.file=\"no_such_table.csv\""});
    piezosim::Diagram::build(bad);
    FAIL("expected an error");
  } catch (const piezosim::ScenarioError& e) {
    const std::string what = e.what();
    CAPTURE(what);
    CHECK(what.find("cannot open 'no_such_table.csv'") != std::string::npos);
    CHECK(what.find("scenario's folder") != std::string::npos);
  }
}

TEST_CASE("trajectory.from_file: a path swept in [sweep] is read from the scenario's folder") {
  // Values written in the scenario's [sweep] are the scenario's, like the block's own value;
  // only --set is the shell's. The folder is not the current directory.
  const fs::path folder = fs::temp_directory_path() / "piezosim_from_file_test" / "sweep_dir";
  fs::create_directories(folder);
  std::ofstream(folder / "one.csv") << "t,u\n0,1\n1,1\n";
  std::ofstream(folder / "three.csv") << "t,u\n0,3\n1,3\n";
  const std::string text = R"(
[simulation]
t_end = 0.5
[[block]]
name = "src"
type = "trajectory.from_file"
file = "one.csv"
[log]
period = 0.5
[sweep]
"src.file" = ["one.csv", "three.csv"]
)";
  const std::string scenario_path = (folder / "s.toml").string();
  const piezosim::SweepPlan plan = piezosim::plan_sweep(text, scenario_path);
  for (std::size_t i = 0; i < 2; ++i) {
    CAPTURE(i);
    const piezosim::Scenario sc =
        piezosim::parse_scenario(text, scenario_path, plan.run_overrides(i));
    auto d = piezosim::Diagram::build(sc);
    piezosim::Simulator sim(*d, sc);
    REQUIRE(sim.run(nullptr).status == piezosim::RunResult::Status::kCompleted);
    CHECK(d->block(d->find("src")).outputs()[0].data[0] == (i == 0 ? 1.0 : 3.0));
  }
  // The summary keeps the value as written.
  CHECK(plan.spec.values[1][0].display() == "three.csv");
}

namespace {
/// A run file as piezosim writes it: /signals/stage/y (width 2) on the time axis /time/t.
std::string write_run_file(const std::string& name, const std::vector<double>& times,
                           const std::vector<double>& rows) {
  const fs::path dir = fs::temp_directory_path() / "piezosim_from_file_test";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  piezosim::Hdf5Log log(path, "");
  const int axis = log.add_time_axis("t");
  log.add_signal({"stage", "y", "plant.state_space", "m", 2, 0.0, axis});
  log.begin();
  for (std::size_t k = 0; k < times.size(); ++k) {
    log.append_time(axis, times[k]);
    log.append_row(0, &rows[2 * k]);
  }
  log.close({}, {});
  return path;
}
}  // namespace

TEST_CASE("trajectory.from_file: an HDF5 signal of a run file, with its attached time axis") {
  const std::string path =
      write_run_file("run.h5", {0.0, 0.5, 1.5}, {1.0, 10.0, 2.0, 20.0, 0.0, 0.0});
  BlockHarness h("trajectory.from_file",
                 {{"file", path}, {"dataset", std::string("/signals/stage/y")}}, {});
  REQUIRE(h.output("y").size() == 2);
  REQUIRE(h.block().time_events().size() == 3);
  h.advance(0.0);
  CHECK(h.output("y") == std::vector<double>{1.0, 10.0});
  CHECK(h.output("dy") == std::vector<double>{2.0, 20.0});
  h.advance(0.25);
  CHECK(h.output("y")[0] == doctest::Approx(1.5).epsilon(1e-15));
  CHECK(h.output("y")[1] == doctest::Approx(15.0).epsilon(1e-15));
  h.advance(1.0);
  CHECK(h.output("y")[1] == doctest::Approx(10.0).epsilon(1e-15));
  CHECK(h.output("dy")[1] == -20.0);
  h.advance(2.0);
  CHECK(h.output("y") == std::vector<double>{0.0, 0.0});

  // An explicit time axis gives the same table.
  BlockHarness g("trajectory.from_file", {{"file", path},
                                          {"dataset", std::string("/signals/stage/y")},
                                          {"time_dataset", std::string("/time/t")}});
  g.advance(0.0);
  g.advance(0.25);
  CHECK(g.output("y")[0] == doctest::Approx(1.5).epsilon(1e-15));
  CHECK(g.output("y")[1] == doctest::Approx(15.0).epsilon(1e-15));
}

TEST_CASE("trajectory.from_file: HDF5 errors name the dataset and say how to fix it") {
  const std::string path = write_run_file("errors.h5", {0.0, 1.0}, {1.0, 2.0, NAN, 4.0});
  auto e = parameter_error("trajectory.from_file",
                           {{"file", path}, {"dataset", std::string("/signals/stage/z")}});
  CHECK(e.parameter() == "dataset");
  CHECK(e.message().find("/signals/stage/z") != std::string::npos);
  CHECK(e.message().find("no such dataset") != std::string::npos);
  // The time axis itself has no time axis attached.
  e = parameter_error("trajectory.from_file",
                      {{"file", path}, {"dataset", std::string("/time/t")}});
  CHECK(e.parameter() == "time_dataset");
  CHECK(e.message().find("no time axis") != std::string::npos);
  // A NaN row (a failed run's tail) is refused rather than driving the run with NaN.
  e = parameter_error("trajectory.from_file",
                      {{"file", path}, {"dataset", std::string("/signals/stage/y")}});
  CHECK(e.parameter() == "dataset");
  CHECK(e.message().find("row 1 is not finite") != std::string::npos);
  e = parameter_error("trajectory.from_file", {{"file", std::string("/nonexistent/run.h5")},
                                               {"dataset", std::string("/signals/stage/y")}});
  CHECK(e.message().find("no such file") != std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Input files that are wrong (issue 15): each a ParameterError at the file and the row.

namespace {
std::string csv_error(const std::string& name, const std::string& text) {
  const auto e = parameter_error("trajectory.from_file", {{"file", write_file(name, text)}});
  CHECK(e.parameter() == "file");
  return e.message();
}

/// A copy of `source` cut to `bytes` (a file whose writer died, a partial download).
std::string truncated_copy(const std::string& source, const std::string& name,
                           std::uintmax_t bytes) {
  const std::string path = (fs::path(source).parent_path() / name).string();
  fs::copy_file(source, path, fs::copy_options::overwrite_existing);
  fs::resize_file(path, bytes);
  return path;
}
}  // namespace

TEST_CASE("trajectory.from_file: truncated, repeated, NaN, text and empty CSV, at file and row") {
  // A row cut off after its comma (the file ends mid-row).
  std::string m = csv_error("cut.csv", "t,y\n0,1\n1,2\n2,");
  CHECK(m.find("cut.csv:4: column 2: '' is not a finite number") != std::string::npos);
  // A row cut off before its comma.
  m = csv_error("cut2.csv", "t,y\n0,1\n1");
  CHECK(m.find("cut2.csv:3: has 1 fields, the header has 2") != std::string::npos);
  // A repeated time and a time that goes back, each with the previous row's time.
  m = csv_error("repeat.csv", "t,y\n0,1\n0.5,2\n0.5,3\n");
  CHECK(m.find("repeat.csv:4: time 0.5 does not increase (it repeats the previous row's)") !=
        std::string::npos);
  m = csv_error("back.csv", "t,y\n0,1\n0.5,2\n0.25,3\n");
  CHECK(m.find("back.csv:4: time 0.25 does not increase (the previous row's is 0.5)") !=
        std::string::npos);
  // NaN, inf and text, in the time column and in a value column.
  CHECK(csv_error("nan.csv", "t,y\n0,1\n1,nan\n").find("nan.csv:3: column 2: 'nan'") !=
        std::string::npos);
  CHECK(csv_error("nant.csv", "t,y\n0,1\nNaN,2\n").find("nant.csv:3: column 1: 'NaN'") !=
        std::string::npos);
  CHECK(csv_error("inf.csv", "t,y\n0,1\n1,inf\n").find("inf.csv:3: column 2: 'inf'") !=
        std::string::npos);
  CHECK(csv_error("word.csv", "t,y\n0,1\nlater,2\n").find("word.csv:3: column 1: 'later'") !=
        std::string::npos);
  // An empty file, and one of blank lines and comments only.
  CHECK(csv_error("zero.csv", "").find("the file is empty") != std::string::npos);
  CHECK(csv_error("blank.csv", "\n# nothing\n\n").find("the file is empty") != std::string::npos);
  // Binary junk: the message quotes at most 40 characters of it, control bytes as '?'.
  m = csv_error("binary.csv", "t,y\n0," + std::string(10000, '\0') + "\n");
  CHECK(m.find("binary.csv:2: column 2: '????") != std::string::npos);
  CHECK(m.size() < 300);
  // A folder is not a table.
  const auto e = parameter_error("trajectory.from_file",
                                 {{"file", (fs::temp_directory_path() / "").string()}});
  CHECK(e.message().find("is not a regular file") != std::string::npos);
}

TEST_CASE("trajectory.from_file: a 2 GB CSV file is refused from its size, unread") {
  // A sparse file: 2 GiB long, no block of it on disk; reading it would take 2 GiB of memory.
  const std::string path = write_file("huge.csv", "t,y\n0,1\n");
  fs::resize_file(path, std::uintmax_t{2} << 30);
  piezosim::testing::AllocationCounter allocations;
  const auto e = parameter_error("trajectory.from_file", {{"file", path}});
  CHECK(allocations.count() < 1000);  // a few messages, not a read of the file
  CHECK(e.parameter() == "file");
  CHECK(e.message().find("huge.csv' is 2.0 GiB (2147483648 bytes)") != std::string::npos);
  CHECK(e.message().find("at most 1 GiB") != std::string::npos);
  fs::remove(path);
}

TEST_CASE("trajectory.from_file: truncated, corrupt and inconsistent HDF5 files, at the row") {
  const std::string good =
      write_run_file("whole.h5", {0.0, 0.5, 1.5}, {1.0, 10.0, 2.0, 20.0, 0.0, 0.0});
  const auto h5_error = [](const std::string& path) {
    return parameter_error("trajectory.from_file",
                           {{"file", path}, {"dataset", std::string("/signals/stage/y")}});
  };
  // Cut to half, and to its first 100 bytes (the superblock only): an error naming the file.
  const std::uintmax_t size = fs::file_size(good);
  for (const std::uintmax_t bytes : {size / 2, std::uintmax_t{100}, std::uintmax_t{0}}) {
    const std::string cut = truncated_copy(good, "cut.h5", bytes);
    const auto e = h5_error(cut);
    CAPTURE(bytes);
    CAPTURE(e.message());
    CHECK(e.parameter() == "dataset");
    CHECK(e.message().find("cut.h5") != std::string::npos);
  }
  // Not HDF5 at all (a CSV renamed).
  const auto e = h5_error(write_file("renamed.h5", "t,y\n0,1\n"));
  CHECK(e.message().find("renamed.h5") != std::string::npos);
  // Times that repeat, go back, or are NaN: the row and both times.
  auto t = h5_error(write_run_file("repeat.h5", {0.0, 0.5, 0.5}, {1, 1, 2, 2, 3, 3}));
  CHECK(t.parameter() == "time_dataset");
  CHECK(t.message().find("/time/t[2] = 0.5 does not increase strictly (row 1: 0.5)") !=
        std::string::npos);
  t = h5_error(write_run_file("back.h5", {0.0, 0.5, 0.25}, {1, 1, 2, 2, 3, 3}));
  CHECK(t.message().find("/time/t[2] = 0.25 does not increase strictly (row 1: 0.5)") !=
        std::string::npos);
  t = h5_error(write_run_file("nant.h5", {0.0, NAN, 1.0}, {1, 1, 2, 2, 3, 3}));
  CHECK(t.message().find("/time/t[1] = nan is not finite") != std::string::npos);
}

TEST_CASE("trajectory.from_file: an HDF5 dataset of 10^12 rows is refused from its dimensions") {
  // A chunked dataset declared 10^12 × 1 with nothing written: a small file whose read would
  // allocate 8 TB.
  const std::string path = write_file("huge.h5", "");
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t dims[1] = {1'000'000'000'000};
  const hsize_t chunk[1] = {1024};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(props, 1, chunk);
  const hid_t ds = H5Dcreate2(f, "/y", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, props, H5P_DEFAULT);
  const hid_t ts = H5Dcreate2(f, "/t", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, props, H5P_DEFAULT);
  H5Dclose(ts);
  H5Dclose(ds);
  H5Pclose(props);
  H5Sclose(space);
  H5Fclose(f);
  CHECK(fs::file_size(path) < 100'000);
  const auto e = parameter_error(
      "trajectory.from_file",
      {{"file", path}, {"dataset", std::string("/y")}, {"time_dataset", std::string("/t")}});
  CHECK(e.parameter() == "dataset");
  CHECK(e.message().find("'/y'") != std::string::npos);
  CHECK(e.message().find("has 1000000000000 × 1 values, more than the 134217728") !=
        std::string::npos);
}
