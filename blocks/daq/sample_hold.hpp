// daq.sample_hold: the DAQ channel between the continuous plant and a discrete controller.
#pragma once

#include <cstdint>
#include <vector>

#include "framework/block.hpp"

namespace piezosim::blocks {

namespace internal {

/// xoshiro256** 1.0 (Blackman & Vigna 2018), its state seeded from one 64-bit seed through
/// splitmix64 as its authors recommend. Integer arithmetic only: the same bits everywhere.
class Xoshiro256StarStar {
 public:
  explicit Xoshiro256StarStar(std::uint64_t seed = 1) { reseed(seed); }
  void reseed(std::uint64_t seed);
  std::uint64_t next();
  /// Uniform on [0, 1): the top 53 bits of next() scaled by 2⁻⁵³ (exact).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t s_[4];
};

/// Standard normal deviates by Marsaglia's polar method. It needs, besides + − × ÷ and sqrt
/// (correctly rounded by IEEE 754 on every platform), one logarithm, which is computed here
/// (portable_log) rather than by the C library, whose last bits differ between platforms:
/// so a seed gives bit-identical noise on every IEEE-754 machine. std::normal_distribution is
/// avoided for the same reason (its algorithm is implementation-defined).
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

/// ln x for finite x > 0, from frexp (exact) and the series 2·atanh(r) = ln((1 + r)/(1 − r)),
/// using only correctly rounded operations; within about 1 ulp of the true value.
double portable_log(double x);

}  // namespace internal

/// At each hit k (t = offset + k·period) of each channel j:
///   v = u_j(t) + noise_rms·n_k,j     (n: standard normal deviates from `seed`, channels in order)
///   v = clamp(v, lo, hi)              if `range` = [lo, hi] is given
///   v = lo + q·i,  i = min(floor((v − lo)/q + 1/2), 2^bits − 1),  q = (hi − lo)/2^bits
///                                     if bits > 0 (2^bits levels lo, lo + q, …, hi − q; a
///                                     value halfway between two levels goes up; hi reads as
///                                     the top level hi − q, as an ADC's full-scale code)
/// and y at hit k is v of hit k − delay (0 for the first `delay` hits), held until the next
/// hit. u feeds y through only when delay = 0. The noise for a hit is drawn by the previous
/// update() (or initialize()), so output() stays pure. Before the first hit y is 0.
class SampleHold final : public Block {
 public:
  static BlockDescription description();
  explicit SampleHold(const BlockArgs& args);

  void finalize_widths() override;
  void initialize(double* x0) override;
  void output(const Context& ctx) const override;
  void update(const Context& ctx) override;

 private:
  /// The converted value of channel j for the present input and pending noise.
  double convert(int j) const;
  void draw_noise();

  double noise_rms_;
  std::uint64_t seed_;
  std::size_t delay_;
  bool saturate_ = false;
  double lo_ = 0.0;
  double hi_ = 0.0;
  bool quantise_ = false;
  double step_ = 0.0;       // q, units of u
  double top_level_ = 0.0;  // 2^bits − 1
  internal::NormalGenerator normal_;
  std::vector<double> noise_;  // per channel, for the next hit
  std::vector<double> line_;   // delay_ × width converted samples; slot head_ is the oldest
  std::size_t head_ = 0;
};

}  // namespace piezosim::blocks
