// One worker's runs, with diagram reuse; see run_worker.hpp.
#include "framework/sweep/run_worker.hpp"

#include "framework/diagram.hpp"
#include "framework/engine.hpp"
#include "framework/error.hpp"
#include "framework/registry.hpp"

namespace piezosim {

namespace {

/// The block of `base` whose declared parameter the override "block.param=value" sets, or −1
/// when it sets anything else (a framework key, a block's name or type, an unknown key).
int overridden_block(const Scenario& base, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) return -1;
  const auto target = split_target(text.substr(0, eq));
  if (!target) return -1;
  const std::string& owner = target->owner;
  const std::string& key = target->key;
  if (key == "name" || key == "type") return -1;
  // parse_scenario looks for a block of that name first, then [simulation], [solver], [log].
  for (std::size_t b = 0; b < base.blocks.size(); ++b) {
    const BlockEntry& e = base.blocks[b];
    if (e.name != owner) continue;
    const BlockRegistry::Entry* reg = BlockRegistry::instance().find(e.type);
    return reg != nullptr && reg->description.find_param(key) != nullptr ? static_cast<int>(b) : -1;
  }
  return -1;
}

}  // namespace

struct RunWorker::Kept {
  Scenario sc;  ///< plan.base with the block overrides of the last run (the diagram points in)
  std::unique_ptr<Diagram> diagram;
  std::vector<char> changed;  ///< per block: its parameters are not plan.base's
};

RunWorker::RunWorker(const SweepPlan& plan, bool reuse, SweepSink* sink)
    : plan_(plan), reuse_(reuse), sink_(sink) {}
RunWorker::~RunWorker() = default;

bool RunWorker::reuse_kept(const std::vector<std::string>& own,
                           const std::vector<std::string>& overrides,
                           const std::vector<int>& blocks) {
  Kept& k = *kept_;
  const std::size_t n = plan_.base.blocks.size();
  if (k.sc.blocks.size() != n || k.diagram->size() != static_cast<int>(n)) return false;
  std::vector<char> affected(n, 0);
  for (const int b : blocks) affected[static_cast<std::size_t>(b)] = 1;
  // Every block this run sets, and every block an earlier run set: back to the plan's values,
  // then this run's overrides in order (the last of a key wins, as in parse_scenario).
  for (std::size_t b = 0; b < n; ++b) {
    if (affected[b] || k.changed[b]) k.sc.blocks[b].params = plan_.base.blocks[b].params;
  }
  for (std::size_t j = 0; j < own.size(); ++j) {
    if (!apply_parameter_override(k.sc.blocks[static_cast<std::size_t>(blocks[j])], own[j])) {
      return false;
    }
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
  return run(index, plan_.spec.overrides(index), file, interrupt);  // own: without plan_.sets
}

RunRecord RunWorker::run_overrides(std::size_t index, const std::vector<std::string>& own,
                                   const std::atomic<bool>* interrupt) {
  return run(index, own, std::string(), interrupt);
}

RunRecord RunWorker::run(std::size_t index, const std::vector<std::string>& own,
                         const std::string& file, const std::atomic<bool>* interrupt) {
  RunRecord rec;
  rec.index = index;
  if (interrupt != nullptr && interrupt->load()) return rec;  // kNotRun

  // 1. The combination as a scenario, built: on the kept diagram when only block parameters
  //    change, else parsed and built from scratch.
  std::vector<std::string> overrides = plan_.sets;
  overrides.insert(overrides.end(), own.begin(), own.end());
  std::vector<int> blocks;  // the block of each of the run's own overrides
  bool block_parameters_only = reuse_;
  for (const auto& o : own) {
    blocks.push_back(overridden_block(plan_.base, o));
    block_parameters_only = block_parameters_only && blocks.back() >= 0;
  }
  Kept* use = nullptr;
  std::unique_ptr<Kept> fresh;
  std::unique_ptr<Simulator> sim;
  if (block_parameters_only && kept_ != nullptr) {
    try {
      if (reuse_kept(own, overrides, blocks)) {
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
      fresh->sc = parse_scenario(plan_.text, plan_.path, overrides);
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
      for (const int b : blocks) fresh->changed[static_cast<std::size_t>(b)] = 1;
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
