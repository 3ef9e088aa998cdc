// Error hierarchy of piezosim. A leaf (the standard library only): solvers/ and output/ include
// it without the rest of framework/, so there is no include cycle framework ↔ solvers.
// Every error a user can cause derives from UserError (exit status 2, framework/cli/exit_codes.hpp)
// and every failure of a well-formed run from RunError (status 3). The printed form follows
// compilers: `file:line:col: error: <what>` then `  hint: <how to fix>`.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace piezosim {

/// A place in a scenario file (1-based line and column; 0 when unknown).
struct SourceLocation {
  std::string file;
  std::uint32_t line = 0;
  std::uint32_t column = 0;

  /// `file:line:col`, or as much of it as is known.
  std::string str() const;
};

/// Root of all piezosim errors.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An error the user can fix in the scenario or on the command line (exit status 2).
class UserError : public Error {
 public:
  UserError(SourceLocation where, std::string what, std::string hint = {});

  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }
  const std::string& hint() const { return hint_; }

 private:
  SourceLocation where_;
  std::string message_;
  std::string hint_;
};

/// A problem in the scenario text: syntax, parameters, connections, log entries.
class ScenarioError : public UserError {
 public:
  using UserError::UserError;
};

/// Thrown by a block constructor when its parameters are inconsistent; the loader turns it into a
/// ScenarioError located at the offending parameter.
class ParameterError : public Error {
 public:
  ParameterError(std::string parameter, std::string what, std::string hint = {});
  const std::string& parameter() const { return parameter_; }
  const std::string& message() const { return message_; }
  const std::string& hint() const { return hint_; }

 private:
  std::string parameter_;
  std::string message_;
  std::string hint_;
};

/// A failure while the simulation runs: a solver error or a non-finite value (exit status 3).
class RunError : public Error {
 public:
  RunError(double time, std::string what);
  double time() const { return time_; }

 private:
  double time_;
};

/// Formats `where: error: what` and an optional `  hint: ...` line.
std::string format_diagnostic(const SourceLocation& where, const std::string& what,
                              const std::string& hint);

}  // namespace piezosim

namespace piezosim {

/// A solver call failed: names the call, the SUNDIALS flag and its message.
class SolverError : public RunError {
 public:
  SolverError(double time, std::string call, std::string flag_name, std::string message)
      : RunError(time, call + " failed at t = " + std::to_string(time) + " s: " + flag_name +
                           (message.empty() ? std::string() : " (" + message + ")")),
        call_(std::move(call)),
        flag_name_(std::move(flag_name)),
        solver_message_(std::move(message)) {}
  const std::string& call() const { return call_; }
  const std::string& flag_name() const { return flag_name_; }
  const std::string& solver_message() const { return solver_message_; }

 private:
  std::string call_;
  std::string flag_name_;
  std::string solver_message_;
};

}  // namespace piezosim
