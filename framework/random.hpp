// The one portable random generator: the same bits from the same seed on every IEEE-754
// platform and C library. Integer arithmetic for the uniform bits; for normal deviates only
// correctly rounded operations (+ − × ÷, sqrt) and a logarithm computed here (portable_log),
// because the C library's log and std::normal_distribution differ between platforms in their
// last bits or in their algorithm. Used by the sweep's Monte Carlo draws (framework/sweep/) and
// by daq.sample_hold's noise.
#pragma once

#include <cstdint>

namespace piezosim::random {

/// SplitMix64's increment (the golden ratio as a 64-bit fraction).
constexpr std::uint64_t kSplitMixGamma = 0x9e3779b97f4a7c15ULL;

/// SplitMix64's output function (Steele, Lea, Flood 2014): a bijective 64-bit mix.
inline std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Top 53 bits of `bits` as a double in [0, 1): exact.
inline double unit_interval(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

/// SplitMix64: a 64-bit state advanced by kSplitMixGamma, output splitmix64_mix(state).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() { return splitmix64_mix(state_ += kSplitMixGamma); }
  /// Uniform on [0, 1) (unit_interval of next()).
  double uniform() { return unit_interval(next()); }

 private:
  std::uint64_t state_;
};

/// xoshiro256** 1.0 (Blackman & Vigna 2018), its state seeded from one 64-bit seed through
/// SplitMix64 as its authors recommend.
class Xoshiro256StarStar {
 public:
  explicit Xoshiro256StarStar(std::uint64_t seed = 1) { reseed(seed); }
  void reseed(std::uint64_t seed);
  std::uint64_t next();
  /// Uniform on [0, 1) (unit_interval of next()).
  double uniform() { return unit_interval(next()); }

 private:
  std::uint64_t s_[4];
};

/// ln x for finite x > 0, from frexp (exact) and the series 2·atanh(r) = ln((1 + r)/(1 − r)),
/// using only correctly rounded operations; within about 1 ulp of std::log.
double portable_log(double x);

/// One pair of standard normal deviates by Marsaglia's polar form of Box–Muller (no sin/cos):
/// (u, v) uniform in the unit disc, s = u² + v², f = √(−2 ln s / s); the deviates are u·f and
/// v·f. `Uniform` has uniform() on [0, 1); each attempt draws u then v.
template <typename Uniform>
void polar_normal_pair(Uniform& g, double& first, double& second);

/// Standard normal deviates from xoshiro256** by polar_normal_pair, the second of each pair
/// kept for the next call.
class NormalGenerator {
 public:
  explicit NormalGenerator(std::uint64_t seed = 1) : uniform_(seed) {}
  void reseed(std::uint64_t seed) {
    uniform_.reseed(seed);
    has_spare_ = false;
  }
  double next();

 private:
  Xoshiro256StarStar uniform_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace piezosim::random
