// framework/random: the portable generator's bits are the published algorithm's, and its normal
// deviates have the moments of a standard normal.
#include "framework/random.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace {

using namespace piezosim::random;

TEST_CASE("random: SplitMix64 gives the published sequence") {
  // Seed 1234567: the first outputs of Vigna's reference splitmix64.c (also computed by hand in
  // Python from the algorithm: state += 0x9e3779b97f4a7c15, then the two xor-shift-multiplies).
  SplitMix64 g(1234567);
  CHECK(g.next() == 6457827717110365317ULL);
  CHECK(g.next() == 3203168211198807973ULL);
  CHECK(g.next() == 9817491932198370423ULL);
  CHECK(g.next() == 4593380528125082431ULL);
  CHECK(g.next() == 16408922859458223821ULL);
  SplitMix64 zero(0);
  CHECK(zero.next() == 0xe220a8397b1dcdafULL);
  CHECK(zero.next() == 0x6e789e6aa1b965f4ULL);
  // The output function alone: the mix of the first incremented state.
  CHECK(splitmix64_mix(kSplitMixGamma) == 0xe220a8397b1dcdafULL);
}

TEST_CASE("random: uniform() is the top 53 bits, exactly") {
  SplitMix64 g(0);
  // 0xe220a8397b1dcdaf >> 11 = 0x1c441507 2f63b9, scaled by 2^-53.
  CHECK(g.uniform() == static_cast<double>(0xe220a8397b1dcdafULL >> 11) * 0x1.0p-53);
  CHECK(unit_interval(~std::uint64_t{0}) < 1.0);
  CHECK(unit_interval(0) == 0.0);
}

TEST_CASE("random: portable_log is within an ulp or two of the C library's") {
  for (const double x :
       {1e-300, 1e-10, 0.001, 0.5, 0.70710678118654752440, 1.0, 1.5, 2.0, 10.0, 12345.678, 1e300}) {
    CHECK(portable_log(x) == doctest::Approx(std::log(x)).epsilon(1e-15));
  }
  CHECK(portable_log(1.0) == 0.0);
}

TEST_CASE("random: normal deviates have mean 0, variance 1, and no skew") {
  NormalGenerator g(7);
  const int n = 200000;
  double sum = 0, sum2 = 0, sum3 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = g.next();
    sum += z;
    sum2 += z * z;
    sum3 += z * z * z;
    sum4 += z * z * z * z;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  // Standard errors: mean 1/√n ≈ 0.0022, variance √(2/n) ≈ 0.0032, third moment √(15/n) ≈ 0.009,
  // fourth √(96/n) ≈ 0.022: 5 standard errors each.
  CHECK(std::abs(mean) < 0.011);
  CHECK(std::abs(var - 1.0) < 0.016);
  CHECK(std::abs(sum3 / n) < 0.045);
  CHECK(std::abs(sum4 / n - 3.0) < 0.11);
}

TEST_CASE("random: a polar pair is two deviates of one accepted point") {
  SplitMix64 a(3), b(3);
  double z1 = 0, z2 = 0;
  polar_normal_pair(a, z1, z2);
  // By hand: the first point of the stream inside the unit disc, and √(−2 ln s / s).
  double u = 0, v = 0, s = 0;
  do {
    u = 2.0 * b.uniform() - 1.0;
    v = 2.0 * b.uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * portable_log(s) / s);
  CHECK(z1 == u * f);
  CHECK(z2 == v * f);
  // NormalGenerator hands out both, first then second.
  NormalGenerator g(5);
  Xoshiro256StarStar x(5);
  double w1 = 0, w2 = 0;
  polar_normal_pair(x, w1, w2);
  CHECK(g.next() == w1);
  CHECK(g.next() == w2);
}

}  // namespace
