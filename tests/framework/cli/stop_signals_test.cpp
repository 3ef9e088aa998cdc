// SIGTERM (a job scheduler's or `kill`'s stop) is handled as Ctrl-C is by `sweep` and `tune`, as
// by `run` (tests/framework/cli/output_faults_test.cpp): the command stops, writes its files
// (the sweep's summary, the tune's best point so far) and exits with 143 instead of 130
// (framework/cli/stop_signals.hpp).
#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <string>

#include "support/cli.hpp"
#include "support/h5_read.hpp"

using namespace piezosim::testing;

namespace {

std::size_t count_of(const std::string& text, const std::string& word) {
  std::size_t n = 0;
  for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("stop signals: SIGTERM stops a sweep like Ctrl-C: status 143 and its summary") {
  TempDir dir;
  const std::string out = dir.file("long.h5");
  // Twelve runs that would take minutes each, two at a time; stopped after 1.5 s.
  const CliResult r = run_cli_signalled("sweep " + source_path("scenarios/sweep_pid_gains.toml") +
                                            " -q -o " + out + " -j 2 --set simulation.t_end=1000",
                                        "TERM", 1.5);
  CAPTURE(r.output);
  CHECK(r.status == 143);
  CHECK(r.output.find("sweep terminated by SIGTERM") != std::string::npos);
  CHECK(read_string_attribute(out, "/sweep", "status") == "interrupted");
  // The summary table lists every run: the two under way interrupted, the others not run.
  const std::string csv = read_text(dir.file("long.csv"));
  CHECK(count_of(csv, ",interrupted,") == 2);  // the status column
  CHECK(count_of(csv, ",not run,") == 10);
  // A run stopped under way keeps a valid file of its rows.
  const auto y = read_dataset(out, "/runs/0/signals/stage/y");
  const auto t = read_dataset(out, "/runs/0/time/log");
  REQUIRE(y.ok);
  CHECK(y.rows > 0);
  CHECK(y.rows == t.rows);
}

TEST_CASE("stop signals: SIGTERM stops a tune like Ctrl-C: status 143 and the best so far") {
  TempDir dir;
  const std::string out = dir.file("tune.h5");
  // The global search of scenarios/tune_pid.toml with a budget of hours and no step tolerance
  // (with the default 1e-4 it converges in 1.3 s on an idle core, before the signal); stopped
  // after 1.5 s.
  const CliResult r = run_cli_signalled("tune " + source_path("scenarios/tune_pid.toml") +
                                            " --max-evals 1000000 --xtol 0 -q -o " + out,
                                        "TERM", 1.5);
  CAPTURE(r.output);
  CHECK(r.status == 143);
  CHECK(r.output.find("tune: terminated by SIGTERM; the best point so far") != std::string::npos);
  CHECK(r.output.find("best err.rms_error = ") != std::string::npos);
  CHECK(read_number_attribute(out, "/tune", "interrupted") == 1.0);
  const auto history = read_dataset(out, "/tune/history/objective");
  REQUIRE(history.ok);
  CHECK(history.rows >= 2);
  const auto best = read_dataset(out, "/tune/best/objective");
  REQUIRE(best.ok);
  CHECK(std::isfinite(best.data.at(0)));
}

TEST_CASE("stop signals: Ctrl-C still stops a tune with status 130") {
  TempDir dir;
  const std::string out = dir.file("tune.h5");
  const CliResult r = run_cli_signalled("tune " + source_path("scenarios/tune_pid.toml") +
                                            " --max-evals 1000000 --xtol 0 -q -o " + out,
                                        "INT", 1.5);
  CAPTURE(r.output);
  CHECK(r.status == 130);
  CHECK(r.output.find("tune: interrupted; the best point so far") != std::string::npos);
  CHECK(read_number_attribute(out, "/tune", "interrupted") == 1.0);
}
