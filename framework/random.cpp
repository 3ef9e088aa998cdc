// The portable generator; see random.hpp for why every operation is what it is.
#include "framework/random.hpp"

#include <cmath>

namespace piezosim::random {

namespace {
inline std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

void Xoshiro256StarStar::reseed(std::uint64_t seed) {
  SplitMix64 sm(seed);
  for (auto& s : s_) s = sm.next();
}

std::uint64_t Xoshiro256StarStar::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double portable_log(double x) {
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF  // a fused multiply-add would change the last bits per platform
#endif
  // x = m·2^e with m in [√½, √2), so r = (m − 1)/(m + 1) has |r| ≤ 0.1716 and r² ≤ 0.0295.
  int e = 0;
  double m = std::frexp(x, &e);  // m in [½, 1), exact
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    --e;
  }
  const double r = (m - 1.0) / (m + 1.0);
  const double r2 = r * r;
  // ln m = 2(r + r³/3 + r⁵/5 + …); 0.0295¹² < 1e-18, so terms up to r²⁵ suffice.
  double p = 1.0 / 25.0;
  for (int k = 11; k >= 0; --k) p = p * r2 + 1.0 / static_cast<double>(2 * k + 1);
  // ln 2 split into a part exact in 32 bits and the rest (fdlibm's ln2_hi, ln2_lo).
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double de = static_cast<double>(e);
  return de * kLn2Hi + (de * kLn2Lo + 2.0 * r * p);
}

template <typename Uniform>
void polar_normal_pair(Uniform& g, double& first, double& second) {
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif
  double u = 0.0;
  double v = 0.0;
  double s = 0.0;
  do {  // a point uniform in the unit disc (accepted with probability π/4)
    u = 2.0 * g.uniform() - 1.0;  // exact: 53-bit uniform, doubled, minus 1
    v = 2.0 * g.uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * portable_log(s) / s);  // sqrt is correctly rounded (IEEE)
  first = u * f;
  second = v * f;
}

template void polar_normal_pair<SplitMix64>(SplitMix64&, double&, double&);
template void polar_normal_pair<Xoshiro256StarStar>(Xoshiro256StarStar&, double&, double&);

double NormalGenerator::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double first = 0.0;
  polar_normal_pair(uniform_, first, spare_);
  has_spare_ = true;
  return first;
}

}  // namespace piezosim::random
