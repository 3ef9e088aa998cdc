// Internal to framework/sweep/ (and its tests): the Monte Carlo draws. Counter-based, so a run's
// values depend only on (seed, parameter name, run index) — not on the order of the keys, the
// number of runs or the thread that asks. The generator is framework/random.hpp's.
#pragma once

#include <cstdint>
#include <string>

#include "framework/random.hpp"

namespace piezosim::sweep_random {

/// SplitMix64's output function of `x` (a bijective 64-bit mix).
inline std::uint64_t mix(std::uint64_t x) { return random::splitmix64_mix(x); }
/// The stream of one (seed, parameter name, run): SplitMix64 seeded with a hash of the three.
std::uint64_t stream_seed(std::uint64_t seed, const std::string& name, std::uint64_t run);
/// Uniform in [lo, hi): lo + (hi − lo)·u, u the top 53 bits of the stream's first output.
double uniform(std::uint64_t seed, const std::string& name, std::uint64_t run, double lo,
               double hi);
/// Normal(mean, sd): mean + sd·z, z the first deviate of the stream's polar Box–Muller pair
/// (random::polar_normal_pair): the same bits on every platform and C library.
double normal(std::uint64_t seed, const std::string& name, std::uint64_t run, double mean,
              double sd);
using random::portable_log;

}  // namespace piezosim::sweep_random
