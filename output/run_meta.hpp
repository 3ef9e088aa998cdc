// The /meta attributes of a run file: `piezosim run`'s and each sweep run's alike.
#pragma once

#include <map>
#include <string>

#include "framework/engine.hpp"
#include "framework/scenario.hpp"

namespace piezosim {

/// The /meta attributes `piezosim run` writes for a run (the same keys and values in a sweep's
/// run files).
std::map<std::string, MetaValue> run_meta(const Scenario& sc, const Simulator& sim,
                                          const RunResult& r);

}  // namespace piezosim
