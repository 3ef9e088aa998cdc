// The summary of a sweep: one row per run, as written to OUT-stem.csv and to the sweep file's
// /summary (by the SweepSink).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "framework/sweep/plan.hpp"
#include "framework/sweep/records.hpp"

namespace piezosim {

/// The summary's columns, as written to CSV and /summary (index, status, parameters, metrics,
/// t_reached, steps, wall_time, message); exposed for tests and the CLI's table.
struct SummaryTable {
  struct Column {
    std::string name;
    std::string kind;  ///< "index", "status", "parameter", "metric", "statistic", "message"
    std::string unit;
    bool numeric = true;          ///< float64 / int64 column (else strings)
    bool integer = false;         ///< int64
    std::vector<double> numbers;  ///< numeric columns
    std::vector<std::int64_t> integers;
    std::vector<std::string> texts;  ///< string columns, and the display text of every cell
  };
  std::vector<Column> columns;
  std::size_t rows = 0;
};
SummaryTable summary_table(const SweepPlan& plan, const std::vector<RunRecord>& runs);

/// Writes `table` to `csv`: one header row, then one row per run; numbers exact; RFC 4180
/// quoting. @throws Error.
void write_summary_csv(const SummaryTable& table, const std::string& csv);

}  // namespace piezosim
