// Helpers of the scenario tests (tests/scenarios/): run a scenario of scenarios/ with the CLI
// into a temporary folder and read back its signals and metrics.
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/h5_read.hpp"

namespace piezosim::testing::scen {

/// A finished run of one scenario file.
class ScenarioRun {
 public:
  /// Runs scenarios/<name>.toml (plus `extra` arguments) into a fresh folder; REQUIREs exit 0.
  explicit ScenarioRun(const std::string& name, const std::string& extra = "") {
    file_ = dir_.file(name + ".h5");
    const CliResult r = run_cli("run " + source_path("scenarios/" + name + ".toml") + " -q -o " +
                                file_ + " " + extra);
    INFO(r.output);
    REQUIRE(r.status == 0);
  }

  const std::string& file() const { return file_; }
  const TempDir& dir() const { return dir_; }

  /// /metrics/<block>/<name>; REQUIREs it exists.
  double metric(const std::string& block, const std::string& name) const {
    const Dataset2 d = read_dataset(file_, "/metrics/" + block + "/" + name);
    INFO("/metrics/" << block << "/" << name);
    REQUIRE(d.ok);
    REQUIRE(d.data.size() == 1);
    return d.data[0];
  }

  /// Column 0 of /signals/<block>/<port>; REQUIREs it exists.
  std::vector<double> signal(const std::string& block, const std::string& port = "y") const {
    const Dataset2 d = read_dataset(file_, "/signals/" + block + "/" + port);
    INFO("/signals/" << block << "/" << port);
    REQUIRE(d.ok);
    std::vector<double> v(d.rows);
    for (hsize_t r = 0; r < d.rows; ++r) v[r] = d.data[r * d.cols];
    return v;
  }

  /// The [log] period's time axis, /time/log.
  std::vector<double> time() const {
    const Dataset2 d = read_dataset(file_, "/time/log");
    REQUIRE(d.ok);
    return d.data;
  }

 private:
  TempDir dir_;
  std::string file_;
};

/// max |a − b| over the samples whose time t satisfies lo <= t <= hi.
inline double max_diff(const std::vector<double>& t, const std::vector<double>& a,
                       const std::vector<double>& b, double lo = -1e300, double hi = 1e300) {
  double m = 0.0;
  for (std::size_t k = 0; k < t.size() && k < a.size() && k < b.size(); ++k) {
    if (t[k] >= lo && t[k] <= hi) m = std::max(m, std::abs(a[k] - b[k]));
  }
  return m;
}

/// The row of `t` closest to time `at`.
inline std::size_t row_at(const std::vector<double>& t, double at) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (std::abs(t[k] - at) < std::abs(t[best] - at)) best = k;
  }
  return best;
}

/// The figures `piezosim identify` prints in its "# fit error:" line.
struct PrintedFit {
  double max_percent = NAN, max_abs = NAN, mean_abs = NAN, rms = NAN;
  bool ok = false;
};

inline PrintedFit parse_fit_line(const std::string& output) {
  PrintedFit f;
  const auto pos = output.find("# fit error: max ");
  if (pos == std::string::npos) return f;
  f.ok =
      std::sscanf(output.c_str() + pos,
                  "# fit error: max %lf %% of max |y| (max |e| = %lf), mean |e| = %lf, RMS = %lf",
                  &f.max_percent, &f.max_abs, &f.mean_abs, &f.rms) == 4;
  return f;
}

// ---- The exponential reference curves of the paper's memory model (0–100 V, 0–14 µm). ----

inline double exp_map(double v1, double x1, double v2, double x2, double a, double tau, double v) {
  const double k = (x2 - x1) / (v2 - v1) / (1.0 + a * std::exp(-tau * (v2 - v1)));
  return k * (1.0 + a * std::exp(-tau * (v - v1))) * (v - v1) + x1;
}
/// The ascending reference curve (the lower boundary of the band).
inline double paper_lower(double v) { return exp_map(0.0, 0.0, 100.0, 14.0, 0.37, -0.019, v); }
/// The descending reference curve (the upper boundary).
inline double paper_upper(double v) { return exp_map(100.0, 14.0, 0.0, 0.0, 0.58, 0.0074, v); }

}  // namespace piezosim::testing::scen
