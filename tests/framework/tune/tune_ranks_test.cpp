// framework/tune/tune_ranks: a tune shared between MPI ranks. In process: two shares of a
// multi-start, merged, are the one process's result with all the starts (best point, every
// instance's evaluations), and a rank's result survives its bytes. Under `mpirun -n 2`
// (skipped where mpirun or the MPI module is missing): `piezosim tune` gives the best point
// and the per-start evaluations of `--threads 2` without MPI, and rank 0 writes every rank's
// evaluations.
#include "framework/tune/tune_ranks.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "framework/error.hpp"
#include "support/cli.hpp"
#include "support/h5_read.hpp"
#include "support/skip.hpp"

namespace {

using namespace piezosim;
using namespace piezosim::testing;

/// f = x² + 10·(1 − cos 2πx) + (y − 0.5)² on [−5.12, 5.12]², with a constraint y ≥ 0 written
/// c = −y: local minima near every integer x, so that the starts end in different places.
OptimizerProblem bumpy() {
  OptimizerProblem p;
  p.names = {"x", "y"};
  p.lower = {-5.12, -5.12};
  p.upper = {5.12, 5.12};
  p.start = {3.9, 2.0};
  p.constraint_names = {"-y"};
  p.evaluate = [](const std::vector<double>& x, int) {
    Evaluation e;
    e.objective =
        x[0] * x[0] + 10.0 * (1.0 - std::cos(2.0 * M_PI * x[0])) + (x[1] - 0.5) * (x[1] - 0.5);
    e.constraints = {-x[1]};
    return e;
  };
  return p;
}

/// The evaluations of each start, in the order that start made them.
std::map<int, std::vector<OptimizerRecord>> by_start(const std::vector<OptimizerRecord>& h) {
  std::map<int, std::vector<OptimizerRecord>> out;
  for (const auto& r : h) out[r.start].push_back(r);
  return out;
}

TEST_CASE("tune ranks: two shares of the starts, merged, are one process with all of them") {
  const OptimizerProblem p = bumpy();
  OptimizerOptions o;
  o.method = "global";  // ISRES then COBYLA: random, so every start's seed matters
  o.max_evals = 80;
  o.starts = 4;
  const OptimizerResult whole = optimize(p, o);
  // Two "ranks" of two starts each: 0–1 and 2–3.
  o.starts = 2;
  std::vector<OptimizerResult> parts;
  for (int rank = 0; rank < 2; ++rank) {
    o.first_start = 2 * rank;
    parts.push_back(deserialize_result(serialize_result(optimize(p, o))));
  }
  const OptimizerResult merged = merge_results(parts, false);
  REQUIRE(whole.found);
  CHECK(merged.best_x == whole.best_x);
  CHECK(merged.best_objective == whole.best_objective);
  CHECK(merged.best_constraints == whole.best_constraints);
  CHECK(merged.feasible == whole.feasible);
  CHECK(merged.return_code == whole.return_code);
  CHECK(merged.evaluations == whole.evaluations);
  REQUIRE(merged.starts.size() == 4);
  for (int k = 0; k < 4; ++k) {
    CHECK(merged.starts[static_cast<std::size_t>(k)].start == k);
    CHECK(merged.starts[static_cast<std::size_t>(k)].evaluations ==
          whole.starts[static_cast<std::size_t>(k)].evaluations);
  }
  const auto a = by_start(whole.history);
  const auto b = by_start(merged.history);
  REQUIRE(a.size() == 4);
  REQUIRE(b.size() == 4);
  for (const auto& [k, runs] : a) {
    const auto& k_of_case = k;  // clang 14 (asan preset) cannot capture a structured binding
    CAPTURE(k_of_case);
    const auto& other = b.at(k);
    REQUIRE(other.size() == runs.size());
    for (std::size_t i = 0; i < runs.size(); ++i) {
      CHECK(other[i].x == runs[i].x);
      CHECK(other[i].objective == runs[i].objective);
      CHECK(other[i].constraints == runs[i].constraints);
      CHECK(other[i].feasible == runs[i].feasible);
    }
  }
  // The best is no worse than any feasible evaluation of either share.
  for (const auto& r : merged.history) {
    if (r.feasible) CHECK(merged.best_objective <= r.objective);
  }
}

TEST_CASE("tune ranks: a result survives its bytes, a damaged blob is an error") {
  OptimizerResult r;
  r.best_x = {1.5, -2.0};
  r.best_objective = 0.25;
  r.best_constraints = {-1.0};
  r.found = true;
  r.feasible = true;
  r.evaluations = 2;
  r.return_code = "XTOL_REACHED";
  r.starts = {{3, "LN_COBYLA", "XTOL_REACHED", 2}};
  OptimizerRecord h;
  h.start = 3;
  h.x = {1.5, -2.0};
  h.objective = 0.25;
  h.constraints = {-1.0};
  h.status = "completed";
  h.feasible = true;
  h.wall_time = 1e-3;
  h.elapsed = 2e-3;
  r.history = {h, h};
  r.history[1].objective = std::numeric_limits<double>::infinity();
  r.history[1].status = "failed: diverged";
  r.history[1].feasible = false;
  const std::string blob = serialize_result(r);
  const OptimizerResult back = deserialize_result(blob);
  CHECK(back.best_x == r.best_x);
  CHECK(back.best_objective == r.best_objective);
  CHECK(back.return_code == "XTOL_REACHED");
  REQUIRE(back.starts.size() == 1);
  CHECK(back.starts[0].algorithm == "LN_COBYLA");
  CHECK(back.starts[0].start == 3);
  REQUIRE(back.history.size() == 2);
  CHECK(back.history[1].status == "failed: diverged");
  CHECK(std::isinf(back.history[1].objective));
  CHECK(back.history[0].elapsed == 2e-3);
  CHECK_THROWS_AS(deserialize_result(blob.substr(0, blob.size() - 3)), Error);
  CHECK_THROWS_AS(deserialize_result(blob + "x"), Error);
  // A count far beyond what the bytes can hold is refused, not allocated.
  std::string huge = blob;
  const std::uint64_t lots = 1ULL << 60;
  std::memcpy(huge.data(), &lots, sizeof lots);
  CHECK_THROWS_AS(deserialize_result(huge), Error);
}

/// The history of a tune file grouped by start: for each start, its rows' (kp, ki, kd,
/// objective) in the file's order.
std::map<int, std::vector<std::vector<double>>> file_by_start(const std::string& file) {
  const Dataset2 start = read_dataset(file, "/tune/history/start");
  const Dataset2 kp = read_dataset(file, "/tune/history/pid.kp");
  const Dataset2 ki = read_dataset(file, "/tune/history/pid.ki");
  const Dataset2 obj = read_dataset(file, "/tune/history/objective");
  std::map<int, std::vector<std::vector<double>>> out;
  for (std::size_t i = 0; i < start.data.size(); ++i) {
    out[static_cast<int>(start.data[i])].push_back({kp.data[i], ki.data[i], obj.data[i]});
  }
  return out;
}

/// The result lines of `tune -q`'s output (`best …`, `pid.… = …`, the TOML's `k… = …`), without
/// what a launcher adds.
std::vector<std::string> result_lines(const std::string& output) {
  std::vector<std::string> lines;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("best ", 0) == 0 || line.rfind("pid.", 0) == 0 || line.rfind("kp = ", 0) == 0 ||
        line.rfind("ki = ", 0) == 0) {
      lines.push_back(line);
    }
  }
  return lines;
}

TEST_CASE("tune: under mpirun -n 2 the result equals --threads 2 in one process") {
  if (const std::string missing = mpi_missing("tune"); !missing.empty()) {
    testing::skip(missing);
    return;
  }
  const TempDir dir;
  // tune_pid's loop shortened to 0.12 s (its metric starts at 0.1 s); a global method, so that
  // start 1 (a random point of the box) and each start's seed matter.
  const std::string args = "tune " + source_path("scenarios/tune_pid.toml") +
                           " --vary pid.kp=2e4:5e6 --vary pid.ki=1e7:5e10 --method global "
                           "--max-evals 24 --set simulation.t_end=0.12 -q";
  const CliResult threaded = run_cli(args + " --threads 2 -o " + dir.file("threaded.h5"));
  CAPTURE(threaded.output);
  const CliResult mpi = run_mpi(2, args + " --threads 1 -o " + dir.file("mpi.h5"));
  CAPTURE(mpi.output);
  CHECK((threaded.status == 0 || threaded.status == 3));
  CHECK(mpi.status == threaded.status);
  // The printed result (best value, parameters, TOML) is the same, and printed once.
  const auto lines = result_lines(threaded.output);
  CHECK(lines.size() == 5);
  CHECK(result_lines(mpi.output) == lines);
  CHECK(threaded.output.find("best err.rms_error = ") == 0);

  const std::string t = dir.file("threaded.h5");
  const std::string m = dir.file("mpi.h5");
  CHECK(read_number_attribute(m, "/tune", "ranks") == 2);
  CHECK(read_number_attribute(m, "/tune", "threads") == 1);
  CHECK(read_number_attribute(t, "/tune", "ranks") == 1);
  CHECK(read_number_attribute(t, "/tune", "threads") == 2);
  // Rank 0 wrote both ranks' evaluations: start k ran on rank k.
  const Dataset2 start = read_dataset(m, "/tune/history/start");
  const Dataset2 rank = read_dataset(m, "/tune/history/rank");
  REQUIRE(start.rows == 48);
  REQUIRE(rank.data.size() == start.data.size());
  for (std::size_t i = 0; i < start.data.size(); ++i) CHECK(rank.data[i] == start.data[i]);
  CHECK(read_dataset(t, "/tune/history/rank").data == std::vector<double>(48, 0.0));
  // Each start made the same evaluations, in the same order, in both.
  const auto a = file_by_start(t);
  const auto b = file_by_start(m);
  REQUIRE(a.size() == 2);
  CHECK(a == b);
  CHECK(read_dataset(m, "/tune/best/objective").data ==
        read_dataset(t, "/tune/best/objective").data);
  CHECK(read_dataset(m, "/tune/best/pid.kp").data == read_dataset(t, "/tune/best/pid.kp").data);
}

}  // namespace
