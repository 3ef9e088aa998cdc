// The file `piezosim tune -o OUT.h5` writes (docs/tuning.md), netCDF-4 readable: every dataset
// of /tune/history has the dimension scale /tune/history/evaluation attached, and a `units`
// attribute.
//   /scenario                   the scenario text (with --set) that was tuned
//   /tune                       attributes: objective, sense, method, return_code, evaluations,
//                               interrupted, feasible, parameters, constraints, ranks, threads
//   /tune/history/evaluation    (n) 0 … n−1, the dimension scale
//   /tune/history/start         (n) the multi-start instance of each evaluation
//   /tune/history/rank          (n) the MPI rank that ran it (0 without MPI)
//   /tune/history/<block.param> (n) one per varied parameter, in its unit
//   /tune/history/objective     (n) the objective metric (+inf: the run failed)
//   /tune/history/constraint_<i>(n) constraint i's value c (metric − bound, or bound − metric;
//                               <= 0 holds); attribute `expression`
//   /tune/history/feasible      (n) 1 feasible, 0 not
//   /tune/history/status        (n) "completed", "failed: …", …
//   /tune/history/wall_time     (n) s, of each evaluation
//   /tune/history/elapsed       (n) s since the tune began
//   /tune/best/<block.param>    scalars: the best point; /tune/best/objective; attribute `toml`
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace piezosim {

struct TuneFileColumn {
  std::string name;
  std::string units;
  std::vector<double> values;
};

struct TuneFileData {
  std::string scenario_text;
  std::string objective;  ///< the metric
  std::string objective_units;
  bool maximize = false;
  std::string method;
  std::string return_code;
  bool interrupted = false;
  bool feasible = false;
  int ranks = 1;                         ///< MPI ranks that shared the starts
  int threads = 1;                       ///< worker threads per rank
  std::vector<std::string> constraints;  ///< their texts, "err.max_error <= 5e-08"
  std::vector<std::string> constraint_units;
  // History, one entry per evaluation.
  std::vector<std::int64_t> start;
  std::vector<std::int64_t> rank;
  std::vector<TuneFileColumn> parameters;  ///< per varied parameter
  std::vector<double> objective_values;
  std::vector<std::vector<double>> constraint_values;  ///< [constraint][evaluation]
  std::vector<std::int8_t> feasible_flags;
  std::vector<std::string> status;
  std::vector<double> wall_time;
  std::vector<double> elapsed;
  // Best point.
  std::vector<double> best_x;
  double best_objective = 0.0;
  std::string best_toml;
};

/// Writes (truncates) `path`. @throws piezosim::Error naming the file when HDF5 fails.
void write_tune_file(const std::string& path, const TuneFileData& data);

}  // namespace piezosim
