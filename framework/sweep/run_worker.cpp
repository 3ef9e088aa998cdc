// One worker's runs, with diagram reuse; see run_worker.hpp.
#include "framework/sweep/run_worker.hpp"

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/error.hpp"
#include "framework/registry.hpp"
#include "framework/toml_param_value.hpp"

namespace piezosim {

SettingTarget resolve_setting_target(const Scenario& base, const std::string& path) {
  SettingTarget out;
  const auto target = split_target(path);
  if (!target || target->key == "name" || target->key == "type") return out;
  // parse_scenario looks for a block of that name first, then [simulation], [solver], [log].
  for (std::size_t b = 0; b < base.blocks.size(); ++b) {
    const BlockEntry& e = base.blocks[b];
    if (e.name != target->owner) continue;
    const BlockRegistry::Entry* reg = BlockRegistry::instance().find(e.type);
    if (reg != nullptr && reg->description.find_param(target->key) != nullptr) {
      out.block = static_cast<int>(b);
      out.key = target->key;
    }
    return out;
  }
  return out;
}

struct RunWorker::Kept {
  Scenario sc;  ///< plan.base with the block overrides of the last run (the diagram points in)
  std::unique_ptr<Diagram> diagram;
  std::vector<char> changed;  ///< per block: its parameters are not plan.base's
};

RunWorker::RunWorker(const SweepPlan& plan, bool reuse, SweepSink* sink)
    : plan_(plan), reuse_(reuse), sink_(sink) {
  sweep_targets_.reserve(plan.spec.parameters.size());
  for (const auto& p : plan.spec.parameters) {
    sweep_targets_.push_back(resolve_setting_target(plan.base, p.name));
  }
  sets_.reserve(plan.sets.size());
  for (const auto& s : plan.sets) sets_.push_back(parse_setting(s));
}
RunWorker::~RunWorker() = default;

bool RunWorker::reuse_kept(const std::vector<ParameterSetting>& own,
                           const std::vector<std::string>& overrides,
                           const std::vector<SettingTarget>& targets) {
  Kept& k = *kept_;
  const std::size_t n = plan_.base.blocks.size();
  if (k.sc.blocks.size() != n || k.diagram->size() != static_cast<int>(n)) return false;
  std::vector<char> affected(n, 0);
  for (const auto& t : targets) affected[static_cast<std::size_t>(t.block)] = 1;
  // Every block this run sets, and every block an earlier run set: back to the plan's values,
  // then this run's overrides in order (the last of a key wins, as in parse_scenario).
  for (std::size_t b = 0; b < n; ++b) {
    if (affected[b] || k.changed[b]) k.sc.blocks[b].params = plan_.base.blocks[b].params;
  }
  for (std::size_t j = 0; j < own.size(); ++j) {
    BlockEntry& entry = k.sc.blocks[static_cast<std::size_t>(targets[j].block)];
    // A value: set as is, located where a --set of its text would be; a text (run_overrides):
    // read as --set reads it.
    const bool applied = own[j].value
                             ? apply_parameter_value(entry, targets[j].key, *own[j].value,
                                                     SourceLocation{"--set " + own[j].text, 0, 0})
                             : apply_parameter_override(entry, own[j].text);
    if (!applied) return false;
  }
  for (std::size_t b = 0; b < n; ++b) {
    if (!affected[b] && !k.changed[b]) continue;
    if (!k.diagram->replace_block(static_cast<int>(b), k.sc.blocks[b])) return false;
    k.changed[b] = affected[b];
  }
  k.sc.overrides = overrides;
  k.sc.text_as_run.clear();  // made only for a run file (RunWorker::run_one)
  return true;
}

RunRecord RunWorker::run_one(std::size_t index, const std::string& file,
                             const std::atomic<bool>* interrupt) {
  if (interrupt != nullptr && interrupt->load()) {
    RunRecord rec;
    rec.index = index;
    return rec;  // kNotRun
  }
  // own: without plan_.sets
  return run(index, plan_.spec.settings(index), sweep_targets_, file, interrupt);
}

RunRecord RunWorker::run_overrides(std::size_t index, const std::vector<std::string>& own,
                                   const std::atomic<bool>* interrupt) {
  std::vector<ParameterSetting> settings;
  std::vector<SettingTarget> targets;
  for (const auto& o : own) {
    const std::string path = o.substr(0, o.find('='));
    settings.push_back({path, std::nullopt, o});  // text: read as --set reads it
    targets.push_back(path.size() == o.size() ? SettingTarget{}
                                              : resolve_setting_target(plan_.base, path));
  }
  return run(index, settings, targets, std::string(), interrupt);
}

RunRecord RunWorker::run_settings(std::size_t index, const std::vector<ParameterSetting>& own,
                                  const std::vector<SettingTarget>& targets,
                                  const std::atomic<bool>* interrupt) {
  return run(index, own, targets, std::string(), interrupt);
}

RunRecord RunWorker::run(std::size_t index, const std::vector<ParameterSetting>& own,
                         const std::vector<SettingTarget>& targets, const std::string& file,
                         const std::atomic<bool>* interrupt) {
  RunRecord rec;
  rec.index = index;
  if (interrupt != nullptr && interrupt->load()) return rec;  // kNotRun

  // 1. The combination as a scenario, built: on the kept diagram when only block parameters
  //    change, else parsed and built from scratch with the values put into its table.
  std::vector<std::string> overrides = plan_.sets;  // the run's --set texts, for its records
  for (const auto& o : own) overrides.push_back(o.text);
  bool block_parameters_only = reuse_;
  for (const auto& t : targets) block_parameters_only = block_parameters_only && t.block >= 0;
  Kept* use = nullptr;
  std::unique_ptr<Kept> fresh;
  std::unique_ptr<Simulator> sim;
  if (block_parameters_only && kept_ != nullptr) {
    try {
      if (reuse_kept(own, overrides, targets)) {
        sim = std::make_unique<Simulator>(*kept_->diagram, kept_->sc);
        use = kept_.get();
        ++reused_;
      }
    } catch (const std::exception&) {
      // A value the loader or a block rejects: the full path below reports it with exactly the
      // message a single run would give (several bad values: the one parse_scenario finds first).
      sim.reset();
    }
    if (use == nullptr) kept_.reset();  // part-way changed: start again from a fresh build
  }
  if (use == nullptr) {
    try {
      fresh = std::make_unique<Kept>();
      // The plan's --set (parsed once, sets_), then the run's own values.
      std::vector<ParameterSetting> settings = sets_;
      settings.insert(settings.end(), own.begin(), own.end());
      fresh->sc = parse_scenario(plan_.text, plan_.path, {}, settings);
      // The run file's text as run is the one of the --set texts (made below when needed):
      // byte for byte, also for a list whose integers a ParamValue holds as doubles.
      if (!overrides.empty()) fresh->sc.text_as_run.clear();
      fresh->diagram = Diagram::build(fresh->sc);
      sim = std::make_unique<Simulator>(*fresh->diagram, fresh->sc);
    } catch (const std::exception& e) {
      rec.status = RunStatus::kInvalid;
      rec.message = e.what();
      return rec;
    }
    ++built_;
    use = fresh.get();
    if (block_parameters_only) {
      // Structurally the plan's scenario: keep it for the next runs (kept_ owns it now; the
      // Simulator refers to the Scenario and Diagram objects, which do not move).
      fresh->changed.assign(fresh->sc.blocks.size(), 0);
      for (const auto& t : targets) fresh->changed[static_cast<std::size_t>(t.block)] = 1;
      kept_ = std::move(fresh);
    }
  }
  Scenario& sc = use->sc;
  if (!file.empty() && sc.text_as_run.empty()) {
    // The run file's /scenario: the text as parse_scenario would have written it.
    try {
      if (text_ == nullptr) text_ = std::make_unique<ScenarioText>(plan_.text, plan_.path);
      sc.text_as_run = text_->text_as_run(overrides);
    } catch (const std::exception& e) {
      rec.status = RunStatus::kInvalid;
      rec.message = e.what();
      return rec;
    }
  }

  // 2. The simulation, logged to its own file.
  const auto apply = [&rec](const RunResult& r) {
    rec.status = r.status == RunResult::Status::kCompleted ? RunStatus::kCompleted
                 : r.status == RunResult::Status::kFailed  ? RunStatus::kFailed
                                                           : RunStatus::kInterrupted;
    rec.message = r.message;
    rec.metrics = r.metrics;
    rec.t_reached = r.stats.t_reached;
    rec.wall_time = r.stats.wall_time;
    rec.steps = static_cast<std::int64_t>(r.stats.solver.steps);
  };
  try {
    if (file.empty()) {
      sim->set_log_only_outputs(false);  // a metrics-only run: nothing looks at its signals
      apply(sim->run(nullptr, interrupt));
      return rec;
    }
    if (sink_ == nullptr) throw Error("no sink to write it");
    SweepRunFile run_file{file, index, &plan_.spec};
    try {
      sink_->log_run(run_file, sc, *sim, interrupt, apply);
    } catch (...) {
      rec.has_file = run_file.created;
      throw;
    }
    rec.has_file = run_file.created;
  } catch (const std::exception& e) {
    rec.status = RunStatus::kFailed;
    rec.message = std::string("cannot write the run file: ") + e.what();
  }
  return rec;
}

}  // namespace piezosim
