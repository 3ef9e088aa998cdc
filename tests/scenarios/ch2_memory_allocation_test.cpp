// scenarios/ch2_memory_allocation.toml (Table 2.3) and ch2_memory_allocation_open_wins.toml:
// open against closed allocation with one and two memory units, against the unlimited model.
#include <doctest/doctest.h>

#include <string>

#include "support/scenario_support.hpp"

using namespace piezosim::testing;
using namespace piezosim::testing::scen;

namespace {

constexpr double kStroke = 14.0;  // µm: RMS errors in % of it, as Table 2.3

double rms_percent(const ScenarioRun& run, const std::string& model) {
  return 100.0 * run.metric("e_" + model, "rms_error") / kStroke;
}

/// The largest excursion of `y` outside the band between the reference curves.
double band_excess(const std::vector<double>& u, const std::vector<double>& y) {
  double m = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    m = std::max({m, paper_lower(u[k]) - y[k], y[k] - paper_upper(u[k])});
  }
  return m;
}

}  // namespace

TEST_CASE("scenario ch2_memory_allocation: closed beats open when large excursions return") {
  const ScenarioRun run("ch2_memory_allocation");
  const std::vector<double> t = run.time();
  const std::vector<double> u = run.signal("u");
  const std::vector<double> full = run.signal("full");
  CHECK(run.metric("full", "peak_turning_points") == 4.0);

  SUBCASE("Table 2.3: closed has the smaller RMS error with one and with two units") {
    const double o1 = rms_percent(run, "open1"), o2 = rms_percent(run, "open2");
    const double c1 = rms_percent(run, "closed1"), c2 = rms_percent(run, "closed2");
    CAPTURE(o1);
    CAPTURE(o2);
    CAPTURE(c1);
    CAPTURE(c2);
    CHECK(c1 < o1 / 3);
    CHECK(c2 < o2 / 3);
    CHECK(o2 < o1);  // more memory helps both
    CHECK(c2 < c1);
    // Regression values of this run (paper: open 3.28 / 1.33 %, closed 1.04 / 0.23 %).
    CHECK(o1 == doctest::Approx(4.13).epsilon(0.01));
    CHECK(o2 == doctest::Approx(2.64).epsilon(0.01));
    CHECK(c1 == doctest::Approx(0.466).epsilon(0.01));
    CHECK(c2 == doctest::Approx(0.366).epsilon(0.01));
  }

  SUBCASE("closed stays inside the reference curves; open escapes them") {
    // The boundaries written out here are the block's: the unlimited model runs on the
    // ascending reference from 0 to 90 V and on the descending one from 100 V down to 20 V.
    double on_lower = 0.0, on_upper = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] <= 9.0) on_lower = std::max(on_lower, std::abs(full[k] - paper_lower(u[k])));
      if (t[k] >= 41.2 && t[k] <= 49.1)
        on_upper = std::max(on_upper, std::abs(full[k] - paper_upper(u[k])));
    }
    CHECK(on_lower < 1e-9);
    CHECK(on_upper < 1e-9);
    CHECK(band_excess(u, full) < 1e-9);
    for (const char* m : {"closed1", "closed2"}) {
      CAPTURE(m);
      CHECK(band_excess(u, run.signal(m)) < 1e-9);
    }
    CHECK(band_excess(u, run.signal("open1")) > 1.0);  // µm
    CHECK(band_excess(u, run.signal("open2")) > 0.5);
  }

  SUBCASE("open diverges later but never recovers; closed recovers at the thresholds") {
    // The input reaches 100 V at t = 41 s (its first threshold after the memory filled) and
    // dwells there (clipped) until 41.2 s.
    REQUIRE(u[row_at(t, 41.1)] == 100.0);
    for (const char* m : {"closed1", "closed2"}) {
      CAPTURE(m);
      const std::vector<double> y = run.signal(m);
      CHECK(max_diff(t, y, full, 0.0, 23.0) > 0.1);  // it diverged earlier than open …
      CHECK(max_diff(t, y, full, 41.1) == 0.0);      // … and is exact again from 100 V on
    }
    for (const char* m : {"open1", "open2"}) {
      CAPTURE(m);
      const std::vector<double> y = run.signal(m);
      CHECK(max_diff(t, y, full, 0.0, 23.0) < 1e-12);  // exact until it needs a lost target
      CHECK(max_diff(t, y, full, 41.1) > 1.0);         // and wrong after, for good
    }
  }
}

TEST_CASE("scenario ch2_memory_allocation_open_wins: open is exact when the input stays inside") {
  const ScenarioRun run("ch2_memory_allocation_open_wins");
  const std::vector<double> u = run.signal("u");
  // Nested reversals, none wiped: the unlimited model holds ten turning points at the end.
  CHECK(run.metric("full", "peak_turning_points") == 10.0);
  for (const char* m : {"open1", "open2"}) {
    CAPTURE(m);
    CHECK(run.metric(std::string("e_") + m, "max_abs_error") < 1e-12);
  }
  for (const char* m : {"closed1", "closed2"}) {
    CAPTURE(m);
    CHECK(rms_percent(run, m) > 0.3);
    CHECK(band_excess(u, run.signal(m)) < 1e-9);  // still bounded
  }
}
