// Diagram reuse in sweeps (RunWorker keeps its built diagram and re-creates only the blocks a
// run changes): the runs are the runs of full rebuilds bit for bit, no run sees the state of the
// one before, an invalid value is reported as before and does not disturb the next runs, and
// anything structural falls back to a full parse and build.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/sweep/run_worker.hpp"
#include "framework/sweep/sweep.hpp"
#include "output/sweep_file.hpp"
#include "support/cli.hpp"
#include "support/compare.hpp"
#include "support/h5_read.hpp"

namespace {

using namespace piezosim;
using namespace piezosim::testing;

/// scenarios/quickstart.toml over 0.02 s, with ADC noise (a generator that must be reseeded
/// every run) and `sweep` appended.
std::string scenario(const std::string& sweep) {
  std::string text = read_text(source_path("scenarios/quickstart.toml"));
  text = replace(text, "t_end = 0.2 ", "t_end = 0.02");
  text = replace(text, "t_from = 0.1 ", "t_from = 0.01");
  text = replace(text, "bits = 16\n", "bits = 16\nnoise_rms = 5e-8\nseed = 11\n");
  return text + "\n" + sweep;
}

/// Two records of the same run: the same outcome, metrics and statistics, bit for bit.
void check_same_run(const RunRecord& a, const RunRecord& b) {
  CAPTURE(a.index);
  CHECK(a.index == b.index);
  CHECK(a.status == b.status);
  CHECK(a.message == b.message);
  CHECK(a.steps == b.steps);
  CHECK(same_bits(a.t_reached, b.t_reached));
  REQUIRE(a.metrics.size() == b.metrics.size());
  for (std::size_t k = 0; k < a.metrics.size(); ++k) {
    CAPTURE(a.metrics[k].name);
    CHECK(a.metrics[k].block == b.metrics[k].block);
    CHECK(a.metrics[k].name == b.metrics[k].name);
    CHECK(same_bits(a.metrics[k].value, b.metrics[k].value));
  }
}

double metric(const RunRecord& r, const std::string& name) {
  for (const auto& m : r.metrics) {
    if (m.name == name) return m.value;
  }
  FAIL("no metric " << name);
  return 0.0;
}

/// Run `index` of `plan` parsed and built from scratch.
RunRecord rebuilt(const SweepPlan& plan, std::size_t index) {
  RunWorker w(plan, false);
  return w.run_one(index, "");
}

/// What `piezosim run --set` of run `index`'s values reports: parse_scenario's or build's
/// message, "" when the run is valid.
std::string single_run_error(const SweepPlan& plan, std::size_t index) {
  try {
    const Scenario sc = parse_scenario(plan.text, plan.path, plan.run_overrides(index));
    auto diagram = Diagram::build(sc);
    Simulator sim(*diagram, sc);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return {};
}

const char* kDatasets[] = {"/signals/stage/y", "/signals/ref/y",         "/signals/pid/u",
                           "/time/log",        "/metrics/err/rms_error", "/metrics/err/samples"};

}  // namespace

TEST_CASE("sweep reuse: the kept diagram gives the runs of full rebuilds, files bit for bit") {
  const SweepPlan plan =
      plan_sweep(scenario("[sweep]\n\"pid.kp\" = { linspace = [1e5, 3e5, 3] }\n"
                          "\"adc.noise_rms\" = [0.0, 2e-8]\n\"stage.zeta\" = [0.3, 0.25]\n"),
                 "reuse.toml");
  TempDir dir;
  SweepOptions opt;
  SweepFile files;  // the HDF5 files (output/sweep_file.hpp)
  opt.threads = 1;  // one worker: every run after the first reuses its diagram
  opt.output = dir.file("kept.h5");
  const SweepOutcome kept = run_sweep(plan, opt, files);
  opt.reuse_diagrams = false;
  opt.output = dir.file("built.h5");
  const SweepOutcome built = run_sweep(plan, opt, files);
  REQUIRE(kept.runs.size() == 12);
  CHECK(kept.exit_status == 0);
  CHECK(kept.built_runs == 1);
  CHECK(kept.reused_runs == 11);
  CHECK(built.built_runs == 12);
  CHECK(built.reused_runs == 0);
  for (std::size_t i = 0; i < kept.runs.size(); ++i) {
    CAPTURE(i);
    check_same_run(kept.runs[i], built.runs[i]);
    CHECK(kept.runs[i].status == RunStatus::kCompleted);
    const std::string a = dir.file("kept.runs/" + std::to_string(i) + ".h5");
    const std::string b = dir.file("built.runs/" + std::to_string(i) + ".h5");
    for (const char* path : kDatasets) {
      CAPTURE(path);
      const auto da = read_dataset(a, path);
      const auto db = read_dataset(b, path);
      REQUIRE(da.ok);
      REQUIRE(db.ok);
      CHECK(da.rows == db.rows);
      CHECK(same_bits(da.data, db.data));
    }
    // The run file's scenario text and overrides: those a single run with these --set has.
    const std::string text = read_string_dataset(a, "/scenario");
    CHECK(text == read_string_dataset(b, "/scenario"));
    CHECK(text == parse_scenario(plan.text, plan.path, plan.run_overrides(i)).text_as_run);
    CHECK(read_string_attribute(a, "/meta", "overrides") ==
          read_string_attribute(b, "/meta", "overrides"));
  }
  // The runs differ from one another (the swept values reach the re-created blocks).
  CHECK_FALSE(same_bits(metric(kept.runs[0], "rms_error"), metric(kept.runs[11], "rms_error")));
}

TEST_CASE("sweep reuse: no run sees the state of the run before it, in any order") {
  const SweepPlan plan = plan_sweep(
      scenario("[sweep]\n\"pid.kp\" = [1e5, 3e5, 2e5]\n\"pid.ki\" = [1e8, 9e8]\n"), "order.toml");
  const std::size_t n = plan.size();
  REQUIRE(n == 6);
  // Forward and backward on one worker each; the blocks not swept (ADC with its noise, stage,
  // metric) are the same objects from run to run.
  RunWorker forward(plan), backward(plan);
  std::vector<RunRecord> f(n), b(n);
  for (std::size_t i = 0; i < n; ++i) f[i] = forward.run_one(i, "");
  for (std::size_t i = n; i-- > 0;) b[i] = backward.run_one(i, "");
  CHECK(forward.reused_runs() == n - 1);
  CHECK(backward.reused_runs() == n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    CAPTURE(i);
    REQUIRE(f[i].status == RunStatus::kCompleted);
    const RunRecord fresh = rebuilt(plan, i);
    check_same_run(f[i], fresh);
    check_same_run(b[i], fresh);
  }
  // One run repeated after every other on the same worker: always the same numbers.
  RunWorker again(plan);
  const RunRecord first = again.run_one(2, "");
  for (std::size_t i = 0; i < n; ++i) again.run_one(i, "");
  check_same_run(again.run_one(2, ""), first);
}

TEST_CASE("sweep reuse: an invalid value is reported as by a single run, the next runs are fine") {
  // err.t_to is written in the file; a swept t_from beyond it makes the block's own check
  // fail, naming t_to at its line; a negative zeta breaks a range, named at the override.
  std::string text = scenario(
      "[sweep]\nmode = \"zip\"\n\"stage.zeta\" = [0.3, -1.0, 0.5, 0.4, 0.35]\n"
      "\"err.t_from\" = [0.01, 0.01, 0.018, 0.01, 0.005]\n");
  text = replace(text, "t_from = 0.01", "t_from = 0.01\nt_to = 0.015");
  const std::string before = text.substr(0, text.find("t_to = 0.015"));
  const int line = 1 + static_cast<int>(std::count(before.begin(), before.end(), '\n'));
  const SweepPlan plan = plan_sweep(text, "invalid.toml");
  RunWorker w(plan);
  std::vector<RunRecord> runs;
  for (std::size_t i = 0; i < plan.size(); ++i) runs.push_back(w.run_one(i, ""));

  CHECK(runs[1].status == RunStatus::kInvalid);
  CHECK(runs[1].message == single_run_error(plan, 1));
  CHECK(runs[1].message.find("--set stage.zeta=-1.0") != std::string::npos);
  CHECK(runs[1].message.find("zeta") != std::string::npos);
  CHECK(runs[2].status == RunStatus::kInvalid);
  CHECK(runs[2].message == single_run_error(plan, 2));
  CHECK(runs[2].message.find("invalid.toml:" + std::to_string(line) + ":") != std::string::npos);
  CHECK(runs[2].message.find("t_to") != std::string::npos);
  CHECK(runs[2].metrics.empty());
  for (const std::size_t i : {0u, 3u, 4u}) {
    CAPTURE(i);
    CHECK(runs[i].status == RunStatus::kCompleted);
    CHECK(single_run_error(plan, i).empty());
    check_same_run(runs[i], rebuilt(plan, i));
  }
  // After the invalid runs the worker builds afresh once and then reuses again.
  CHECK(w.reused_runs() >= 1);
}

TEST_CASE("sweep reuse: structural overrides and changed block layouts fall back to a build") {
  SUBCASE("simulation.t_end: every run parsed and built") {
    const SweepPlan plan = plan_sweep(
        scenario("[sweep]\n\"simulation.t_end\" = [0.01, 0.02]\n\"pid.kp\" = [1e5, 2e5]\n"),
        "t_end.toml");
    RunWorker w(plan);
    for (std::size_t i = 0; i < plan.size(); ++i) {
      CAPTURE(i);
      const RunRecord r = w.run_one(i, "");
      CHECK(r.status == RunStatus::kCompleted);
      CHECK(r.t_reached == (i < 2 ? 0.01 : 0.02));
      check_same_run(r, rebuilt(plan, i));
    }
    CHECK(w.reused_runs() == 0);
    CHECK(w.built_runs() == plan.size());
  }
  SUBCASE("solver.rtol: every run parsed and built") {
    const SweepPlan plan =
        plan_sweep(scenario("[sweep]\n\"solver.rtol\" = [1e-6, 1e-9]\n"), "rtol.toml");
    RunWorker w(plan);
    for (std::size_t i = 0; i < plan.size(); ++i)
      check_same_run(w.run_one(i, ""), rebuilt(plan, i));
    CHECK(w.reused_runs() == 0);
  }
  SUBCASE("a new sample time: that run is built, and kept for the next") {
    // err's period decides its rate, its rate group and log axis: not a parameter swap.
    const SweepPlan plan =
        plan_sweep(scenario("[sweep]\n\"err.period\" = [5e-5, 1e-4, 1e-4, 5e-5]\n"), "period.toml");
    RunWorker w(plan);
    std::vector<double> samples;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      CAPTURE(i);
      const RunRecord r = w.run_one(i, "");
      REQUIRE(r.status == RunStatus::kCompleted);
      check_same_run(r, rebuilt(plan, i));
      samples.push_back(metric(r, "samples"));
    }
    CHECK(w.built_runs() == 3);   // runs 0, 1 and 3
    CHECK(w.reused_runs() == 1);  // run 2: the period of run 1
    CHECK(samples[1] < samples[0]);
    CHECK(samples[3] == samples[0]);
  }
}
