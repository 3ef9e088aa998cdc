#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "framework/sweep/sweep.hpp"
#include "output/hdf5_log.hpp"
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
  h.advance(2.0);  // after the table (periodic events keep coming: harmless)
  CHECK(h.output("y") == std::vector<double>{4.0, 40.0});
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
