// The exit statuses of every piezosim command (and of an MPI rank that aborts a sweep), defined
// once. The usage texts (main.cpp, sweep_command.cpp) and docs/user-guide.md list them.
#pragma once

namespace piezosim::cli {

inline constexpr int kExitOk = 0;
/// The user's input is wrong: command line, scenario, file, data that cannot be fitted.
inline constexpr int kExitUser = 2;
/// The run failed: a solver error, a non-finite value, an unexpected failure.
inline constexpr int kExitRun = 3;
/// Stopped by Ctrl-C (128 + SIGINT); the output file is still valid.
inline constexpr int kExitInterrupted = 130;
/// Stopped by SIGTERM (128 + SIGTERM: a job scheduler's or `kill`'s stop), handled as Ctrl-C is:
/// the output file is still valid.
inline constexpr int kExitTerminated = 143;

}  // namespace piezosim::cli
