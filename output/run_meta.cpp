// See run_meta.hpp.
#include "output/run_meta.hpp"

#include <toml++/toml.h>

#include "framework/toml_reading.hpp"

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

}  // namespace piezosim
