// What the sweep keeps of one run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "framework/engine.hpp"  // MetricValue

namespace piezosim {

enum class RunStatus : std::uint8_t {
  kCompleted,    ///< ran to t_end
  kFailed,       ///< solver failure or non-finite value (the run file keeps what was logged)
  kInvalid,      ///< this combination is not a valid scenario (a parameter out of range, …)
  kInterrupted,  ///< Ctrl-C while it ran (the run file is valid up to there)
  kNotRun,       ///< Ctrl-C before it started
};
const char* status_name(RunStatus s);

/// What the summary keeps of one run.
struct RunRecord {
  std::size_t index = 0;
  RunStatus status = RunStatus::kNotRun;
  std::string message;  ///< the failure (kFailed, kInvalid, kInterrupted)
  std::vector<MetricValue> metrics;
  double t_reached = 0.0;  ///< s
  double wall_time = 0.0;  ///< s
  std::int64_t steps = 0;  ///< solver steps
  bool has_file = false;   ///< a run file was written
};

}  // namespace piezosim
