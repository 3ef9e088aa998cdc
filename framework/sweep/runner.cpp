// Running a sweep: the outputs prepared, this rank's runs on a pool of worker threads, every
// rank's records gathered on rank 0, the summary written (sweep.hpp).
#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <thread>

#include "framework/error.hpp"
#include "framework/sweep/record_bytes.hpp"
#include "framework/sweep/run_worker.hpp"
#include "framework/sweep/sweep.hpp"
#include "framework/toml_reading.hpp"

namespace piezosim {

using internal::join;

std::size_t SweepOutcome::count(RunStatus s) const {
  return static_cast<std::size_t>(
      std::count_if(runs.begin(), runs.end(), [s](const RunRecord& r) { return r.status == s; }));
}

std::vector<std::size_t> runs_of_rank(std::size_t runs, int rank, int ranks) {
  std::vector<std::size_t> out;
  for (std::size_t i = static_cast<std::size_t>(rank); i < runs;
       i += static_cast<std::size_t>(ranks)) {
    out.push_back(i);
  }
  return out;
}

std::string output_stem(const std::string& out) {
  for (const char* ext : {".h5", ".hdf5", ".H5", ".he5"}) {
    const std::size_t n = std::strlen(ext);
    if (out.size() > n && out.compare(out.size() - n, n, ext) == 0) {
      return out.substr(0, out.size() - n);
    }
  }
  return out;
}

namespace {

/// Removes run files of an earlier sweep (<digits>.h5) from the runs folder; leaves the rest.
void clear_old_runs(const std::string& dir) {
  static const std::regex run_file("[0-9]+\\.h5");
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.is_regular_file(ec) && std::regex_match(e.path().filename().string(), run_file)) {
      std::filesystem::remove(e.path(), ec);
    }
  }
}

}  // namespace

SweepOutcome run_sweep(const SweepPlan& plan, const SweepOptions& opt, SweepSink& sink) {
  const auto wall_start = std::chrono::steady_clock::now();
  SweepComm single;
  SweepComm& comm = opt.comm != nullptr ? *opt.comm : single;
  const int rank = comm.rank();
  const int ranks = comm.size();
  const std::size_t n = plan.size();

  SweepOutcome outcome;
  outcome.ranks = ranks;
  outcome.output = opt.output.empty() ? default_output(plan.base) : opt.output;
  const std::string stem = output_stem(outcome.output);
  outcome.csv = stem + ".csv";
  outcome.runs_dir = opt.write_runs ? stem + ".runs" : std::string();

  // Rank 0 checks that the outputs can be written (before hours of computing) and clears the
  // run files of an earlier sweep; every rank learns whether that worked.
  std::string prepare_error;
  if (rank == 0) {
    try {
      if (!outcome.runs_dir.empty()) {
        // Only the folder itself: a missing parent is a mistake in -o, not something to create.
        std::error_code ec;
        std::filesystem::create_directory(outcome.runs_dir, ec);
        if (!std::filesystem::is_directory(outcome.runs_dir)) {
          throw Error("cannot create the folder '" + outcome.runs_dir + "'" +
                      (ec ? ": " + ec.message() : std::string()));
        }
        clear_old_runs(outcome.runs_dir);
      }
      std::ofstream probe(outcome.csv, std::ios::binary | std::ios::app);
      if (!probe) throw Error("cannot write '" + outcome.csv + "'");
      sink.create(outcome.output);
    } catch (const std::exception& e) {
      prepare_error = e.what();
    }
  }
  if (comm.broadcast(prepare_error.empty() ? 1 : 0) == 0) {
    throw UserError(SourceLocation{outcome.output, 0, 0},
                    "cannot create the sweep output" +
                        (prepare_error.empty() ? std::string() : ": " + prepare_error),
                    "check that the folder exists and is writable, or pass -o");
  }
  if (rank != 0 && !outcome.runs_dir.empty()) {
    std::error_code ec;  // without a shared file system each node makes its own folder
    std::filesystem::create_directory(outcome.runs_dir, ec);
  }

  // This rank's runs, on its worker threads (dynamic: the next free worker takes the next run).
  const std::vector<std::size_t> mine = runs_of_rank(n, rank, ranks);
  int threads = opt.threads > 0
                    ? opt.threads
                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::max<std::size_t>(
      1, std::min<std::size_t>(static_cast<std::size_t>(threads), mine.size())));
  outcome.threads = threads;
  // Lazily initialised statics, initialised here before the workers read them: the sink's, and
  // Eigen's cache sizes (Eigen asks for initParallel() before threads call it).
  sink.before_threads();
  Eigen::initParallel();
  std::vector<RunRecord> records(mine.size());
  std::atomic<std::size_t> next{0};
  std::mutex m;
  std::condition_variable cv;
  std::size_t done = 0;
  std::size_t failed = 0;
  std::atomic<std::size_t> reused{0}, built{0};
  const auto worker = [&] {
    RunWorker w(plan, opt.reuse_diagrams, &sink);
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= mine.size()) {
        reused += w.reused_runs();
        built += w.built_runs();
        return;
      }
      const std::size_t index = mine[k];
      const std::string file = outcome.runs_dir.empty()
                                   ? std::string()
                                   : outcome.runs_dir + "/" + std::to_string(index) + ".h5";
      records[k] = w.run_one(index, file, opt.interrupt);
      {
        std::lock_guard<std::mutex> lock(m);
        if (records[k].status == RunStatus::kCompleted) {
          ++done;
        } else {
          ++failed;
        }
        // Only the last run wakes the main thread: the bar redraws on its 200 ms timeout, and a
        // wake-up per run costs the worker a few per cent of a millisecond-long run.
        if (done + failed == mine.size()) cv.notify_one();
      }
    }
  };
  const auto report = [&](bool finished) {
    if (opt.progress) opt.progress(SweepProgress{done, failed, mine.size(), ranks, finished});
  };
  {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    std::unique_lock<std::mutex> lock(m);
    while (done + failed < mine.size()) {
      report(false);
      cv.wait_for(lock, std::chrono::milliseconds(200));
    }
    lock.unlock();
    for (auto& t : pool) t.join();
  }
  report(true);
  outcome.reused_runs = reused.load();
  outcome.built_runs = built.load();

  // Rank 0 collects every record and writes the summary.
  const auto blobs = comm.gather(serialize_records(records));
  int status = 0;
  std::string summary_error;
  if (rank == 0) {
    outcome.runs.assign(n, RunRecord{});
    for (std::size_t i = 0; i < n; ++i) outcome.runs[i].index = i;
    for (const auto& blob : blobs) {
      for (auto& r : deserialize_records(blob)) {
        if (r.index < n) outcome.runs[r.index] = std::move(r);
      }
    }
    outcome.wall_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    const bool interrupted = opt.interrupt != nullptr && opt.interrupt->load();
    const std::size_t ok = outcome.count(RunStatus::kCompleted);
    status = interrupted ? 130 : ok == n ? 0 : 3;
    std::map<std::string, MetaValue> attrs;
    attrs["version"] = MetaValue::of(std::string(PIEZOSIM_VERSION));
    attrs["status"] = MetaValue::of(std::string(interrupted ? "interrupted"
                                                : ok == n   ? "completed"
                                                            : "some runs failed"));
    attrs["scenario_path"] = MetaValue::of(plan.path);
    attrs["overrides"] = MetaValue::of(join(plan.sets, " "));
    attrs["mode"] = MetaValue::of(std::string(mode_name(plan.spec.mode)));
    if (plan.spec.mode == SweepSpec::Mode::kMonteCarlo) {
      attrs["seed"] = MetaValue::of(static_cast<std::int64_t>(plan.spec.seed));
    }
    attrs["runs"] = MetaValue::of(static_cast<std::int64_t>(n));
    for (const RunStatus s : {RunStatus::kCompleted, RunStatus::kFailed, RunStatus::kInvalid,
                              RunStatus::kInterrupted, RunStatus::kNotRun}) {
      std::string key = status_name(s);
      std::replace(key.begin(), key.end(), ' ', '_');
      attrs[key] = MetaValue::of(static_cast<std::int64_t>(outcome.count(s)));
    }
    attrs["threads"] = MetaValue::of(static_cast<std::int64_t>(threads));
    attrs["ranks"] = MetaValue::of(static_cast<std::int64_t>(ranks));
    attrs["wall_time"] = MetaValue::of(outcome.wall_time);
    attrs["runs_folder"] =
        MetaValue::of(std::filesystem::path(outcome.runs_dir).filename().string());
    try {
      const SummaryTable table = summary_table(plan, outcome.runs);
      write_summary_csv(table, outcome.csv);
      sink.write_summary(
          SweepSummary{plan, table, outcome.runs, outcome.output, outcome.runs_dir, attrs});
    } catch (const std::exception& e) {
      summary_error = e.what();
      status = 3;
    }
  } else {
    outcome.runs = std::move(records);
  }
  outcome.exit_status = comm.broadcast(status);
  if (!summary_error.empty()) throw Error("cannot write the sweep summary: " + summary_error);
  outcome.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return outcome;
}

}  // namespace piezosim
