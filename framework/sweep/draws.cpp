// The Monte Carlo draws of a sweep; see draws.hpp.
#include "framework/sweep/draws.hpp"

namespace piezosim::sweep_random {

namespace {
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}
}  // namespace

std::uint64_t stream_seed(std::uint64_t seed, const std::string& name, std::uint64_t run) {
  constexpr std::uint64_t kGamma = random::kSplitMixGamma;
  return mix(mix(seed + kGamma) ^ fnv1a(name)) + mix(run * kGamma + 1);
}

double uniform(std::uint64_t seed, const std::string& name, std::uint64_t run, double lo,
               double hi) {
  random::SplitMix64 g(stream_seed(seed, name, run));
  return lo + (hi - lo) * g.uniform();
}

double normal(std::uint64_t seed, const std::string& name, std::uint64_t run, double mean,
              double sd) {
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif
  random::SplitMix64 g(stream_seed(seed, name, run));
  double z = 0.0;
  double unused = 0.0;
  random::polar_normal_pair(g, z, unused);
  return mean + sd * z;
}

}  // namespace piezosim::sweep_random
