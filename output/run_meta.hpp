// What a run file records of its run beyond the signals: the /meta attributes, and the texts of
// the subsystem files beside /scenario's top file — `piezosim run`'s and each sweep run's alike.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "framework/engine.hpp"
#include "framework/scenario.hpp"

namespace piezosim {

/// The /meta attributes `piezosim run` writes for a run (the same keys and values in a sweep's
/// run files).
std::map<std::string, MetaValue> run_meta(const Scenario& sc, const Simulator& sim,
                                          const RunResult& r);

/// A subsystem file of a scenario as its run file records it.
struct IncludedFile {
  std::string path;  ///< relative to the scenario file's folder, as /scenario's readers find it
  std::string text;  ///< byte for byte
};

/// The subsystem files of `sc` (nested ones too), each once, in the order they are first
/// included, read from the paths the scenario resolved. Empty without subsystems. Read when the
/// run starts, so that the texts are those of the files the run was built from.
/// @throws ScenarioError when a file can no longer be read.
std::vector<IncludedFile> included_files(const Scenario& sc);

/// Adds `files` to /scenario of the closed run file `run_file`: the 1-D string attributes
/// `included_files` (the paths) and `included_texts` (the texts, in the same order). Nothing
/// when `files` is empty (a scenario without subsystems: the fast path reopens nothing).
/// @throws Error when the file cannot be written.
void write_included_files(const std::string& run_file, const std::vector<IncludedFile>& files);

}  // namespace piezosim
