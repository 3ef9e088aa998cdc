// The sink boundary: run_sweep writes its files only through the SweepSink it is given. A
// recording sink (no HDF5 here: this file includes nothing of output/) sees every call, and the
// runner itself writes nothing but the CSV.
#include <doctest/doctest.h>

#include <filesystem>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "framework/sweep/sweep.hpp"
#include "support/cli.hpp"
#include "support/compare.hpp"

namespace {

using namespace piezosim;
using namespace piezosim::testing;

/// Records what the runner asks of it; runs the simulations without a log.
class RecordingSink final : public SweepSink {
 public:
  void create(const std::string& output) override { created.push_back(output); }
  void before_threads() override { ++before_threads_calls; }
  void log_run(SweepRunFile& file, const Scenario& sc, Simulator& sim,
               const std::atomic<bool>* interrupt,
               const std::function<void(const RunResult&)>& ran) override {
    {
      std::lock_guard<std::mutex> lock(m);  // worker threads call at the same time
      run_files.emplace_back(file.index, file.path);
      run_texts.insert(sc.text_as_run.empty() ? "" : "text");
      swept.push_back(file.spec->values[file.index][0].number);
    }
    file.created = true;
    sim.set_log_only_outputs(false);
    ran(sim.run(nullptr, interrupt));
  }
  void write_summary(const SweepSummary& s) override {
    summary_output = s.output;
    summary_rows = s.table.rows;
    summary_runs = s.runs.size();
    status = s.attributes.at("status").text;
    runs_dir = s.runs_dir;
  }

  std::mutex m;
  std::vector<std::string> created;
  int before_threads_calls = 0;
  std::vector<std::pair<std::size_t, std::string>> run_files;
  std::set<std::string> run_texts;
  std::vector<double> swept;
  std::string summary_output, status, runs_dir;
  std::size_t summary_rows = 0, summary_runs = 0;
};

TEST_CASE("sweep sink: the runner writes through the sink it is given, and only the CSV itself") {
  std::string text = read_text(source_path("scenarios/quickstart.toml"));
  text = replace(text, "t_end = 0.2 ", "t_end = 0.01");
  text = replace(text, "t_from = 0.1 ", "t_from = 0.005");
  const SweepPlan plan = plan_sweep(text + "\n[sweep]\n\"pid.kp\" = [1e5, 2e5, 3e5]\n", "s.toml");
  TempDir dir;
  SweepOptions opt;
  opt.output = dir.file("s.h5");
  opt.threads = 2;
  RecordingSink sink;
  const SweepOutcome o = run_sweep(plan, opt, sink);

  CHECK(o.exit_status == 0);
  REQUIRE(sink.created.size() == 1);
  CHECK(sink.created[0] == opt.output);
  CHECK(sink.before_threads_calls == 1);
  REQUIRE(sink.run_files.size() == 3);
  std::set<std::size_t> indices;
  for (const auto& [index, path] : sink.run_files) {
    indices.insert(index);
    CHECK(path == dir.file("s.runs") + "/" + std::to_string(index) + ".h5");
  }
  CHECK(indices == std::set<std::size_t>{0, 1, 2});
  CHECK(sink.run_texts == std::set<std::string>{"text"});  // the run file's /scenario is ready
  std::multiset<double> swept(sink.swept.begin(), sink.swept.end());
  CHECK(swept == std::multiset<double>{1e5, 2e5, 3e5});
  for (const auto& r : o.runs) {
    CHECK(r.status == RunStatus::kCompleted);
    CHECK(r.has_file);  // the sink said it created the file
    CHECK(r.metrics.size() == 4);
  }
  CHECK(sink.summary_output == opt.output);
  CHECK(sink.summary_rows == 3);
  CHECK(sink.summary_runs == 3);
  CHECK(sink.status == "completed");
  CHECK(sink.runs_dir == dir.file("s.runs"));
  // The runner wrote the CSV and made the runs folder; the sweep file is the sink's alone.
  CHECK(std::filesystem::exists(o.csv));
  CHECK(std::filesystem::is_directory(dir.file("s.runs")));
  CHECK_FALSE(std::filesystem::exists(opt.output));
}

}  // namespace
