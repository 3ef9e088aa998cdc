// RunWorker::run_overrides, run_settings and plan_points (framework/sweep/): a point chosen by
// the caller runs on the kept diagram and gives, bit for bit, the run a fresh parse with the same
// --set gives; given as ParamValues (run_settings, what sweeps and tune pass), the same again.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "framework/sweep/plan.hpp"
#include "framework/sweep/run_worker.hpp"
#include "framework/sweep/spec.hpp"  // exact_number_text
#include "support/cli.hpp"
#include "support/compare.hpp"

namespace {

using namespace piezosim;
using namespace piezosim::testing;

TEST_CASE("run_overrides: caller-chosen values reuse the diagram and match a fresh run") {
  const std::string path = source_path("scenarios/quickstart.toml");
  const std::string text = read_text(path);
  const std::vector<std::string> sets = {"simulation.t_end=0.02", "err.t_from=0.01"};
  const SweepPlan plan = plan_points(text, path, sets);
  CHECK(plan.size() == 0);
  RunWorker worker(plan);
  RunWorker fresh(plan, false);
  for (const std::string kp : {"3e5", "1.5e5", "3e5"}) {
    CAPTURE(kp);
    const std::vector<std::string> own = {"pid.kp=" + kp, "pid.kd=25.0"};
    const RunRecord a = worker.run_overrides(0, own);
    const RunRecord b = fresh.run_overrides(0, own);
    REQUIRE(a.status == RunStatus::kCompleted);
    REQUIRE(a.metrics.size() == b.metrics.size());
    for (std::size_t k = 0; k < a.metrics.size(); ++k) {
      CHECK(same_bits(a.metrics[k].value, b.metrics[k].value));
    }
    CHECK(a.steps == b.steps);
  }
  CHECK(worker.built_runs() == 1);
  CHECK(worker.reused_runs() == 2);
  CHECK(fresh.built_runs() == 3);
  // A value the block rejects is an invalid run, not an exception; the next run is fine.
  const RunRecord bad = worker.run_overrides(0, {"pid.period=-1.0"});
  CHECK(bad.status == RunStatus::kInvalid);
  CHECK(worker.run_overrides(0, {"pid.kp=2e5"}).status == RunStatus::kCompleted);
}

/// Two records of one run: the same outcome and message, metrics and steps, bit for bit.
void check_same_run(const RunRecord& a, const RunRecord& b) {
  CHECK(a.status == b.status);
  CHECK(a.message == b.message);
  CHECK(a.steps == b.steps);
  CHECK(same_bits(a.t_reached, b.t_reached));
  REQUIRE(a.metrics.size() == b.metrics.size());
  for (std::size_t k = 0; k < a.metrics.size(); ++k) {
    CAPTURE(a.metrics[k].name);
    CHECK(same_bits(a.metrics[k].value, b.metrics[k].value));
  }
}

/// The text each setting claims to be: what a --set of it takes.
std::vector<std::string> texts(const std::vector<ParameterSetting>& own) {
  std::vector<std::string> out;
  for (const auto& s : own) out.push_back(s.text);
  return out;
}

ParameterSetting number(const std::string& target, double v) {
  return {target, ParamValue(v), target + "=" + exact_number_text(v)};
}

TEST_CASE("run_settings: ParamValues on the kept diagram are the fresh build's and the --set's") {
  const std::string path = source_path("scenarios/quickstart.toml");
  const std::vector<std::string> sets = {"simulation.t_end=0.02", "err.t_from=0.01"};
  const SweepPlan plan = plan_points(read_text(path), path, sets);
  RunWorker reused(plan);
  RunWorker fresh(plan, false);
  RunWorker text(plan, false);
  const auto run_all = [&](const std::vector<ParameterSetting>& own) {
    std::vector<SettingTarget> targets;
    for (const auto& s : own) targets.push_back(resolve_setting_target(plan.base, s.target));
    const RunRecord a = reused.run_settings(0, own, targets);
    check_same_run(a, fresh.run_settings(0, own, targets));
    check_same_run(a, text.run_overrides(0, texts(own)));
    return a;
  };
  // A double, an integer for a number parameter (read as 25.0, as `kd=25` is), a number list.
  const std::vector<ParameterSetting> first = {
      number("pid.kp", 3e5),
      {"pid.kd", ParamValue(std::int64_t{25}), "pid.kd=25"},
      {"adc.range", ParamValue(std::vector<double>{0.0, 6e-5}), "adc.range=[0.0, 6e-05]"}};
  const RunRecord a = run_all(first);
  REQUIRE(a.status == RunStatus::kCompleted);
  const RunRecord b = run_all({number("pid.kp", 1.5e5), number("pid.kd", 25.0)});
  REQUIRE(b.status == RunStatus::kCompleted);
  CHECK_FALSE(same_bits(a.metrics[0].value, b.metrics[0].value));  // the value reaches pid
  check_same_run(run_all(first), a);  // back to the first values: the first run again
  CHECK(reused.built_runs() == 1);
  CHECK(reused.reused_runs() == 2);
  CHECK(fresh.reused_runs() == 0);

  // A value the block rejects, and one of the wrong kind: the --set's message, located at it.
  const RunRecord bad = run_all({number("pid.period", -1.0)});
  CHECK(bad.status == RunStatus::kInvalid);
  CHECK(bad.message.find("--set pid.period=-1.0") != std::string::npos);
  const RunRecord wrong = run_all({{"pid.kp", ParamValue(std::string("high")), "pid.kp=\"high\""}});
  CHECK(wrong.status == RunStatus::kInvalid);
  CHECK(wrong.message.find("kp") != std::string::npos);
  CHECK(run_all({number("pid.kp", 2e5)}).status == RunStatus::kCompleted);

  // Structure (simulation.t_end) is a fresh build with the value in the scenario's table.
  const std::size_t built = reused.built_runs();
  const RunRecord shorter = run_all({number("simulation.t_end", 0.015), number("pid.kp", 2e5)});
  CHECK(shorter.status == RunStatus::kCompleted);
  CHECK(shorter.t_reached == doctest::Approx(0.015));
  CHECK(reused.built_runs() == built + 1);
}

TEST_CASE("run_settings: a parameter inside a subsystem is set on the kept diagram") {
  const std::string path = source_path("scenarios/two_axis_subsystem.toml");
  const std::vector<std::string> sets = {"simulation.t_end=0.02", "x_axis.err.t_from=0.01",
                                         "y_axis.err.t_from=0.01"};
  const SweepPlan plan = plan_points(read_text(path), path, sets);
  const SettingTarget t = resolve_setting_target(plan.base, "y_axis.pid.kp");
  REQUIRE(t.block >= 0);
  CHECK(plan.base.blocks[static_cast<std::size_t>(t.block)].name == "y_axis.pid");
  CHECK(t.key == "kp");
  CHECK(resolve_setting_target(plan.base, "solver.rtol").block == -1);
  CHECK(resolve_setting_target(plan.base, "y_axis.pid.type").block == -1);
  CHECK(resolve_setting_target(plan.base, "y_axis.kp").block == -1);  // the subsystem itself

  RunWorker reused(plan);
  RunWorker text(plan, false);
  std::vector<RunRecord> runs;
  // y_axis.pid.kp is also set by the file's `set = {…}`: the value wins over it, as --set does.
  for (const double kp : {1.0e5, 1.6e5}) {
    CAPTURE(kp);
    const std::vector<ParameterSetting> own = {number("x_axis.pid.kp", 2.0 * kp),
                                               number("y_axis.pid.kp", kp)};
    std::vector<SettingTarget> targets;
    for (const auto& s : own) targets.push_back(resolve_setting_target(plan.base, s.target));
    runs.push_back(reused.run_settings(0, own, targets));
    REQUIRE(runs.back().status == RunStatus::kCompleted);
    check_same_run(runs.back(), text.run_overrides(0, texts(own)));
  }
  CHECK(reused.reused_runs() == 1);
  REQUIRE(runs[0].metrics.size() == runs[1].metrics.size());
  bool differ = false;
  for (std::size_t k = 0; k < runs[0].metrics.size(); ++k) {
    differ = differ || !same_bits(runs[0].metrics[k].value, runs[1].metrics[k].value);
  }
  CHECK(differ);
}

}  // namespace
