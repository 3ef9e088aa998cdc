// See run_meta.hpp.
#include "output/run_meta.hpp"

#include <hdf5.h>
#include <toml++/toml.h>

#include <filesystem>

#include "framework/toml_reading.hpp"
#include "output/hdf5_support.hpp"

namespace piezosim {

using internal::join;

std::map<std::string, MetaValue> run_meta(const Scenario& sc, const Simulator& sim,
                                          const RunResult& r) {
  // The /meta of every run file, `piezosim run`'s and each sweep run's alike.
  std::map<std::string, MetaValue> m;
  const auto& s = r.stats;
  const char* status = r.status == RunResult::Status::kCompleted ? "completed"
                       : r.status == RunResult::Status::kFailed  ? "failed"
                                                                 : "interrupted";
  m["version"] = MetaValue::of(std::string(PIEZOSIM_VERSION));
  m["status"] = MetaValue::of(std::string(status));
  m["message"] = MetaValue::of(r.message);
  m["scenario_path"] = MetaValue::of(sc.path);
  m["overrides"] = MetaValue::of(join(sc.overrides, " "));
  m["t_end"] = MetaValue::of(sc.t_end.to_double());
  m["t_reached"] = MetaValue::of(s.t_reached);
  m["ticks_per_second"] =
      MetaValue::of(static_cast<std::int64_t>(sim.time_base().ticks_per_second()));
  m["solver_method"] = MetaValue::of(sim.solver_settings().method);
  m["solver"] = MetaValue::of(sim.solver_description());
  m["solver_rtol"] = MetaValue::of(sim.solver_settings().rtol);
  m["solver_atol"] = MetaValue::of(sim.solver_settings().atol);
  m["solver_max_step"] = MetaValue::of(sim.solver_settings().max_step);
  m["steps"] = MetaValue::of(static_cast<std::int64_t>(s.solver.steps));
  m["rhs_evals"] = MetaValue::of(static_cast<std::int64_t>(s.solver.rhs_evals));
  m["failed_steps"] = MetaValue::of(static_cast<std::int64_t>(s.solver.failed_steps));
  m["resets"] = MetaValue::of(static_cast<std::int64_t>(s.solver.resets));
  m["zero_crossings"] = MetaValue::of(static_cast<std::int64_t>(s.zero_crossings));
  m["time_events"] = MetaValue::of(static_cast<std::int64_t>(s.time_events));
  m["sample_hits"] = MetaValue::of(static_cast<std::int64_t>(s.sample_hits));
  m["instants"] = MetaValue::of(static_cast<std::int64_t>(s.instants));
  m["logged_rows"] = MetaValue::of(static_cast<std::int64_t>(s.logged_rows));
  m["dense_rows"] = MetaValue::of(static_cast<std::int64_t>(s.dense_rows));
  m["cycle_instants"] = MetaValue::of(static_cast<std::int64_t>(s.cycle_instants));
  m["wall_time"] = MetaValue::of(s.wall_time);
  m["compression"] = MetaValue::of(sc.log.gzip_level > 0
                                       ? "gzip " + std::to_string(sc.log.gzip_level) + ", shuffle"
                                       : std::string("none"));
  return m;
}

std::vector<IncludedFile> included_files(const Scenario& sc) {
  std::vector<IncludedFile> files;
  if (sc.subsystems.empty()) return files;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path folder = fs::weakly_canonical(sc.path, ec).parent_path();
  for (const auto& s : sc.subsystems) {
    std::string path = fs::weakly_canonical(s.file, ec).lexically_relative(folder).string();
    if (path.empty()) path = s.file;
    bool seen = false;
    for (const auto& f : files) seen = seen || f.path == path;
    if (seen) continue;  // one file used by several subsystems (x_axis, y_axis) is stored once
    files.push_back({path, read_scenario_file(s.file)});
  }
  return files;
}

void write_included_files(const std::string& run_file, const std::vector<IncludedFile>& files) {
  if (files.empty()) return;
  hdf5::silence_errors();
  const hdf5::Failure f("cannot record the subsystem files in '" + run_file + "'", true);
  H5Id file = f.own(H5Fopen(run_file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose,
                    "cannot reopen the run file");
  H5Id scenario =
      f.own(H5Dopen2(file.get(), "scenario", H5P_DEFAULT), H5Dclose, "cannot open /scenario");
  std::vector<std::string> paths, texts;
  paths.reserve(files.size());
  texts.reserve(files.size());
  for (const auto& i : files) {
    paths.push_back(i.path);
    texts.push_back(i.text);
  }
  f.attribute(scenario.get(), "/scenario", "included_files", paths);
  f.attribute(scenario.get(), "/scenario", "included_texts", texts);
  f.check(scenario.reset(), "cannot close /scenario");
  f.check(file.reset(), "cannot close the run file");
}

}  // namespace piezosim
