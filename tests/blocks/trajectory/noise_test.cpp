#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "framework/random.hpp"
#include "support/block_harness.hpp"

namespace {
using piezosim::testing::BlockHarness;

std::vector<double> samples(double rms, std::int64_t seed, int n) {
  BlockHarness h("trajectory.noise", {{"rms", rms}, {"period", 1e-3}, {"seed", seed}});
  std::vector<double> y(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    h.hit(1e-3 * k);
    y[static_cast<std::size_t>(k)] = h.out("y");
    REQUIRE(h.out("dy") == 0.0);
  }
  return y;
}

std::uint64_t bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
}  // namespace

TEST_CASE("trajectory.noise: the portable generator's deviates times rms, bit for bit") {
  const std::vector<double> y = samples(0.5, 42, 8);
  piezosim::random::NormalGenerator normal(42);
  for (double v : y) CHECK(bits(v) == bits(0.5 * normal.next()));
  // Pinned: the same bits on every machine (framework/random.hpp is platform-independent).
  CHECK(bits(y[0]) == 0xbfd73d2feb0fb377ULL);  // −0.36310956912239284
  CHECK(bits(y[1]) == 0xbfbb088028693f9cULL);  // −0.10559845911597993
  CHECK(samples(0.5, 42, 8) == y);             // a run restarts the sequence
  CHECK(samples(0.5, 43, 8) != y);             // another seed, other samples
}

TEST_CASE(
    "trajectory.noise: output() is pure; update() draws the next sample; initialize() restarts") {
  BlockHarness h("trajectory.noise", {{"rms", 1.0}, {"period", 1e-3}, {"seed", std::int64_t{7}}});
  h.eval(0.0);
  const double first = h.out("y");
  h.eval(0.0);  // output() again at the hit: the same sample
  CHECK(h.out("y") == first);
  h.block().update(h.context(0.0));
  h.eval(1e-3);
  CHECK(h.out("y") != first);
  h.initialize();
  h.eval(0.0);
  CHECK(h.out("y") == first);
}

TEST_CASE("trajectory.noise: mean and rms of 1e5 samples within 5 standard errors") {
  const int n = 100000;
  const double rms = 2.0;
  const std::vector<double> y = samples(rms, 1, n);
  double sum = 0, squares = 0;
  for (double v : y) {
    sum += v;
    squares += v * v;
  }
  const double mean = sum / n;
  const double mean_square = squares / n;
  CHECK(std::abs(mean) < 5 * rms / std::sqrt(n));  // σ of the mean: rms/√n
  // σ of the mean square of normal samples: rms²·√(2/n).
  CHECK(std::abs(mean_square - rms * rms) < 5 * rms * rms * std::sqrt(2.0 / n));
}
