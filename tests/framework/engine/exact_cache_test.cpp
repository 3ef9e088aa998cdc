// The exact step's cache of transition matrices is bounded (ExactLinearStep::kMaxCached): two
// rates whose periods share no small multiple make instants with hundreds of distinct gaps,
// which past the bound are computed per use — with the same results.
#include <doctest/doctest.h>

#include "output/hdf5_log.hpp"
#include "support/cli.hpp"
#include "support/h5_read.hpp"
#include "support/run_scenario.hpp"

using namespace piezosim;

namespace {

// Held inputs at 1 kHz and 997 Hz: the gaps between the merged instants take ~1000 values.
std::string scenario(const std::string& solver) {
  return R"(
[simulation]
t_end = 0.5
[solver]
method = "erk"
rtol = 1e-11
atol = 1e-14
)" + solver +
         R"(
[[block]]
name = "ref"
type = "trajectory.sine"
amplitude = 1.0
frequency = 30.0
[[block]]
name = "a"
type = "daq.sample_hold"
period = "1/1000"
[[block]]
name = "b"
type = "daq.sample_hold"
period = "1/997"
[[block]]
name = "sum"
type = "math.sum"
signs = "++"
[[block]]
name = "stage"
type = "plant.second_order"
wn = 2700.0
zeta = 0.3
[connections]
a.u = "ref.y"
b.u = "ref.y"
sum.u1 = "a.y"
sum.u2 = "b.y"
stage.u = "sum.y"
[log]
signals = ["stage.y"]
period = 1e-3
)";
}

}  // namespace

TEST_CASE("exact step: past the cache bound the transitions are computed per use, same result") {
  testing::TempDir dir;
  const auto trace = [&](const std::string& solver, const std::string& name,
                         std::vector<std::string>* exact) {
    const std::string text = scenario(solver);
    const std::string out = dir.file(name);
    {
      Hdf5Log log(out, text);
      auto run = testing::run_text(text, &log);
      REQUIRE(run->result.status == RunResult::Status::kCompleted);
      *exact = run->simulator->exact_block_names();
      log.close({}, {});
    }
    return testing::read_dataset(out, "/signals/stage/y");
  };
  std::vector<std::string> exact_blocks, integrated_blocks;
  const auto exact = trace("", "exact.h5", &exact_blocks);
  const auto integrated = trace("exact_linear = false", "integrated.h5", &integrated_blocks);
  REQUIRE(exact_blocks == std::vector<std::string>{"stage"});
  REQUIRE(integrated_blocks.empty());
  REQUIRE(exact.rows == integrated.rows);
  REQUIRE(exact.rows == 501);
  double peak = 0, diff = 0;
  for (hsize_t k = 0; k < exact.rows; ++k) {
    peak = std::max(peak, std::abs(integrated.data[k]));
    diff = std::max(diff, std::abs(exact.data[k] - integrated.data[k]));
  }
  CAPTURE(diff / peak);
  CHECK(peak > 0.5);
  CHECK(diff / peak < 1e-8);
}
