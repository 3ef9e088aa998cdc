// The summary table of a sweep and its CSV; see summary.hpp.
#include "framework/sweep/summary.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>

#include "framework/error.hpp"

namespace piezosim {

SummaryTable summary_table(const SweepPlan& plan, const std::vector<RunRecord>& runs) {
  SummaryTable t;
  t.rows = runs.size();
  const auto add = [&t](std::string name, std::string kind, std::string unit, bool numeric,
                        bool integer) -> SummaryTable::Column& {
    SummaryTable::Column c;
    c.name = std::move(name);
    c.kind = std::move(kind);
    c.unit = std::move(unit);
    c.numeric = numeric;
    c.integer = integer;
    t.columns.push_back(std::move(c));
    return t.columns.back();
  };
  const auto put_number = [](SummaryTable::Column& c, double v) {
    c.numbers.push_back(v);
    c.texts.push_back(std::isnan(v) ? "nan" : exact_number_text(v));
  };
  const auto put_integer = [](SummaryTable::Column& c, std::int64_t v) {
    c.integers.push_back(v);
    c.texts.push_back(std::to_string(v));
  };

  {
    auto& c = add("index", "index", "", true, true);
    for (const auto& r : runs) put_integer(c, static_cast<std::int64_t>(r.index));
  }
  {
    auto& c = add("status", "status", "", false, false);
    for (const auto& r : runs) c.texts.emplace_back(status_name(r.status));
  }
  const auto& spec = plan.spec;
  for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
    bool all_integer = true;
    bool all_numeric = true;
    for (const auto& row : spec.values) {
      const auto k = row[j].kind;
      all_integer =
          all_integer && (k == SweepValue::Kind::kInteger || k == SweepValue::Kind::kBool);
      all_numeric =
          all_numeric && (k == SweepValue::Kind::kNumber || k == SweepValue::Kind::kInteger ||
                          k == SweepValue::Kind::kBool);
    }
    auto& c = add(spec.parameters[j].name, "parameter", spec.parameters[j].unit, all_numeric,
                  all_integer);
    for (const auto& r : runs) {
      const SweepValue& v = spec.values[r.index][j];
      if (!all_numeric) {
        c.texts.push_back(v.display());
      } else if (all_integer) {
        put_integer(c, v.integer);
      } else {
        put_number(c, v.number);
      }
    }
  }
  // Metrics: every (block, name) any run reported, in the order of first appearance.
  std::vector<std::pair<std::string, std::string>> keys;
  std::map<std::pair<std::string, std::string>, std::string> units;
  for (const auto& r : runs) {
    for (const auto& m : r.metrics) {
      const auto key = std::make_pair(m.block, m.name);
      if (units.emplace(key, m.unit).second) keys.push_back(key);
    }
  }
  for (const auto& key : keys) {
    auto& c = add(key.first + "." + key.second, "metric", units[key], true, false);
    for (const auto& r : runs) {
      double v = std::numeric_limits<double>::quiet_NaN();
      for (const auto& m : r.metrics) {
        if (m.block == key.first && m.name == key.second) v = m.value;
      }
      put_number(c, v);
    }
  }
  {
    auto& c = add("t_reached", "statistic", "s", true, false);
    for (const auto& r : runs) put_number(c, r.t_reached);
  }
  {
    auto& c = add("steps", "statistic", "", true, true);
    for (const auto& r : runs) put_integer(c, r.steps);
  }
  {
    auto& c = add("wall_time", "statistic", "s", true, false);
    for (const auto& r : runs) put_number(c, r.wall_time);
  }
  {
    auto& c = add("message", "message", "", false, false);
    for (const auto& r : runs) c.texts.push_back(r.message);
  }
  return t;
}

namespace {

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos &&
      (s.empty() || (s.front() != ' ' && s.back() != ' '))) {
    return s;
  }
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

void write_summary_csv(const SummaryTable& table, const std::string& csv) {
  std::ofstream f(csv, std::ios::binary | std::ios::trunc);
  if (!f) throw Error("cannot write the summary table '" + csv + "'");
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    f << (c ? "," : "") << csv_cell(table.columns[c].name);
  }
  f << "\n";
  for (std::size_t i = 0; i < table.rows; ++i) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      f << (c ? "," : "") << csv_cell(table.columns[c].texts[i]);
    }
    f << "\n";
  }
  if (!f.flush()) throw Error("cannot write the summary table '" + csv + "'");
}

}  // namespace piezosim
