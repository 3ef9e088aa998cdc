// SIGINT (Ctrl-C) and SIGTERM (a job scheduler's or `kill`'s stop), handled alike by `run`,
// `sweep` and `tune`: the handler only raises a flag, which the engine polls at its instants
// (and a sweep or tune between and inside runs); the command then stops, closes its files
// normally and exits with 130 after SIGINT, 143 after SIGTERM (framework/cli/exit_codes.hpp).
#pragma once

#include <atomic>

namespace piezosim::cli {

/// Installs the handler for SIGINT and SIGTERM (again is harmless) and returns the flag it
/// raises: pass it as the run's, sweep's or tune's interrupt.
const std::atomic<bool>* catch_stop_signals();

/// Whether the signal that stopped the command was SIGTERM (false: SIGINT, or none).
bool stopped_by_sigterm();

/// The exit status of a command that a signal stopped: kExitTerminated after SIGTERM, else
/// kExitInterrupted.
int stopped_exit_status();

}  // namespace piezosim::cli
