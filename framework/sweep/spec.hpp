// The [sweep] table of a scenario and its expansion into runs (docs/sweeps.md is the user's
// view):
//
//   [sweep]
//   mode = "grid"                              # "grid" (default) | "zip" | "monte_carlo"
//   "pid.kp" = { linspace = [1e5, 3e5, 8] }    # or logspace = [a, b, n] (a, b are values)
//   "pid.ki" = [1e8, 5e8]                      # or any list of values
//   # monte_carlo: runs = 100, seed = 7, "stage.wn" = { normal = [2700, 50] } | { uniform = [lo,
//   hi] }
//
// Each run is the scenario with its values set as ParameterSettings (no text is written or
// parsed), exactly as the "block.param=value" overrides of parse_scenario's --set would set them,
// so a run of the sweep is bit-identical to `piezosim run FILE --set block.param=value` with the
// value printed here (the shortest text that reads back to the same double).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "framework/error.hpp"
#include "framework/scenario.hpp"

namespace piezosim {

/// One swept value as it goes into an override and into the summary.
struct SweepValue {
  enum class Kind { kNumber, kInteger, kBool, kString, kOther };
  Kind kind = Kind::kNumber;
  double number = 0.0;       ///< kNumber; kInteger and kBool as a double too
  std::int64_t integer = 0;  ///< kInteger, kBool (0/1)
  std::string text;          ///< kString: the string; kOther: its TOML text (an array, a table)
  /// kOther: the list as the ParamValue it reads as (numbers → std::vector<double>, strings →
  /// std::vector<std::string>, rows of numbers of one length → Eigen::MatrixXd); absent when
  /// no ParamValue holds it (a list mixing kinds). Shared: a grid repeats it in many runs.
  std::shared_ptr<const ParamValue> list;

  static SweepValue of(double v);
  static SweepValue of_integer(std::int64_t v);
  /// The value in TOML, for a "block.param=<toml>" override. A number is written in the shortest
  /// form that parses back to the same double (std::to_chars), so nothing is lost.
  std::string toml() const;
  /// For tables, CSV and messages: toml() without the quotes of a string.
  std::string display() const;
  /// The value as it is set on a scenario (ParameterSetting::value), without text; absent for a
  /// kOther list that no ParamValue holds.
  std::optional<ParamValue> param_value() const;
  bool operator==(const SweepValue& o) const;
};

/// Shortest text that reads back to exactly `v`, always a TOML float: "0.1", "2e+05", "300.0",
/// "-0.0" (std::to_chars, plus ".0" where it would look like an integer).
std::string exact_number_text(double v);

struct SweepParameter {
  std::string name;      ///< "block.param" (or "solver.rtol", "simulation.t_end")
  std::string unit;      ///< from the block type's parameter, "" when not known
  std::string how;       ///< as written, for messages: "linspace [1e5, 3e5, 8]", "list of 2"
  SourceLocation where;  ///< its key in [sweep]
  /// A file-path parameter (ParamSpec::file_path): the scenario's folder, from which a relative
  /// value written in [sweep] is read, as it would be written in the block; "" otherwise.
  std::string file_folder;
};

struct SweepSpec {
  enum class Mode { kGrid, kZip, kMonteCarlo };
  Mode mode = Mode::kGrid;
  std::uint64_t seed = 0;                  ///< monte_carlo (default 0)
  std::vector<SweepParameter> parameters;  ///< in the order written
  /// values[i][j]: parameter j in run i. Grid order: the last parameter varies fastest.
  std::vector<std::vector<SweepValue>> values;
  SourceLocation where;  ///< the [sweep] header

  std::size_t size() const { return values.size(); }
  /// The values of run `i`, in parameter order, as settings of the scenario; a relative value
  /// of a file-path parameter resolved against its file_folder.
  std::vector<ParameterSetting> settings(std::size_t i) const;
  /// The text of settings(i): "block.param=value", what `piezosim run --set` of the run takes.
  std::vector<std::string> overrides(std::size_t i) const;
};

const char* mode_name(SweepSpec::Mode mode);

/// The most runs one sweep may expand to.
constexpr std::size_t kMaxSweepRuns = 1000000;

/// Reads and expands the [sweep] table of `text`. `base` (the scenario parsed without sweep
/// values), when given, is used to check that every key names a block and one of its parameters
/// and to find the parameters' units. @throws ScenarioError (file:line:col, hint), also when the
/// text has no [sweep].
SweepSpec parse_sweep(const std::string& text, const std::string& path,
                      const Scenario* base = nullptr);

}  // namespace piezosim
